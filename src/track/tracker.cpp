// Fleet tracking; see tracker.hpp.
#include "track/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <GeographicLib/Constants.hpp>

#include "model/vessel_class.hpp"

namespace wake::track {

const char* reject_reason_name(RejectReason r) noexcept {
    switch (r) {
        case RejectReason::non_finite:
            return "non_finite";
        case RejectReason::speed_out_of_range:
            return "speed_out_of_range";
        case RejectReason::heading_out_of_range:
            return "heading_out_of_range";
        case RejectReason::position_off_globe:
            return "position_off_globe";
        case RejectReason::rot_out_of_range:
            return "rot_out_of_range";
        case RejectReason::size_out_of_range:
            return "size_out_of_range";
        case RejectReason::no_identity:
            return "no_identity";
        case RejectReason::fleet_full:
            return "fleet_full";
    }
    return "?";
}

std::string_view class_for_ship_type(std::uint32_t ship_type) noexcept {
    if (ship_type == 31 || ship_type == 32 || ship_type == 52) return "tug";
    if (ship_type >= 60 && ship_type <= 69) return "ferry";
    if (ship_type >= 70 && ship_type <= 89) return "container";
    return {};
}

namespace {

constexpr double max_speed_kn = 80.0;
constexpr double max_rot_deg_min = 720.0;
constexpr double max_dimension_m = 1000.0;

std::optional<RejectReason> validate(const codec::Observation& o) {
    const std::optional<double> all[] = {o.lat_deg,
                                         o.lon_deg,
                                         o.heading_true_deg,
                                         o.heading_magnetic_deg,
                                         o.magnetic_variation_deg,
                                         o.cog_true_deg,
                                         o.sog_kn,
                                         o.stw_kn,
                                         o.rot_deg_per_min,
                                         o.to_bow_m,
                                         o.to_stern_m,
                                         o.to_port_m,
                                         o.to_starboard_m};
    for (const auto& v : all) {
        if (v && !std::isfinite(*v)) return RejectReason::non_finite;
    }
    for (const auto& v : {o.sog_kn, o.stw_kn}) {
        if (v && (*v < 0.0 || *v > max_speed_kn)) return RejectReason::speed_out_of_range;
    }
    for (const auto& v : {o.heading_true_deg, o.heading_magnetic_deg, o.cog_true_deg}) {
        if (v && (*v < 0.0 || *v >= 360.0)) return RejectReason::heading_out_of_range;
    }
    if ((o.lat_deg && std::abs(*o.lat_deg) > 90.0) || (o.lon_deg && std::abs(*o.lon_deg) > 180.0) ||
        (o.lat_deg.has_value() != o.lon_deg.has_value())) {
        return RejectReason::position_off_globe;
    }
    if (o.rot_deg_per_min && std::abs(*o.rot_deg_per_min) > max_rot_deg_min) {
        return RejectReason::rot_out_of_range;
    }
    for (const auto& v : {o.to_bow_m, o.to_stern_m, o.to_port_m, o.to_starboard_m}) {
        if (v && (*v < 0.0 || *v > max_dimension_m)) return RejectReason::size_out_of_range;
    }
    if (o.identity == codec::Identity::mmsi && o.mmsi == 0) return RejectReason::no_identity;
    return std::nullopt;
}

/// Clears each field of `o` that validate() would refuse, noting it in `drops`: what a sensor
/// got wrong in one field (a GPS glitch's 120 kn, a heading of 400°) costs that field, not the
/// fix beside it (docs/daemon.md, "Fields that drop themselves").
void screen(codec::Observation& o, codec::FieldDrops& drops) {
    using codec::DroppedField;
    const auto bad = [](const std::optional<double>& v, double lo, double hi, bool hi_open) {
        return v && (!std::isfinite(*v) || *v < lo || (hi_open ? *v >= hi : *v > hi));
    };
    const auto drop = [&](std::optional<double>& v, DroppedField f, double lo, double hi,
                          bool hi_open = false) {
        if (!bad(v, lo, hi, hi_open)) return;
        v.reset();
        if (!drops.contains(f)) drops.add(f, codec::DropReason::out_of_range);
    };
    if (bad(o.lat_deg, -90.0, 90.0, false) || bad(o.lon_deg, -180.0, 180.0, false) ||
        o.lat_deg.has_value() != o.lon_deg.has_value()) {
        o.lat_deg.reset();
        o.lon_deg.reset();
        drops.add(DroppedField::position, codec::DropReason::out_of_range);
    }
    drop(o.heading_true_deg, DroppedField::heading_true, 0.0, 360.0, true);
    drop(o.heading_magnetic_deg, DroppedField::heading_magnetic, 0.0, 360.0, true);
    drop(o.magnetic_variation_deg, DroppedField::magnetic_variation, -180.0, 180.0);
    drop(o.cog_true_deg, DroppedField::cog, 0.0, 360.0, true);
    drop(o.sog_kn, DroppedField::sog, 0.0, max_speed_kn);
    drop(o.stw_kn, DroppedField::stw, 0.0, max_speed_kn);
    drop(o.rot_deg_per_min, DroppedField::rate_of_turn, -max_rot_deg_min, max_rot_deg_min);
    bool dimensions_bad = false;
    for (const auto& v : {o.to_bow_m, o.to_stern_m, o.to_port_m, o.to_starboard_m}) {
        dimensions_bad = dimensions_bad || bad(v, 0.0, max_dimension_m, false);
    }
    if (dimensions_bad) {
        o.to_bow_m.reset();
        o.to_stern_m.reset();
        o.to_port_m.reset();
        o.to_starboard_m.reset();
        drops.add(DroppedField::dimensions, codec::DropReason::out_of_range);
    }
}

/// Whether `o` still says anything the tracker uses about its vessel.
bool carries_anything(const codec::Observation& o) {
    return o.lat_deg || o.heading_true_deg || o.heading_magnetic_deg || o.cog_true_deg ||
           o.sog_kn || o.stw_kn || o.rot_deg_per_min || o.to_bow_m || o.to_stern_m || o.to_port_m ||
           o.to_starboard_m || (o.name && !o.name->empty()) || o.callsign || o.ship_type ||
           o.draught_m;
}

// A field may be taken by this source now: it is unset, the source ranks at least as high as
// the one that set it, or that one has not refreshed it for `hold_s`.
bool may_set(const TrackedVessel::Field& f, int priority, double now_s, double hold_s) {
    return !f.set || priority >= f.priority || now_s - f.time_s > hold_s;
}

void mark(TrackedVessel::Field& f, int priority, double now_s) {
    f.set = true;
    f.priority = priority;
    f.time_s = now_s;
}

}  // namespace

Tracker::Tracker(model::Fleet& fleet, std::optional<model::Geodetic> origin, TrackerConfig config)
    : fleet_(fleet), config_(std::move(config)) {
    if (origin) frame_.emplace(origin->lat_deg, origin->lon_deg);
}

std::string Tracker::key_of(const codec::Observation& obs, const SourceInfo& source) {
    if (obs.vessel_key) return *obs.vessel_key;
    if (obs.identity == codec::Identity::mmsi) return std::to_string(obs.mmsi);
    // IEC 61162-450: the tag block's source names the sensor's own ship on a shared network.
    if (obs.tag_source) return source.own_key + "/" + *obs.tag_source;
    return source.own_key;
}

TrackedVessel* Tracker::admit(const std::string& key, double now_s) {
    if (const auto it = entries_.find(key); it != entries_.end()) return &it->second.vessel;
    if (config_.max_vessels > 0 && entries_.size() >= config_.max_vessels) {
        // A flood of newcomers: the unpinned vessel heard from least recently makes room.
        if (lru_.empty()) return nullptr;
        const std::string stalest = lru_.front();
        fleet_.remove(stalest);
        entries_.erase(stalest);
        lru_.pop_front();
        ++evictions_;
    }
    const auto [it, inserted] = entries_.try_emplace(key);
    it->second.lru = lru_.insert(lru_.end(), key);
    TrackedVessel& t = it->second.vessel;
    t.key = key;
    t.last_update_s = now_s;
    t.labels_revision = ++labels_revisions_;
    fleet_.vessel(key);
    return &t;
}

Tracker::Map::iterator Tracker::forget(Map::iterator it) {
    if (it->second.lru != lru_.end()) lru_.erase(it->second.lru);
    return entries_.erase(it);
}

void Tracker::touch(Map::iterator it) {
    if (it->second.lru == lru_.end()) return;  // pinned
    lru_.splice(lru_.end(), lru_, it->second.lru);
}

void Tracker::pin(Map::iterator it) {
    if (it->second.vessel.pinned) return;
    it->second.vessel.pinned = true;
    // Own ships and the vessels the configuration names keep their whole wake under the
    // particle budget, and the others' level of detail is measured from them.
    fleet_.vessel(it->first).set_priority(true);
    lru_.erase(it->second.lru);
    it->second.lru = lru_.end();
}

const KnownVessel* Tracker::known_for(const TrackedVessel& t) const {
    for (const KnownVessel& k : config_.known) {
        if (!k.key.empty()) {
            if (k.key == t.key) return &k;
        } else if (k.mmsi != 0) {
            if (k.mmsi == t.mmsi) return &k;
        } else if (!k.name.empty() && k.name == t.name) {
            return &k;
        }
    }
    return nullptr;
}

void Tracker::apply_class(TrackedVessel& t) {
    std::string_view cls = class_for_ship_type(t.ship_type);
    if (!t.source_class.empty()) cls = t.source_class;
    double length = 0.0;
    double beam = 0.0;
    if (const KnownVessel* k = known_for(t)) {
        if (!k->vessel_class.empty()) cls = k->vessel_class;
        length = k->length_m;
        beam = k->beam_m;
        if (!t.pinned) pin(entries_.find(t.key));
    }
    model::WakeVessel* wv = fleet_.find(t.key);
    if (wv == nullptr) return;
    const model::VesselClass& c = fleet_.find_class(cls);
    if (&wv->vessel().vessel_class() != &c) wv->vessel().set_class(c);
    // AIS static data outranks the table; the table outranks the class default.
    if (!t.size.set && length > 0.0 && beam > 0.0) {
        t.length_m = length;
        t.beam_m = beam;
        model::VesselObservation size;
        size.time_s = t.last_update_s;
        size.length_m = length;
        size.beam_m = beam;
        wv->vessel().observe(size);
    }
}

void Tracker::apply_static(TrackedVessel& t, const codec::Observation& obs, int priority,
                           double now_s) {
    bool identity_changed = false;
    if (obs.mmsi != 0 && t.mmsi != obs.mmsi) {
        t.mmsi = obs.mmsi;
        identity_changed = true;
    }
    if (obs.name && !obs.name->empty() && *obs.name != t.name) {
        t.name = *obs.name;
        t.labels_revision = ++labels_revisions_;
        identity_changed = true;
    }
    if (obs.callsign) t.callsign = *obs.callsign;
    if (obs.ship_type && *obs.ship_type != t.ship_type) {
        t.ship_type = *obs.ship_type;
        identity_changed = true;
    }
    if (obs.to_bow_m && obs.to_stern_m && obs.to_port_m && obs.to_starboard_m &&
        may_set(t.size, priority, now_s, config_.field_hold_s)) {
        const double length = *obs.to_bow_m + *obs.to_stern_m;
        const double beam = *obs.to_port_m + *obs.to_starboard_m;
        // AIS sends 0 for "not available" dimensions: only a whole hull counts.
        if (length > 0.0 && beam > 0.0) {
            const double forward_m = 0.5 * (*obs.to_stern_m - *obs.to_bow_m);
            const double starboard_m = 0.5 * (*obs.to_port_m - *obs.to_starboard_m);
            model::VesselObservation size;
            size.time_s = now_s;
            size.length_m = length;
            size.beam_m = beam;
            model::WakeVessel* wv = fleet_.find(t.key);
            if (t.has_position && !t.position_is_antenna && wv != nullptr) {
                // Static data after the last fix (AIS sends type 5 every 6 minutes, positions
                // far more often, but in any order): the hull centre moves by the change of
                // the antenna's offsets now, not at the next fix.
                const model::Pose& pose = wv->vessel().pose();
                const double df = forward_m - t.antenna_forward_m;
                const double ds = starboard_m - t.antenna_starboard_m;
                const double fe = std::sin(pose.heading_rad);
                const double fn = std::cos(pose.heading_rad);
                size.east_m = pose.east_m - df * fe - ds * fn;
                size.north_m = pose.north_m - df * fn + ds * fe;
            }
            t.length_m = length;
            t.beam_m = beam;
            t.antenna_forward_m = forward_m;
            t.antenna_starboard_m = starboard_m;
            mark(t.size, priority, now_s);
            fleet_.observe(t.key, size);
        }
    }
    if (identity_changed) apply_class(t);
}

std::optional<RejectReason> Tracker::ingest(const codec::Observation& obs, const SourceInfo& source,
                                            double now_s) {
    if (obs.removed) {
        // Its sender says it is gone: dropped now, not after remove_after_s.
        const std::string key = key_of(obs, source);
        if (const auto it = entries_.find(key); it != entries_.end()) {
            forget(it);
            fleet_.remove(key);
            ++removals_;
        }
        return std::nullopt;
    }
    if (obs.link_lost) {
        // Its reporter is gone: what the model has of it is stale, whatever its age. A vessel
        // never heard of is not made for this.
        if (model::WakeVessel* w = fleet_.find(key_of(obs, source))) w->vessel().mark_stale();
        return std::nullopt;
    }
    if (const auto reason = validate(obs)) {
        // Impossible values drop themselves; the rest is merged, unless nothing is left (or
        // nothing can say whom it is about).
        if (*reason == RejectReason::no_identity) {
            ++rejects_[static_cast<std::size_t>(*reason)];
            return reason;
        }
        codec::Observation kept = obs;
        codec::FieldDrops drops;
        screen(kept, drops);
        if (!carries_anything(kept)) {
            ++rejects_[static_cast<std::size_t>(*reason)];
            return reason;
        }
        for (const codec::FieldDrop& d : drops) ++field_drops_[static_cast<std::size_t>(d.field)];
        return ingest_valid(kept, source, now_s);
    }
    return ingest_valid(obs, source, now_s);
}

std::optional<RejectReason> Tracker::ingest_valid(const codec::Observation& obs,
                                                  const SourceInfo& source, double now_s) {
    const std::string key = key_of(obs, source);
    const bool fresh = !entries_.contains(key);
    TrackedVessel* admitted = admit(key, now_s);
    if (admitted == nullptr) {
        ++rejects_[static_cast<std::size_t>(RejectReason::fleet_full)];
        return RejectReason::fleet_full;
    }
    TrackedVessel& t = *admitted;
    const auto entry = entries_.find(key);
    if (fresh && obs.identity == codec::Identity::own_ship && !obs.vessel_key) {
        // A feed's own ship: never evicted by a flood of AIS targets, sized by its source.
        pin(entry);
        t.source_class = source.own_class;
    }
    if (fresh) apply_class(t);
    touch(entry);
    const int prio = source.priority;
    const double hold = config_.field_hold_s;
    t.last_update_s = now_s;
    if (t.sources.size() < max_sources_per_vessel &&
        std::find(t.sources.begin(), t.sources.end(), source.name) == t.sources.end()) {
        t.sources.push_back(source.name);
        t.labels_revision = ++labels_revisions_;
    }
    apply_static(t, obs, prio, now_s);

    model::WakeVessel* wv = fleet_.find(key);
    model::Vessel& vessel = wv->vessel();
    model::VesselObservation m;
    m.time_s = now_s;

    // A new fix first: its meridian convergence turns every heading of this observation.
    const bool take_position = obs.lat_deg && obs.lon_deg && may_set(t.position, prio, now_s, hold);
    model::Enu fix;
    if (take_position) {
        if (!frame_) frame_.emplace(*obs.lat_deg, *obs.lon_deg);
        const model::Geodetic g{*obs.lat_deg, *obs.lon_deg, 0.0};
        fix = frame_->to_enu(g);
        const double convergence = frame_->convergence_rad(g);
        // A heading held from before turns with the frame's north at the new place.
        if (vessel.has_heading() && convergence != t.convergence_rad) {
            m.heading_rad = vessel.pose().heading_rad + (convergence - t.convergence_rad);
        }
        t.convergence_rad = convergence;
    }

    // Heading: true heading; else magnetic with variation; else, until a heading is heard, COG.
    std::optional<double> heading = obs.heading_true_deg;
    if (!heading && obs.heading_magnetic_deg && obs.magnetic_variation_deg) {
        heading = std::fmod(*obs.heading_magnetic_deg + *obs.magnetic_variation_deg + 360.0, 360.0);
    }
    if (heading && may_set(t.heading, prio, now_s, hold)) {
        m.heading_rad = *heading * model::deg_to_rad + t.convergence_rad;
        mark(t.heading, prio, now_s);
        t.heading_is_true = true;
    } else if (!heading && obs.cog_true_deg && !t.heading_is_true &&
               may_set(t.heading, prio, now_s, hold)) {
        m.heading_rad = *obs.cog_true_deg * model::deg_to_rad + t.convergence_rad;
        mark(t.heading, prio, now_s);
    }
    // Speed through water is what makes a wake; SOG stands in while no STW is heard.
    if (obs.stw_kn && may_set(t.stw, prio, now_s, hold)) {
        m.speed_mps = *obs.stw_kn * model::knot_mps;
        mark(t.stw, prio, now_s);
        mark(t.speed, prio, now_s);
    } else if (obs.sog_kn && (!t.stw.set || now_s - t.stw.time_s > hold) &&
               may_set(t.speed, prio, now_s, hold)) {
        m.speed_mps = *obs.sog_kn * model::knot_mps;
        mark(t.speed, prio, now_s);
    }
    if (obs.rot_deg_per_min && may_set(t.rot, prio, now_s, hold)) {
        m.rate_of_turn_radps = *obs.rot_deg_per_min / 60.0 * model::deg_to_rad;
        mark(t.rot, prio, now_s);
    }
    // The model's position is the hull centre; AIS reports give where the antenna sits, and
    // the offsets from there are along and across the hull: without a heading or a course
    // there is no direction to apply them in, so the antenna's place stands until one is heard.
    const std::optional<double> psi =
        m.heading_rad
            ? m.heading_rad
            : (vessel.has_heading() ? std::optional{vessel.pose().heading_rad} : std::nullopt);
    const auto hull_centre = [&](double east_m, double north_m, double heading_rad) {
        const double fe = std::sin(heading_rad);
        const double fn = std::cos(heading_rad);
        m.east_m = east_m - t.antenna_forward_m * fe - t.antenna_starboard_m * fn;
        m.north_m = north_m - t.antenna_forward_m * fn + t.antenna_starboard_m * fe;
    };
    if (take_position) {
        t.lat_deg = *obs.lat_deg;
        t.lon_deg = *obs.lon_deg;
        t.has_position = true;
        t.fix_east_m = fix.east_m;
        t.fix_north_m = fix.north_m;
        mark(t.position, prio, now_s);
        if (psi) {
            hull_centre(fix.east_m, fix.north_m, *psi);
        } else {
            m.east_m = fix.east_m;
            m.north_m = fix.north_m;
        }
        t.position_is_antenna = !psi;
        t.beyond_radius = std::hypot(fix.east_m, fix.north_m) > config_.world_radius_m;
        vessel.allow_emission(!t.beyond_radius);
    } else if (t.position_is_antenna && m.heading_rad) {
        // The first heading or course after a fix that had none: the hull centre from where
        // the antenna still stands (a vessel with no heading is not dead-reckoned).
        hull_centre(vessel.pose().east_m, vessel.pose().north_m, *m.heading_rad);
        t.position_is_antenna = false;
    }
    vessel.observe(m);
    ++accepted_;
    return std::nullopt;
}

double Tracker::true_heading_deg(const TrackedVessel& t, double frame_heading_rad) {
    const double deg =
        model::wrap_two_pi(frame_heading_rad - t.convergence_rad) / model::deg_to_rad;
    return deg >= 360.0 ? 0.0 : deg;  // 2π − ε may round up to 360 after the division
}

GeoPose Tracker::geodetic(const TrackedVessel& t, const model::Pose& pose) const {
    // The pose's offset from the fix, in the frame, turned into east and north at the fix.
    const double de = pose.east_m - t.fix_east_m;
    const double dn = pose.north_m - t.fix_north_m;
    const double c = std::cos(t.convergence_rad);
    const double s = std::sin(t.convergence_rad);
    const double east = de * c - dn * s;
    const double north = de * s + dn * c;
    // Then into degrees with the ellipsoid's radii of curvature at the fix: first order in the
    // offset, which stays within metres to a few hundred metres between fixes, so the error
    // (offset² / radius) is under a centimetre; no offset gives the fix exactly.
    const double a = GeographicLib::Constants::WGS84_a();
    const double f = GeographicLib::Constants::WGS84_f();
    const double e2 = f * (2.0 - f);
    const double phi = t.lat_deg * model::deg_to_rad;
    const double sin_phi = std::sin(phi);
    const double w = std::sqrt(1.0 - e2 * sin_phi * sin_phi);
    const double meridian_m = a * (1.0 - e2) / (w * w * w);
    const double normal_m = a / w;
    GeoPose g;
    g.lat_deg = t.lat_deg;
    g.lon_deg = t.lon_deg;
    if (east != 0.0 || north != 0.0) {
        g.lat_deg += north / meridian_m / model::deg_to_rad;
        const double cos_phi = std::cos(phi);
        if (cos_phi > 1e-9) g.lon_deg += east / (normal_m * cos_phi) / model::deg_to_rad;
        if (g.lon_deg > 180.0) g.lon_deg -= 360.0;
        if (g.lon_deg < -180.0) g.lon_deg += 360.0;
        g.lat_deg = std::clamp(g.lat_deg, -90.0, 90.0);
    }
    g.heading_true_deg = true_heading_deg(t, pose.heading_rad);
    return g;
}

std::size_t Tracker::beyond_radius() const noexcept {
    std::size_t n = 0;
    for (const auto& [key, e] : entries_) n += e.vessel.beyond_radius ? 1U : 0U;
    return n;
}

void Tracker::prune() {
    for (auto it = entries_.begin(); it != entries_.end();) {
        if (fleet_.find(it->first) != nullptr) {
            ++it;
            continue;
        }
        it = forget(it);
    }
}

void Tracker::reconfigure(TrackerConfig config) {
    config_ = std::move(config);
    for (auto& [key, e] : entries_) {
        TrackedVessel& t = e.vessel;
        t.size.set = t.size.set && t.length_m > 0.0;  // AIS sizes stay; the table is re-read
        apply_class(t);
        const bool beyond =
            t.has_position && std::hypot(t.fix_east_m, t.fix_north_m) > config_.world_radius_m;
        t.beyond_radius = beyond;
        if (model::WakeVessel* wv = fleet_.find(key)) wv->vessel().allow_emission(!beyond);
    }
}

const TrackedVessel* Tracker::find(std::string_view key) const {
    const auto it = entries_.find(std::string{key});
    return it == entries_.end() ? nullptr : &it->second.vessel;
}

}  // namespace wake::track
