// Signal K JSON; see signalk.hpp.
//
// Facts taken from elsewhere, each cited where used: the Signal K specification's schemas
// (github.com/SignalK/specification, schemas/), signalk-server 2.23.0's behaviour
// (subscriptionmanager.js, streambundle.js, interfaces/rest.js, index.js) and
// @signalk/nmea0183-signalk 3.20's hooks (what the server makes of NMEA 0183 and AIS).
#include "codec/signalk.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <nlohmann/json.hpp>

namespace wake::codec::signalk {

namespace {

using Json = nlohmann::json;

// Signal K is SI (the specification's "units" of each path): angles in radians, speeds in m/s.
constexpr double rad_to_deg = 180.0 / std::numbers::pi;
constexpr double mps_to_kn = 3600.0 / 1852.0;
constexpr double seconds_per_minute = 60.0;

/// Longest URL taken from an endpoints document: it becomes a request line, not a label.
constexpr std::size_t max_url_bytes = 2048;
/// Longest self context or server name/version taken from a hello or model: compared and
/// logged, not sent to clients. A UUID context ("vessels.urn:mrn:signalk:uuid:" and 36) is 65.
constexpr std::size_t max_self_bytes = 256;

constexpr std::string_view vessels_prefix = "vessels.";
constexpr std::string_view mmsi_urn = "urn:mrn:imo:mmsi:";
constexpr std::string_view key_prefix = "signalk:";

// ---------------------------------------------------------------------------------------------
// JSON with a depth bound. nlohmann's parser is iterative, but a DOM of any depth is freed by
// recursion and a depth callback cannot stop a parse: this SAX handler builds the DOM itself
// and refuses the container that would nest beyond max_depth, which ends the parse at once.

class BoundedDom final : public nlohmann::json_sax<Json> {
public:
    explicit BoundedDom(std::size_t max_depth) : max_depth_(max_depth) {}

    Json& root() noexcept { return root_; }

    bool null() override { return put(Json{}); }
    bool boolean(bool v) override { return put(Json(v)); }
    bool number_integer(number_integer_t v) override { return put(Json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return put(Json(v)); }
    bool number_float(number_float_t v, const string_t&) override { return put(Json(v)); }
    bool string(string_t& v) override { return put(Json(std::move(v))); }
    bool binary(binary_t&) override { return false; }  // JSON text has none
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool key(string_t& k) override {
        key_ = std::move(k);
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        return false;
    }

private:
    // Where the next value goes: the root, the open array's end, or the open object's key.
    Json* slot() {
        if (stack_.empty()) return &root_;
        Json& parent = *stack_.back();
        if (parent.is_array()) {
            parent.push_back(Json{});
            return &parent.back();
        }
        return &parent[key_];  // a repeated key: the last one wins, as in nlohmann's own DOM
    }
    bool put(Json&& v) {
        *slot() = std::move(v);
        return true;
    }
    // A container's address stays valid while it is open: its parent gains no element (a
    // vector could move) until it is closed.
    bool open(Json&& container) {
        if (stack_.size() >= max_depth_) return false;
        Json* s = slot();
        *s = std::move(container);
        stack_.push_back(s);
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }

    std::size_t max_depth_;
    Json root_;
    std::vector<Json*> stack_;
    std::string key_;
};

/// Parses `text` into `out`; false for what is not JSON or nests deeper than `max_depth`.
bool parse_json(std::string_view text, std::size_t max_depth, Json& out) {
    BoundedDom dom{max_depth};
    if (!Json::sax_parse(text.begin(), text.end(), &dom)) return false;
    out = std::move(dom.root());
    return true;
}

const Json* member(const Json& object, std::string_view name) {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
}

std::optional<double> number(const Json* v) {
    if (v == nullptr || !v->is_number()) return std::nullopt;
    return v->get<double>();
}

// ---------------------------------------------------------------------------------------------
// Paths.

enum class Field : std::uint8_t {
    root,  ///< path "": an object merged into the vessel (name, mmsi, communication, ...)
    name,
    mmsi,
    callsign,
    position,
    heading_true,
    heading_magnetic,
    magnetic_variation,
    cog_true,
    sog,
    stw,
    rate_of_turn,
    length,
    beam,
    draft,
    ais_ship_type,
    ais_from_bow,
    ais_from_center,
    gps_from_bow,
    gps_from_center,
};

struct PathField {
    std::string_view path;
    Field field;
};

// Path names and units: the specification's schemas/groups/{navigation,design,sensors,
// communication}.json and vessel.json.
constexpr PathField path_fields[] = {
    {"", Field::root},
    {"navigation.position", Field::position},
    {"navigation.headingTrue", Field::heading_true},
    {"navigation.headingMagnetic", Field::heading_magnetic},
    {"navigation.magneticVariation", Field::magnetic_variation},
    {"navigation.courseOverGroundTrue", Field::cog_true},
    {"navigation.speedOverGround", Field::sog},
    {"navigation.speedThroughWater", Field::stw},
    {"navigation.rateOfTurn", Field::rate_of_turn},
    {"design.length", Field::length},
    {"design.beam", Field::beam},
    {"design.draft", Field::draft},
    {"design.aisShipType", Field::ais_ship_type},
    {"sensors.ais.fromBow", Field::ais_from_bow},
    {"sensors.ais.fromCenter", Field::ais_from_center},
    {"sensors.gps.fromBow", Field::gps_from_bow},
    {"sensors.gps.fromCenter", Field::gps_from_center},
    {"communication.callsignVhf", Field::callsign},
    // Not subscribed: signalk-server sends name and mmsi under path "" (nmea0183-signalk's
    // VDM hook), but a delta with the paths spelt out is read as well.
    {"name", Field::name},
    {"mmsi", Field::mmsi},
};
constexpr std::size_t subscribed_count = std::size(path_fields) - 2;

constexpr auto subscription = [] {
    std::array<std::string_view, subscribed_count> out{};
    for (std::size_t i = 0; i < subscribed_count; ++i) out[i] = path_fields[i].path;
    return out;
}();

std::optional<Field> field_of(std::string_view path) {
    for (const PathField& p : path_fields) {
        if (p.path == path) return p.field;
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Whom a context names.

struct Who {
    Identity identity = Identity::own_ship;
    std::uint32_t mmsi = 0;
    std::optional<std::string> vessel_key;
    std::string hull_key;  ///< "" for the self vessel, else the context
};

/// The MMSI of "urn:mrn:imo:mmsi:NNNNNNNNN" (nine digits, not all zero), else 0.
std::uint32_t mmsi_of_urn(std::string_view id) {
    if (!id.starts_with(mmsi_urn)) return 0;
    const std::string_view digits = id.substr(mmsi_urn.size());
    if (digits.size() != 9) return 0;
    std::uint32_t v = 0;
    for (const char c : digits) {
        if (c < '0' || c > '9') return 0;
        v = v * 10 + static_cast<std::uint32_t>(c - '0');
    }
    return v;
}

/// `context` is null for a delta without one: the spec's delta.json says such a delta is
/// about the self vessel (signalk-server fills in its own, index.js handleMessage).
Result<Who> classify(const std::string* context, const std::string& self) {
    Who who;
    if (context == nullptr || *context == "vessels.self" || (!self.empty() && *context == self)) {
        who.identity = Identity::own_ship;
        if (self.starts_with(vessels_prefix)) {
            who.mmsi = mmsi_of_urn(std::string_view{self}.substr(vessels_prefix.size()));
        }
        return who;
    }
    const std::string_view c{*context};
    // atons., aircraft., sar., shore.basestations, meteo. (nmea0183-signalk's VDM hook routes
    // AIS types 4, 9, 21 and weather reports there): not vessels.
    if (!c.starts_with(vessels_prefix)) return Error::unsupported_context;
    const std::string_view id = c.substr(vessels_prefix.size());
    if (id.empty()) return Error::bad_delta;
    who.hull_key = *context;
    if (const std::uint32_t mmsi = mmsi_of_urn(id); mmsi != 0) {
        who.identity = Identity::mmsi;  // the key AIS gives it too: one vessel whichever feed
        who.mmsi = mmsi;
        return who;
    }
    // A UUID, a URL or an MMSI URN of the wrong length: the id is the key. The bound is on the
    // id as the server sent it (a UUID URN is 57 bytes); the key adds the 8 of its prefix.
    if (id.size() > max_name_bytes) return Error::string_too_long;
    who.identity = Identity::own_ship;
    who.vessel_key = std::string{key_prefix} + std::string{id};
    return who;
}

// ---------------------------------------------------------------------------------------------
// Values.

/// What one update (a delta's) or one vessel (a model's) builds into one observation.
struct Target {
    Observation obs;
    Parser::HullParts hull;
    bool used = false;          ///< a field set or dropped: the observation is handed on
    bool hull_touched = false;  ///< a dimension part came
    std::vector<Error>* rejects = nullptr;

    void reject(Error e) const { rejects->push_back(e); }
    void drop(DroppedField f) {
        used = true;
        // Nine fields can drop here and the record holds six: past that, the field is still
        // dropped, only not named (an update with seven wrong fields is one no sender makes).
        if (!obs.dropped.contains(f) && obs.dropped.size() < FieldDrops::capacity) {
            obs.dropped.add(f, DropReason::out_of_range);
        }
    }
};

Target start(const Who& who, std::string_view sentence, std::vector<Error>& rejects) {
    Target t;
    t.obs.identity = who.identity;
    t.obs.mmsi = who.mmsi;
    t.obs.vessel_key = who.vessel_key;
    t.obs.talker = "SK";
    t.obs.sentence = std::string{sentence};
    t.rejects = &rejects;
    return t;
}

/// An angle in radians as degrees in [0, 360); a value beyond a turn either way is dropped.
void set_heading(const Json& v, Target& t, std::optional<double>& out, DroppedField f) {
    const std::optional<double> rad = number(&v);
    if (!rad) return t.reject(Error::bad_delta);
    double deg = *rad * rad_to_deg;
    if (!(deg >= -360.0 && deg <= 360.0)) return t.drop(f);
    deg = std::fmod(deg, 360.0);
    if (deg < 0.0) deg += 360.0;
    if (deg >= 360.0) deg = 0.0;  // -1e-20 + 360 rounds to 360
    out = deg;
    t.used = true;
}

void set_speed(const Json& v, Target& t, std::optional<double>& out, DroppedField f) {
    const std::optional<double> mps = number(&v);
    if (!mps) return t.reject(Error::bad_delta);
    const double kn = *mps * mps_to_kn;
    if (!(kn >= 0.0) || !std::isfinite(kn)) return t.drop(f);
    out = kn;
    t.used = true;
}

/// A text field (name, callsign) bounded like every name taken from outside.
void set_text(const Json& v, Target& t, std::optional<std::string>& out) {
    if (!v.is_string()) return t.reject(Error::bad_delta);
    const std::string& s = v.get_ref<const std::string&>();
    if (s.size() > max_name_bytes) return t.reject(Error::string_too_long);
    if (s.empty()) return;
    out = s;
    t.used = true;
}

/// How a hull part may read. A size of 0 is "not available" as AIS writes it (nmea0183-signalk
/// leaves a 0 out; another sender may not); an offset from the bow of 0 is the bow itself; an
/// offset from the centreline has either sign.
enum class Part : std::uint8_t { size, from_bow, from_center };

void set_part(const Json* v, Target& t, std::optional<double>& out, Part part) {
    const std::optional<double> m = number(v);
    if (!m) return t.reject(Error::bad_delta);
    t.hull_touched = true;
    out.reset();
    if (part != Part::from_center && *m < 0.0) return t.drop(DroppedField::dimensions);
    if (part == Part::size && *m == 0.0) return;
    out = *m;
}

void apply(Field f, const Json& v, Target& t);

/// An MMSI as Signal K writes it (a string of digits, vessel.json; a number from some
/// converters). For a vessel its context names by MMSI it says nothing new.
void set_mmsi(const Json& v, Target& t) {
    std::uint64_t mmsi = 0;
    if (v.is_string()) {
        const std::string& s = v.get_ref<const std::string&>();
        if (s.empty() || s.size() > 9) return t.reject(Error::bad_delta);
        for (const char c : s) {
            if (c < '0' || c > '9') return t.reject(Error::bad_delta);
            mmsi = mmsi * 10 + static_cast<std::uint64_t>(c - '0');
        }
    } else if (v.is_number_unsigned()) {
        mmsi = v.get<std::uint64_t>();
    } else {
        return t.reject(Error::bad_delta);
    }
    if (mmsi == 0 || mmsi > 999'999'999) return t.reject(Error::bad_delta);
    if (t.obs.identity == Identity::mmsi) return;
    t.obs.mmsi = static_cast<std::uint32_t>(mmsi);
    t.used = true;
}

/// Path "": an object the server merges into the vessel (nmea0183-signalk's VDM hook sends
/// {"mmsi"}, {"name"}, {"communication": {"callsignVhf"}} and {"registrations"} this way).
void apply_root(const Json& v, Target& t) {
    if (!v.is_object()) return t.reject(Error::bad_delta);
    if (const Json* name = member(v, "name")) apply(Field::name, *name, t);
    if (const Json* mmsi = member(v, "mmsi")) apply(Field::mmsi, *mmsi, t);
    if (const Json* comm = member(v, "communication")) {
        if (!comm->is_object()) return t.reject(Error::bad_delta);
        if (const Json* cs = member(*comm, "callsignVhf")) apply(Field::callsign, *cs, t);
    }
}

void apply(Field f, const Json& v, Target& t) {
    // "value": null is no data: nmea0183-signalk's RMC hook writes it for a position, course
    // or speed the sentence leaves empty, and signalk-server relays it.
    if (v.is_null()) return;
    Observation& o = t.obs;
    switch (f) {
        case Field::root:
            return apply_root(v, t);
        case Field::name:
            return set_text(v, t, o.name);
        case Field::callsign:
            return set_text(v, t, o.callsign);
        case Field::mmsi:
            return set_mmsi(v, t);
        case Field::position: {
            // {"latitude", "longitude", "altitude"?} in degrees (navigation.json position).
            const std::optional<double> lat = number(member(v, "latitude"));
            const std::optional<double> lon = number(member(v, "longitude"));
            if (!lat || !lon) return t.reject(Error::bad_delta);
            if (std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) {
                return t.drop(DroppedField::position);
            }
            o.lat_deg = *lat;
            o.lon_deg = *lon;
            t.used = true;
            return;
        }
        case Field::heading_true:
            return set_heading(v, t, o.heading_true_deg, DroppedField::heading_true);
        case Field::heading_magnetic:
            return set_heading(v, t, o.heading_magnetic_deg, DroppedField::heading_magnetic);
        case Field::cog_true:
            return set_heading(v, t, o.cog_true_deg, DroppedField::cog);
        case Field::magnetic_variation: {
            // East positive, in radians (navigation.json magneticVariation), as RMC's and ours.
            const std::optional<double> rad = number(&v);
            if (!rad) return t.reject(Error::bad_delta);
            const double deg = *rad * rad_to_deg;
            if (!(std::abs(deg) <= 180.0)) return t.drop(DroppedField::magnetic_variation);
            o.magnetic_variation_deg = deg;
            t.used = true;
            return;
        }
        case Field::sog:
            return set_speed(v, t, o.sog_kn, DroppedField::sog);
        case Field::stw:
            return set_speed(v, t, o.stw_kn, DroppedField::stw);
        case Field::rate_of_turn: {
            // rad/s, "+ve is change to starboard" (navigation.json rateOfTurn), our sign too;
            // nmea0183-signalk's ROT hook divides ROT's degrees per minute by 60. The range is
            // the tracker's to judge; only what overflows is dropped here.
            const std::optional<double> radps = number(&v);
            if (!radps) return t.reject(Error::bad_delta);
            const double deg_min = *radps * rad_to_deg * seconds_per_minute;
            if (!std::isfinite(deg_min)) return t.drop(DroppedField::rate_of_turn);
            o.rot_deg_per_min = deg_min;
            t.used = true;
            return;
        }
        case Field::length: {
            // {"overall", "hull", "waterline"} in metres (design.json); nmea0183-signalk's VDM
            // hook writes {"overall": A + B}.
            if (!v.is_object()) return t.reject(Error::bad_delta);
            const Json* overall = member(v, "overall");
            if (overall == nullptr || overall->is_null()) overall = member(v, "hull");
            if (overall == nullptr || overall->is_null()) return;
            return set_part(overall, t, t.hull.length_m, Part::size);
        }
        case Field::beam:
            return set_part(&v, t, t.hull.beam_m, Part::size);
        case Field::ais_from_bow:
            return set_part(&v, t, t.hull.ais_from_bow_m, Part::from_bow);
        case Field::gps_from_bow:
            return set_part(&v, t, t.hull.gps_from_bow_m, Part::from_bow);
        case Field::ais_from_center:
            return set_part(&v, t, t.hull.ais_from_center_m, Part::from_center);
        case Field::gps_from_center:
            return set_part(&v, t, t.hull.gps_from_center_m, Part::from_center);
        case Field::draft: {
            // {"minimum", "maximum", "current", "canoe"} in metres (design.json); the VDM hook
            // writes {"current": AIS draught}.
            if (!v.is_object()) return t.reject(Error::bad_delta);
            const Json* d = member(v, "current");
            if (d == nullptr || d->is_null()) d = member(v, "maximum");
            if (d == nullptr || d->is_null()) return;
            const std::optional<double> m = number(d);
            if (!m || *m < 0.0) return t.reject(Error::bad_delta);
            if (*m == 0.0) return;
            o.draught_m = *m;
            t.used = true;
            return;
        }
        case Field::ais_ship_type: {
            // {"id": ITU-R M.1371 type, "name"} (design.json aisShipType); 0 is "not available".
            const Json* id = member(v, "id");
            if (id == nullptr || !id->is_number_integer()) return t.reject(Error::bad_delta);
            const std::int64_t type = id->get<std::int64_t>();
            if (type < 0 || type > 255) return t.reject(Error::bad_delta);
            if (type == 0) return;
            o.ship_type = static_cast<std::uint32_t>(type);
            t.used = true;
            return;
        }
    }
}

/// The four distances from the antenna, once length and beam are known.
///
/// nmea0183-signalk's VDM hook (AIS types 5 and 24B: A to the bow, B to the stern, C to port,
/// D to starboard) writes design.length {overall: A + B}, design.beam C + D,
/// sensors.ais.fromBow A, but only when A is not 0, and sensors.ais.fromCenter beam/2 - D,
/// only when D is not 0: positive to starboard, the opposite of the sensors.json text ("-ve
/// to starboard") but what the converters write (n2k-signalk too; SignalK/specification#685
/// proposes the spec follow them). So A = fromBow, B = length - A, D = beam/2 - fromCenter,
/// C = beam/2 + fromCenter, exactly the AIS message's four (each an integer or a half); and
/// when one offset of the pair is missing it was 0 (ais_test's type 24B: A 0, fromCenter
/// alone). With neither (A and D both 0, or a sender of length and beam only) the antenna is
/// taken to be amidships, so that the hull keeps its size: the tracker takes the four only
/// together. sensors.gps.* (where signalk-server keeps its own vessel's antenna, set in its
/// settings) read as the spec says, fromCenter positive to port, a missing one amidships. The
/// self's offsets are its GNSS antenna's when it has any, the others' their AIS antenna's.
void give_dimensions(Target& t, bool self) {
    const Parser::HullParts& h = t.hull;
    if (!h.length_m || !h.beam_m) return;
    const double length = *h.length_m;
    const double half_beam = *h.beam_m / 2.0;
    const bool has_ais = h.ais_from_bow_m || h.ais_from_center_m;
    const bool has_gps = h.gps_from_bow_m || h.gps_from_center_m;
    const bool use_ais = self ? has_ais && !has_gps : has_ais;
    double to_bow = length / 2.0;
    double starboard_m = 0.0;  // the antenna's offset from the centreline
    if (use_ais) {
        to_bow = h.ais_from_bow_m.value_or(0.0);
        starboard_m = h.ais_from_center_m.value_or(half_beam);
    } else if (has_gps) {
        to_bow = h.gps_from_bow_m.value_or(to_bow);
        starboard_m = -h.gps_from_center_m.value_or(0.0);
    }
    const double to_stern = length - to_bow;
    const double to_starboard = half_beam - starboard_m;
    const double to_port = half_beam + starboard_m;
    if (!(to_stern >= 0.0 && to_starboard >= 0.0 && to_port >= 0.0) || !std::isfinite(to_stern) ||
        !std::isfinite(to_port) || !std::isfinite(to_starboard)) {
        return t.drop(DroppedField::dimensions);  // an antenna outside its hull
    }
    t.obs.to_bow_m = to_bow;
    t.obs.to_stern_m = to_stern;
    t.obs.to_port_m = to_port;
    t.obs.to_starboard_m = to_starboard;
    t.used = true;
}

/// One element of an update's "values": {"path", "value"}.
void read_value(const Json& pv, Target& t) {
    const Json* path = member(pv, "path");
    if (path == nullptr || !path->is_string()) return t.reject(Error::bad_delta);
    // signalk-server refuses such a value too ("Delta is missing value", fullsignalk.js).
    const Json* value = member(pv, "value");
    if (value == nullptr) return t.reject(Error::bad_delta);
    const std::optional<Field> f = field_of(path->get_ref<const std::string&>());
    if (f) apply(*f, *value, t);  // every other path: nothing, not a reject
}

/// A leaf of the full model: {"value", "$source", "timestamp", "values"?, "meta"?}.
void read_leaf(const Json& vessel, std::string_view path, Field f, Target& t) {
    const Json* node = &vessel;
    while (!path.empty()) {
        const std::size_t dot = path.find('.');
        node = member(*node, path.substr(0, dot));
        if (node == nullptr) return;  // not there: nothing to say
        path = dot == std::string_view::npos ? std::string_view{} : path.substr(dot + 1);
    }
    if (!node->is_object()) return t.reject(Error::bad_delta);
    if (const Json* value = member(*node, "value")) apply(f, *value, t);  // no value: meta only
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Result<Endpoints> parse_endpoints(std::string_view json) {
    const Limits limits;
    if (json.size() > limits.max_message_bytes) return Error::too_long;
    Json doc;
    if (!parse_json(json, limits.max_depth, doc)) return Error::bad_json;
    const Json* v1 = member(doc, "endpoints");
    v1 = v1 != nullptr ? member(*v1, "v1") : nullptr;
    if (v1 == nullptr || !v1->is_object()) return Error::bad_delta;
    Endpoints e;
    const auto text = [](const Json* v, std::size_t max, std::string& out) -> std::optional<Error> {
        if (v == nullptr) return std::nullopt;
        if (!v->is_string()) return Error::bad_delta;
        if (v->get_ref<const std::string&>().size() > max) return Error::string_too_long;
        out = v->get_ref<const std::string&>();
        return std::nullopt;
    };
    if (const auto err = text(member(*v1, "signalk-http"), max_url_bytes, e.http_url)) return *err;
    if (const auto err = text(member(*v1, "signalk-ws"), max_url_bytes, e.ws_url)) return *err;
    if (e.http_url.empty() && e.ws_url.empty()) return Error::bad_delta;
    // What only names the server is taken when it reads, never a reason to refuse the rest.
    if (text(member(*v1, "version"), max_self_bytes, e.api_version)) e.api_version.clear();
    if (const Json* server = member(doc, "server")) {
        if (text(member(*server, "id"), max_self_bytes, e.server_id)) e.server_id.clear();
        if (text(member(*server, "version"), max_self_bytes, e.server_version)) {
            e.server_version.clear();
        }
    }
    return e;
}

Parser::Parser(Limits limits) : limits_(limits) {}

void Parser::set_self(std::string context) {
    if (!context.empty() && !context.starts_with(vessels_prefix)) {
        context.insert(0, vessels_prefix);
    }
    if (context != self_) hulls_.erase(std::string{});  // another vessel is the self now
    self_ = std::move(context);
}

Parser::HullParts Parser::hull(const std::string& key) const {
    const auto it = hulls_.find(key);
    return it == hulls_.end() ? HullParts{} : it->second;
}

void Parser::store_hull(const std::string& key, const HullParts& parts) {
    if (limits_.max_vessels == 0) return;
    auto it = hulls_.find(key);
    if (it == hulls_.end()) {
        // Full: one forgotten, whichever the table yields first. Its next part starts afresh.
        if (hulls_.size() >= limits_.max_vessels) hulls_.erase(hulls_.begin());
        it = hulls_.try_emplace(key).first;
    }
    it->second = parts;
}

Outcome Parser::parse_message(std::string_view text, std::optional<Hello>* hello) {
    Outcome out;
    if (text.size() > limits_.max_message_bytes) {
        out.rejects.push_back(Error::too_long);
        return out;
    }
    Json doc;
    if (!parse_json(text, limits_.max_depth, doc)) {
        out.rejects.push_back(Error::bad_json);
        return out;
    }
    if (!doc.is_object()) {
        out.rejects.push_back(Error::bad_delta);
        return out;
    }
    const Json* updates = member(doc, "updates");
    if (updates == nullptr) {
        if (member(doc, "roles") == nullptr && member(doc, "self") == nullptr) return out;
        // The hello (schemas/hello.json: "version" and "roles" required, "self" optional).
        Hello h;
        if (const Json* self = member(doc, "self")) {
            if (!self->is_string()) {
                out.rejects.push_back(Error::bad_delta);
                return out;
            }
            if (self->get_ref<const std::string&>().size() > max_self_bytes) {
                out.rejects.push_back(Error::string_too_long);
                return out;
            }
            set_self(self->get<std::string>());
            h.self_context = self_;
        }
        for (auto [name, field] : {std::pair{"name", &h.name}, std::pair{"version", &h.version}}) {
            const Json* v = member(doc, name);
            if (v != nullptr && v->is_string() &&
                v->get_ref<const std::string&>().size() <= max_self_bytes) {
                *field = v->get<std::string>();
            }
        }
        if (hello != nullptr) *hello = std::move(h);
        return out;
    }

    const Json* context = member(doc, "context");
    if (context != nullptr && !context->is_string()) {
        out.rejects.push_back(Error::bad_delta);
        return out;
    }
    const Result<Who> who =
        classify(context != nullptr ? &context->get_ref<const std::string&>() : nullptr, self_);
    if (!who) {
        out.rejects.push_back(who.error());
        return out;
    }
    if (!updates->is_array()) {
        out.rejects.push_back(Error::bad_delta);
        return out;
    }
    const bool self = who->hull_key.empty();
    const std::size_t n_updates = std::min(updates->size(), limits_.max_updates);
    for (std::size_t i = 0; i < n_updates; ++i) {
        const Json& update = (*updates)[i];
        if (!update.is_object()) {
            out.rejects.push_back(Error::bad_delta);
            continue;
        }
        // An update with "meta" alone (signalk-server sends one before a path's first value
        // to a subscriber, ws.js sendMetaData) carries nothing of ours.
        const Json* values = member(update, "values");
        if (values == nullptr) continue;
        if (!values->is_array()) {
            out.rejects.push_back(Error::bad_delta);
            continue;
        }
        Target t = start(*who, "delta", out.rejects);
        t.hull = hull(who->hull_key);
        const std::size_t n_values = std::min(values->size(), limits_.max_values);
        for (std::size_t j = 0; j < n_values; ++j) {
            const Json& pv = (*values)[j];
            if (!pv.is_object()) {
                out.rejects.push_back(Error::bad_delta);
                continue;
            }
            read_value(pv, t);
        }
        if (values->size() > limits_.max_values) out.rejects.push_back(Error::bad_delta);
        if (t.hull_touched) {
            store_hull(who->hull_key, t.hull);
            give_dimensions(t, self);
        }
        if (t.used) out.observations.push_back(std::move(t.obs));
    }
    if (updates->size() > limits_.max_updates) out.rejects.push_back(Error::bad_delta);
    return out;
}

Outcome Parser::parse_full_model(std::string_view json) {
    Outcome out;
    if (json.size() > limits_.max_document_bytes) {
        out.rejects.push_back(Error::too_long);
        return out;
    }
    Json doc;
    if (!parse_json(json, limits_.max_depth, doc)) {
        out.rejects.push_back(Error::bad_json);
        return out;
    }
    if (!doc.is_object()) {
        out.rejects.push_back(Error::bad_delta);
        return out;
    }
    const Json* vessels = member(doc, "vessels");
    // The whole model (signalk.json: "version" and "self" beside the groups), or GET .../vessels
    // (the vessels object itself: its keys are ids, never "self" or "version").
    const bool whole =
        vessels != nullptr || member(doc, "self") != nullptr || member(doc, "version") != nullptr;
    if (whole) {
        if (const Json* self = member(doc, "self")) {
            if (!self->is_string()) {
                out.rejects.push_back(Error::bad_delta);
            } else if (self->get_ref<const std::string&>().size() > max_self_bytes) {
                out.rejects.push_back(Error::string_too_long);
            } else {
                // signalk-server: "vessels.<id>" (FullSignalK); the spec's older examples: bare.
                set_self(self->get<std::string>());
            }
        }
        if (vessels == nullptr) return out;
        if (!vessels->is_object()) {
            out.rejects.push_back(Error::bad_delta);
            return out;
        }
    } else {
        vessels = &doc;
    }
    std::size_t count = 0;
    for (auto it = vessels->begin(); it != vessels->end(); ++it) {
        if (++count > limits_.max_vessels) {
            out.rejects.push_back(Error::bad_delta);
            break;
        }
        const Json& vessel = it.value();
        if (!vessel.is_object()) {
            out.rejects.push_back(Error::bad_delta);
            continue;
        }
        const std::string context = std::string{vessels_prefix} + it.key();
        const Result<Who> who = classify(&context, self_);
        if (!who) {
            out.rejects.push_back(who.error());
            continue;
        }
        Target t = start(*who, "model", out.rejects);
        t.hull = hull(who->hull_key);
        // Path "" is merged into the vessel (fullsignalk.js addValue): name and mmsi are plain
        // strings at its top, and so is communication.callsignVhf when it came that way
        // rather than as a path of its own ({"value": …}).
        if (const Json* name = member(vessel, "name")) apply(Field::name, *name, t);
        if (const Json* mmsi = member(vessel, "mmsi")) apply(Field::mmsi, *mmsi, t);
        if (const Json* comm = member(vessel, "communication")) {
            if (const Json* cs = member(*comm, "callsignVhf")) {
                const Json* value = cs->is_object() ? member(*cs, "value") : cs;
                if (value != nullptr) apply(Field::callsign, *value, t);
            }
        }
        for (const PathField& p : path_fields) {
            if (p.path.empty() || p.field == Field::name || p.field == Field::mmsi ||
                p.field == Field::callsign) {
                continue;
            }
            read_leaf(vessel, p.path, p.field, t);
        }
        if (t.hull_touched) {
            store_hull(who->hull_key, t.hull);
            give_dimensions(t, who->hull_key.empty());
        }
        if (t.used) out.observations.push_back(std::move(t.obs));
    }
    return out;
}

std::string subscribe_message() {
    // {"context": "vessels.*", "subscribe": [{"path", "policy"}, ...]}: the spec's
    // schemas/messages/subscribe.json. No path needs escaping.
    std::string out = R"({"context":"vessels.*","subscribe":[)";
    for (std::size_t i = 0; i < subscription.size(); ++i) {
        if (i > 0) out += ',';
        out += R"({"path":")";
        out += subscription[i];
        out += R"(","policy":"instant"})";
    }
    out += "]}";
    return out;
}

std::span<const std::string_view> subscribed_paths() {
    return subscription;
}

}  // namespace wake::codec::signalk
