// AIS sentences, reassembly, message decoding and observations: see ais.hpp. Bit offsets below
// are ITU-R M.1371-5 Annex 8 as gpsd's AIVDM/AIVDO protocol decoding lists them (first bit 0).
#include "codec/ais.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace wake::codec::ais {

// ---------------------------------------------------------------------------------------------
// Bits

namespace {

/// IEC 61162-1 6-bit armouring: '0'..'W' carry 0..39, '`'..'w' carry 40..63; -1 for any
/// other byte. A table: payloads are read a character at a time.
constexpr auto armour_values = [] {
    std::array<std::int8_t, 256> t{};
    for (std::size_t c = 0; c < t.size(); ++c) {
        t[c] = c >= '0' && c <= 'W'   ? static_cast<std::int8_t>(c - '0')
               : c >= '`' && c <= 'w' ? static_cast<std::int8_t>(c - '`' + 40)
                                      : std::int8_t{-1};
    }
    return t;
}();

constexpr int armour_value(char c) noexcept {
    return armour_values[static_cast<unsigned char>(c)];
}

/// ITU-R M.1371 6-bit ASCII: 0..31 are '@'..'_', 32..63 are ' '..'?'.
constexpr char sixbit_char(std::uint32_t v) noexcept {
    return static_cast<char>(v < 32 ? v + 64 : v);
}

}  // namespace

Result<void> Bits::append(std::string_view armoured, unsigned fill_bits) noexcept {
    if (fill_bits > 5 || (armoured.empty() && fill_bits != 0)) return Error::bad_fill_bits;
    const std::size_t added = armoured.size() * 6;
    if (size_ + added > max_payload_bits + fill_bits) return Error::payload_too_long;
    for (const char c : armoured) {
        if (armour_value(c) < 0) return Error::bad_payload_character;
    }
    // Six bits at a time, most significant first, gathered into whole bytes; the bits of the
    // last byte past the end are kept as they were.
    std::size_t at = size_ >> 3;
    auto pending = static_cast<unsigned>(size_ & 7U);  // bits of bytes_[at] already written
    std::uint32_t acc = pending == 0 ? 0U : bytes_[at] >> (8U - pending);
    for (const char c : armoured) {
        acc = (acc << 6 | static_cast<std::uint32_t>(armour_value(c))) & 0x3FFFU;
        pending += 6;
        if (pending >= 8) {
            pending -= 8;
            bytes_[at++] = static_cast<std::uint8_t>(acc >> pending);
        }
    }
    if (pending > 0) {
        const std::uint32_t keep = (1U << (8U - pending)) - 1U;
        bytes_[at] =
            static_cast<std::uint8_t>((acc << (8U - pending) & ~keep) | (bytes_[at] & keep));
    }
    size_ += added - fill_bits;
    return {};
}

std::uint32_t Bits::get(std::size_t start, std::size_t width) const noexcept {
    const std::size_t end = std::min(start + width, size_);
    if (end <= start) return 0;
    // The (at most five) bytes that hold bits start..end-1, then the field shifted down.
    const std::size_t first = start >> 3;
    const std::size_t last = (end - 1) >> 3;
    std::uint64_t window = 0;
    for (std::size_t i = first; i <= last; ++i) window = window << 8 | bytes_[i];
    const std::size_t n = end - start;
    const std::uint64_t field = window >> ((last + 1) * 8 - end);
    return static_cast<std::uint32_t>(field & ((std::uint64_t{1} << n) - 1U));
}

std::int32_t Bits::get_signed(std::size_t start, std::size_t width) const noexcept {
    const std::size_t present = start >= size_ ? 0 : std::min(width, size_ - start);
    std::uint32_t v = get(start, width);
    if (present > 0 && present < 32 && ((v >> (present - 1)) & 1U)) v |= ~0U << present;
    return static_cast<std::int32_t>(v);
}

std::string Bits::text(std::size_t start, std::size_t chars) const {
    std::string s;
    s.reserve(chars);
    for (std::size_t i = 0; i < chars; ++i) {
        const char c = sixbit_char(get(start + 6 * i, 6));
        if (c == '@') break;
        s.push_back(c);
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

// ---------------------------------------------------------------------------------------------
// Messages

const Header& header(const Message& message) noexcept {
    return std::visit([](const auto& m) -> const Header& { return m.header; }, message);
}

namespace {

template <class T>
T field(const Bits& b, std::size_t start, std::size_t width) noexcept {
    return static_cast<T>(b.get(start, width));
}

Dimensions dimensions_at(const Bits& b, std::size_t start) noexcept {
    return {field<std::uint16_t>(b, start, 9), field<std::uint16_t>(b, start + 9, 9),
            field<std::uint8_t>(b, start + 18, 6), field<std::uint8_t>(b, start + 24, 6)};
}

PositionReportA position_report_a(const Bits& b, Header h) noexcept {
    PositionReportA m;
    m.header = h;
    m.nav_status = field<std::uint8_t>(b, 38, 4);
    m.rot_indicator = static_cast<std::int8_t>(b.get_signed(42, 8));
    m.sog_tenth_kn = field<std::uint16_t>(b, 50, 10);
    m.position_accuracy = b.get(60, 1) != 0;
    m.lon_ten_thousandth_min = b.get_signed(61, 28);
    m.lat_ten_thousandth_min = b.get_signed(89, 27);
    m.cog_tenth_deg = field<std::uint16_t>(b, 116, 12);
    m.heading_deg = field<std::uint16_t>(b, 128, 9);
    m.utc_second = field<std::uint8_t>(b, 137, 6);
    m.maneuver = field<std::uint8_t>(b, 143, 2);
    m.raim = b.get(148, 1) != 0;
    m.radio_status = b.get(149, 19);
    return m;
}

StaticVoyageData static_voyage_data(const Bits& b, Header h) {
    StaticVoyageData m;
    m.header = h;
    m.ais_version = field<std::uint8_t>(b, 38, 2);
    m.imo = b.get(40, 30);
    m.callsign = b.text(70, 7);
    m.name = b.text(112, 20);
    m.ship_type = field<std::uint8_t>(b, 232, 8);
    m.dimensions = dimensions_at(b, 240);
    m.epfd = field<std::uint8_t>(b, 270, 4);
    m.eta_month = field<std::uint8_t>(b, 274, 4);
    m.eta_day = field<std::uint8_t>(b, 278, 5);
    m.eta_hour = field<std::uint8_t>(b, 283, 5);
    m.eta_minute = field<std::uint8_t>(b, 288, 6);
    m.draught_tenth_m = field<std::uint8_t>(b, 294, 8);
    m.destination = b.text(302, 20);
    m.dte = b.get(422, 1) != 0;
    return m;
}

/// Types 18 and 19 share their first 139 bits.
template <class M>
void class_b_position(const Bits& b, M& m) noexcept {
    m.reserved = field<std::uint8_t>(b, 38, 8);
    m.sog_tenth_kn = field<std::uint16_t>(b, 46, 10);
    m.position_accuracy = b.get(56, 1) != 0;
    m.lon_ten_thousandth_min = b.get_signed(57, 28);
    m.lat_ten_thousandth_min = b.get_signed(85, 27);
    m.cog_tenth_deg = field<std::uint16_t>(b, 112, 12);
    m.heading_deg = field<std::uint16_t>(b, 124, 9);
    m.utc_second = field<std::uint8_t>(b, 133, 6);
}

PositionReportB position_report_b(const Bits& b, Header h) noexcept {
    PositionReportB m;
    m.header = h;
    class_b_position(b, m);
    m.regional = field<std::uint8_t>(b, 139, 2);
    m.cs_unit = b.get(141, 1) != 0;
    m.display = b.get(142, 1) != 0;
    m.dsc = b.get(143, 1) != 0;
    m.band = b.get(144, 1) != 0;
    m.accepts_message_22 = b.get(145, 1) != 0;
    m.assigned = b.get(146, 1) != 0;
    m.raim = b.get(147, 1) != 0;
    m.radio_status = b.get(148, 20);
    return m;
}

ExtendedReportB extended_report_b(const Bits& b, Header h) {
    ExtendedReportB m;
    m.header = h;
    class_b_position(b, m);
    m.regional = field<std::uint8_t>(b, 139, 4);
    m.name = b.text(143, 20);
    m.ship_type = field<std::uint8_t>(b, 263, 8);
    m.dimensions = dimensions_at(b, 271);
    m.epfd = field<std::uint8_t>(b, 301, 4);
    m.raim = b.get(305, 1) != 0;
    m.dte = b.get(306, 1) != 0;
    m.assigned = b.get(307, 1) != 0;
    return m;
}

StaticDataB static_data_b(const Bits& b, Header h) {
    StaticDataB m;
    m.header = h;
    m.ship_type = field<std::uint8_t>(b, 40, 8);
    m.vendor_id = b.text(48, 7);
    m.unit_model = field<std::uint8_t>(b, 66, 4);
    m.serial_number = b.get(70, 20);
    m.callsign = b.text(90, 7);
    if (is_auxiliary_craft(h.mmsi)) {
        m.mothership_mmsi = b.get(132, 30);
    } else {
        m.dimensions = dimensions_at(b, 132);
    }
    return m;
}

/// Shortest payload accepted per type. The standard lengths, except where real transmitters
/// send less and gpsd 3.22 accepts it, so that the two agree on what is too short: type 1..3
/// down to 163 bits (a radio status cut short; gpsd's sample.aivdm has one) and type 5 down
/// to 420 (70 characters with no fill bits, losing dte and the spare bit). Missing bits read
/// as 0. Longer payloads are accepted and the surplus ignored.
constexpr std::size_t min_bits(std::uint32_t type, std::uint32_t part) noexcept {
    switch (type) {
        case 1:
        case 2:
        case 3:
            return 163;
        case 5:
            return 420;
        case 18:
            return 168;
        case 19:
            return 312;
        case 24:
            return part == 0 ? 160 : 168;
        default:
            return 38;  // the header
    }
}

}  // namespace

Result<Message> decode(const Bits& bits) {
    if (bits.size() < 6) return Error::payload_too_short;
    const std::uint32_t type = bits.get(0, 6);
    if (type == 0 || type > 27) return Error::unknown_type;
    const std::uint32_t part = type == 24 ? bits.get(38, 2) : 0;
    if (bits.size() < min_bits(type, part)) return Error::payload_too_short;
    const Header h{static_cast<std::uint8_t>(type), field<std::uint8_t>(bits, 6, 2),
                   bits.get(8, 30)};
    switch (type) {
        case 1:
        case 2:
        case 3:
            return position_report_a(bits, h);
        case 5:
            return static_voyage_data(bits, h);
        case 18:
            return position_report_b(bits, h);
        case 19:
            return extended_report_b(bits, h);
        case 24:
            if (part == 0) return StaticDataA{h, bits.text(40, 20)};
            if (part == 1) return static_data_b(bits, h);
            return Error::bad_field;  // parts 2 and 3 are not defined
        default:
            return OtherMessage{h};
    }
}

// ---------------------------------------------------------------------------------------------
// Sentences

namespace {

/// A one-digit field in min..max.
std::optional<std::uint8_t> digit(std::string_view s, int min, int max) noexcept {
    if (s.size() != 1 || s[0] < '0' + min || s[0] > '0' + max) return std::nullopt;
    return static_cast<std::uint8_t>(s[0] - '0');
}

}  // namespace

Result<Fragment> parse_fragment(std::string_view line, const nmea::ParseOptions& options) noexcept {
    const Result<nmea::Frame> framed = nmea::frame(line, options);
    if (!framed) return framed.error();
    const nmea::Frame& f = *framed;
    if (f.start != '!' || (f.formatter != "VDM" && f.formatter != "VDO")) {
        return Error::unknown_sentence;
    }
    // IEC 61162-1:2011 §8.3.90: count, number, sequential id, channel, payload, fill bits.
    if (f.field_count() < 6) return Error::too_few_fields;
    if (f.field_count() > 6) return Error::too_many_fields;
    Fragment frag;
    frag.talker = f.talker;
    frag.own_ship = f.formatter == "VDO";
    const auto count = digit(f.field(0), 1, 9);
    if (!count) return Error::bad_fragment;
    const auto number = digit(f.field(1), 1, *count);
    if (!number) return Error::bad_fragment;
    frag.count = *count;
    frag.number = *number;
    if (!f.field(2).empty()) {
        frag.sequence_id = digit(f.field(2), 0, 9);
        if (!frag.sequence_id) return Error::bad_fragment;
    }
    if (f.field(3).size() > 1) return Error::bad_field;
    frag.channel = f.field(3).empty() ? '\0' : f.field(3)[0];
    frag.payload = f.field(4);
    const auto fill = digit(f.field(5), 0, 5);
    if (!fill || (*fill != 0 && frag.number != frag.count)) return Error::bad_fill_bits;
    frag.fill_bits = *fill;
    return frag;
}

// ---------------------------------------------------------------------------------------------
// Assembler

Assembler::Assembler(AssemblerOptions options) : options_(options) {
    options_.max_pending = std::max<std::size_t>(options_.max_pending, 1);
    pending_.reserve(options_.max_pending);  // no allocation once running
}

void Assembler::drop(std::size_t index) noexcept {
    if (index + 1 != pending_.size()) pending_[index] = std::move(pending_.back());
    pending_.pop_back();
}

Result<std::optional<Assembled>> Assembler::push(const Fragment& fragment, double now_s) {
    const auto talker = [&] {
        std::array<char, 2> t{};
        std::copy_n(fragment.talker.begin(), std::min<std::size_t>(2, fragment.talker.size()),
                    t.begin());
        return t;
    };
    if (fragment.count == 1) {
        Assembled whole;
        if (const Result<void> r = whole.bits.append(fragment.payload, fragment.fill_bits); !r) {
            return r.error();
        }
        whole.own_ship = fragment.own_ship;
        whole.channel = fragment.channel;
        whole.talker = talker();
        return std::optional<Assembled>{std::move(whole)};
    }

    const std::uint8_t sequence_id = fragment.sequence_id.value_or(10);
    const auto same_key = [&](const Pending& p) {
        return p.sequence_id == sequence_id && p.channel == fragment.channel &&
               p.own_ship == fragment.own_ship;
    };
    const auto expired = [&](const Pending& p) { return now_s - p.started_s > options_.timeout_s; };
    // Messages whose fragments stopped coming are dropped silently here, and counted; the one
    // this fragment belongs to is left for the checks below, which report it.
    for (std::size_t i = 0; i < pending_.size();) {
        if (!same_key(pending_[i]) && expired(pending_[i])) {
            ++stats_.timed_out;
            drop(i);
        } else {
            ++i;
        }
    }
    const auto it = std::find_if(pending_.begin(), pending_.end(), same_key);
    const std::size_t found = static_cast<std::size_t>(it - pending_.begin());

    if (fragment.number == 1) {
        if (it != pending_.end()) {
            ++stats_.abandoned;
            drop(found);
        }
        if (pending_.size() >= options_.max_pending) {
            const auto oldest = std::min_element(
                pending_.begin(), pending_.end(),
                [](const Pending& a, const Pending& b) { return a.started_s < b.started_s; });
            ++stats_.evicted;
            drop(static_cast<std::size_t>(oldest - pending_.begin()));
        }
        Pending p;
        p.sequence_id = sequence_id;
        p.channel = fragment.channel;
        p.own_ship = fragment.own_ship;
        p.count = fragment.count;
        p.next = 2;
        p.started_s = now_s;
        p.message.own_ship = fragment.own_ship;
        p.message.channel = fragment.channel;
        p.message.talker = talker();
        if (const Result<void> r = p.message.bits.append(fragment.payload, fragment.fill_bits);
            !r) {
            return r.error();
        }
        pending_.push_back(std::move(p));
        return std::optional<Assembled>{};
    }

    if (it == pending_.end()) return Error::fragment_out_of_order;  // its start was lost
    Pending& p = pending_[found];
    if (expired(p)) {
        drop(found);
        return Error::fragment_timeout;
    }
    if (fragment.count != p.count || fragment.number != p.next) {
        drop(found);
        return Error::fragment_out_of_order;
    }
    if (const Result<void> r = p.message.bits.append(fragment.payload, fragment.fill_bits); !r) {
        drop(found);
        return r.error();
    }
    if (fragment.number < fragment.count) {
        ++p.next;
        return std::optional<Assembled>{};
    }
    Assembled whole = std::move(p.message);
    drop(found);
    return std::optional<Assembled>{std::move(whole)};
}

// ---------------------------------------------------------------------------------------------
// Decoder

Decoder::Decoder(AssemblerOptions assembly, nmea::ParseOptions sentence)
    : sentence_(sentence), assembler_(assembly) {}

Result<std::optional<Decoded>> Decoder::push(std::string_view line, double now_s) {
    const Result<Fragment> fragment = parse_fragment(line, sentence_);
    if (!fragment) return fragment.error();
    Result<std::optional<Assembled>> assembled = assembler_.push(*fragment, now_s);
    if (!assembled) return assembled.error();
    if (!assembled->has_value()) return std::optional<Decoded>{};
    const Assembled& whole = **assembled;
    Result<Message> message = decode(whole.bits);
    if (!message) return message.error();
    return std::optional<Decoded>{Decoded{std::move(*message), whole.own_ship, whole.channel,
                                          std::string(whole.talker.data(), 2)}};
}

// ---------------------------------------------------------------------------------------------
// Observations

std::optional<double> rot_deg_per_min(std::int8_t rot_indicator) noexcept {
    if (rot_indicator == rot_not_available || rot_indicator == rot_fast_left ||
        rot_indicator == rot_fast_right) {
        return std::nullopt;
    }
    const double root = rot_indicator / 4.733;
    return std::copysign(root * root, root);
}

namespace {

constexpr double ten_thousandth_min_per_deg = 600000.0;

// A report's fields drop themselves when out of range: the report still says who the vessel
// is and the rest of its motion. Only the not-available codes are silent.
void set_position(Observation& o, std::int32_t lon, std::int32_t lat) {
    if (lon == lon_not_available || lat == lat_not_available) return;
    if (std::abs(lon) > 180 * 600000 || std::abs(lat) > 90 * 600000) {
        o.dropped.add(DroppedField::position, DropReason::out_of_range);
        return;
    }
    o.lon_deg = lon / ten_thousandth_min_per_deg;
    o.lat_deg = lat / ten_thousandth_min_per_deg;
}

void set_motion(Observation& o, std::uint16_t sog, std::uint16_t cog, std::uint16_t heading) {
    if (sog != sog_not_available) o.sog_kn = sog / 10.0;  // 1022: "102.2 kn or more"
    if (cog < cog_not_available) {
        o.cog_true_deg = cog / 10.0;
    } else if (cog > cog_not_available) {  // 3601..4095: not a course
        o.dropped.add(DroppedField::cog, DropReason::out_of_range);
    }
    if (heading < 360) {
        o.heading_true_deg = heading;
    } else if (heading != heading_not_available) {  // 360..510, 512..
        o.dropped.add(DroppedField::heading_true, DropReason::out_of_range);
    }
}

void set_text(std::optional<std::string>& out, const std::string& text) {
    if (!text.empty()) out = text;
}

void set_ship_type(Observation& o, std::uint8_t ship_type) {
    if (ship_type != 0) o.ship_type = ship_type;
}

void set_dimensions(Observation& o, const Dimensions& d) {
    if (d.to_bow_m == 0 && d.to_stern_m == 0 && d.to_port_m == 0 && d.to_starboard_m == 0) {
        return;
    }
    o.to_bow_m = d.to_bow_m;
    o.to_stern_m = d.to_stern_m;
    o.to_port_m = d.to_port_m;
    o.to_starboard_m = d.to_starboard_m;
}

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

Result<Observation> to_observation(const Decoded& decoded) {
    const Header& h = header(decoded.message);
    Observation o;
    o.identity = decoded.own_ship ? Identity::own_ship : Identity::mmsi;
    o.mmsi = h.mmsi;
    o.talker = decoded.talker;
    o.sentence = decoded.own_ship ? "VDO:" : "VDM:";
    o.sentence += std::to_string(h.type);
    const bool supported =
        std::visit(Overloaded{
                       [&](const PositionReportA& m) {
                           set_position(o, m.lon_ten_thousandth_min, m.lat_ten_thousandth_min);
                           set_motion(o, m.sog_tenth_kn, m.cog_tenth_deg, m.heading_deg);
                           o.rot_deg_per_min = rot_deg_per_min(m.rot_indicator);
                           return true;
                       },
                       [&](const StaticVoyageData& m) {
                           set_text(o.name, m.name);
                           set_text(o.callsign, m.callsign);
                           set_ship_type(o, m.ship_type);
                           set_dimensions(o, m.dimensions);
                           if (m.draught_tenth_m != 0) o.draught_m = m.draught_tenth_m / 10.0;
                           return true;
                       },
                       [&](const PositionReportB& m) {
                           set_position(o, m.lon_ten_thousandth_min, m.lat_ten_thousandth_min);
                           set_motion(o, m.sog_tenth_kn, m.cog_tenth_deg, m.heading_deg);
                           return true;
                       },
                       [&](const ExtendedReportB& m) {
                           set_position(o, m.lon_ten_thousandth_min, m.lat_ten_thousandth_min);
                           set_motion(o, m.sog_tenth_kn, m.cog_tenth_deg, m.heading_deg);
                           set_text(o.name, m.name);
                           set_ship_type(o, m.ship_type);
                           set_dimensions(o, m.dimensions);
                           return true;
                       },
                       [&](const StaticDataA& m) {
                           set_text(o.name, m.name);
                           return true;
                       },
                       [&](const StaticDataB& m) {
                           set_ship_type(o, m.ship_type);
                           set_text(o.callsign, m.callsign);
                           set_dimensions(o, m.dimensions);
                           o.mothership_mmsi = m.mothership_mmsi;
                           return true;
                       },
                       [&](const OtherMessage&) { return false; },
                   },
                   decoded.message);
    if (!supported) return Error::unsupported_type;
    return o;
}

}  // namespace wake::codec::ais
