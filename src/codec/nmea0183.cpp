// NMEA 0183 sensor sentences: see nmea0183.hpp. Field positions below count the data fields
// after the address, from 0, as IEC 61162-1:2011 §8.3 (NMEA 0183 v4.10) lists them.
#include "codec/nmea0183.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <system_error>

namespace wake::codec::nmea {

namespace {

using Fields = std::span<const std::string_view>;
using Number = Result<std::optional<double>>;

constexpr double knots_per_kmh = 1.0 / 1.852;  // 1 international nautical mile = 1852 m

constexpr bool is_digit(char c) noexcept {
    return c >= '0' && c <= '9';
}

constexpr bool all_digits(std::string_view s) noexcept {
    for (const char c : s) {
        if (!is_digit(c)) return false;
    }
    return !s.empty();
}

constexpr int digits_value(std::string_view s) noexcept {
    int v = 0;
    for (const char c : s) v = v * 10 + (c - '0');
    return v;
}

/// An NMEA decimal field: optional `-`, digits, at most one `.`. Empty is "no data", not an
/// error. Checked by hand first because from_chars would also take "inf", "nan" and "1e5".
Number number(std::string_view s) noexcept {
    if (s.empty()) return std::optional<double>{};
    std::size_t i = s[0] == '-' ? 1 : 0;
    bool digit = false;
    bool dot = false;
    for (; i < s.size(); ++i) {
        if (is_digit(s[i])) {
            digit = true;
        } else if (s[i] == '.' && !dot) {
            dot = true;
        } else {
            return Error::bad_field;
        }
    }
    if (!digit) return Error::bad_field;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || end != s.data() + s.size()) return Error::bad_field;
    return std::optional<double>{v};
}

/// A direction in degrees, 0..360 (360 is north, as some senders write it).
Number angle_deg(std::string_view s) noexcept {
    Number n = number(s);
    if (!n || !n->has_value()) return n;
    const double v = **n;
    if (v < 0.0 || v > 360.0) return Error::out_of_range;
    return std::optional<double>{v == 360.0 ? 0.0 : v};
}

Number speed(std::string_view s) noexcept {
    Number n = number(s);
    if (!n || !n->has_value()) return n;
    if (**n < 0.0) return Error::out_of_range;
    return n;
}

double wrap_deg(double deg) noexcept {
    double v = std::fmod(deg, 360.0);
    if (v < 0.0) v += 360.0;
    return v;
}

/// The unit or reference letter after a value ("T", "N", "K"): empty or exactly `expected`.
Result<void> letter(std::string_view s, char expected) noexcept {
    if (s.empty() || (s.size() == 1 && s[0] == expected)) return {};
    return Error::bad_field;
}

/// A status field: A = data valid, V = data invalid.
Result<void> status(std::string_view s) noexcept {
    if (s == "A") return {};
    if (s == "V") return Error::invalid_status;
    return Error::bad_field;
}

/// The NMEA 2.3+ mode indicator (RMC, GLL, VTG): absent in older senders; N = not valid.
Result<void> mode(std::string_view s) noexcept {
    if (s.empty()) return {};
    if (s.size() != 1) return Error::bad_field;
    switch (s[0]) {
        case 'A':
        case 'D':
        case 'E':
        case 'F':
        case 'M':
        case 'P':
        case 'R':
        case 'S':
            return {};
        case 'N':
            return Error::invalid_status;
        default:
            return Error::bad_field;
    }
}

/// A magnetic deviation or variation: degrees, then E (positive) or W.
Number east_west(std::string_view value, std::string_view dir) noexcept {
    if (value.empty() && dir.empty()) return std::optional<double>{};
    if (value.empty() || dir.size() != 1) return Error::bad_field;
    Number n = number(value);
    if (!n) return n;
    const double v = **n;
    if (v < 0.0 || v > 180.0) return Error::out_of_range;
    if (dir[0] == 'E') return std::optional<double>{v};
    if (dir[0] == 'W') return std::optional<double>{-v};
    return Error::bad_field;
}

/// `ddmm.mmm,N` or `dddmm.mmm,E`: degrees and decimal minutes, then the hemisphere.
Number coordinate(std::string_view value, std::string_view hemisphere, double max_deg,
                  char positive, char negative) noexcept {
    if (value.empty() && hemisphere.empty()) return std::optional<double>{};
    if (value.empty() || hemisphere.size() != 1 || value[0] == '-') return Error::bad_field;
    Number n = number(value);
    if (!n) return n;
    const double v = **n;
    const double degrees = std::floor(v / 100.0);
    const double minutes = v - degrees * 100.0;
    if (minutes >= 60.0) return Error::out_of_range;
    const double deg = degrees + minutes / 60.0;
    if (deg > max_deg) return Error::out_of_range;
    if (hemisphere[0] == positive) return std::optional<double>{deg};
    if (hemisphere[0] == negative) return std::optional<double>{-deg};
    return Error::bad_field;
}

/// `hhmmss` or `hhmmss.ss`, UTC, as seconds of the day (second 60 allowed: leap second).
Number utc_time(std::string_view s) noexcept {
    if (s.empty()) return std::optional<double>{};
    if (s.size() < 6 || !all_digits(s.substr(0, 6))) return Error::bad_field;
    if (s.size() > 6 && (s[6] != '.' || (s.size() > 7 && !all_digits(s.substr(7))))) {
        return Error::bad_field;
    }
    const int hours = digits_value(s.substr(0, 2));
    const int minutes = digits_value(s.substr(2, 2));
    Number seconds = number(s.substr(4));
    if (!seconds) return seconds;
    if (hours > 23 || minutes > 59 || **seconds >= 61.0) return Error::out_of_range;
    return std::optional<double>{hours * 3600.0 + minutes * 60.0 + **seconds};
}

Result<std::optional<std::int32_t>> make_date(int year, int month, int day) noexcept {
    if (month < 1 || month > 12 || day < 1 || day > 31) return Error::out_of_range;
    return std::optional<std::int32_t>{year * 10000 + month * 100 + day};
}

/// The RMC date: `ddmmyy` as NMEA 0183 defines it, or `yyyymmdd` as Bridge Command 5.11 writes
/// it (src/NMEA.cpp formats the year, month and day of its timestamp with no separator;
/// tests/replay/nmea0183/bc-5.11.log). Two-digit years are 1980..2079: GPS time began in 1980.
Result<std::optional<std::int32_t>> rmc_date(std::string_view s) noexcept {
    if (s.empty()) return std::optional<std::int32_t>{};
    if (!all_digits(s)) return Error::bad_field;
    if (s.size() == 6) {
        const int yy = digits_value(s.substr(4, 2));
        return make_date(yy < 80 ? 2000 + yy : 1900 + yy, digits_value(s.substr(2, 2)),
                         digits_value(s.substr(0, 2)));
    }
    if (s.size() == 8) {
        return make_date(digits_value(s.substr(0, 4)), digits_value(s.substr(4, 2)),
                         digits_value(s.substr(6, 2)));
    }
    return Error::bad_field;
}

/// Whether a field is written all in nines ("999.9", "99.99", "-9999"): with a value out of
/// the field's range, a receiver's "unknown" rather than a broken value.
constexpr bool all_nines(std::string_view s) noexcept {
    if (!s.empty() && s[0] == '-') s.remove_prefix(1);
    int nines = 0;
    for (const char c : s) {
        if (c == '9') {
            ++nines;
        } else if (c != '.') {
            return false;
        }
    }
    return nines >= 2;
}

/// A field that only drops itself: out of range, it becomes unknown and is named in
/// Observation::dropped, and the sentence keeps its other fields (gpsd keeps an RMC's fix
/// when its variation is 999.9). Syntax errors still reject the sentence: a field that does
/// not parse says the line is not what it claims to be.
template <class T>
Result<std::optional<T>> droppable(Result<std::optional<T>> value, std::string_view raw,
                                   DroppedField field, Observation& o) noexcept {
    if (value || value.error() != Error::out_of_range) return value;
    // Once per field: VHW and VTG carry one speed twice (knots and km/h).
    if (!o.dropped.contains(field)) {
        o.dropped.add(field, all_nines(raw) ? DropReason::sentinel : DropReason::out_of_range);
    }
    return std::optional<T>{};
}

/// Why a sentence with nothing left to say is refused: out_of_range when its fields were
/// there but dropped, empty_field when they were empty.
Error nothing_left(const Observation& o) noexcept {
    return o.dropped.empty() ? Error::empty_field : Error::out_of_range;
}

// One function per formatter. Each checks the sender's validity flags first (so a sentence
// marked invalid is reported as such even when its other fields are empty), then the fields.
// The fields that define a sentence (its status, an RMC's position, an HDT's heading) reject
// it when out of range; the others are droppable() (docs/daemon.md, "Fields that drop
// themselves").

#define WAKE_TRY(var, expr) \
    auto var = (expr);      \
    if (!var) return var.error()
#define WAKE_CHECK(expr) \
    if (const auto wake_check_ = (expr); !wake_check_) return wake_check_.error()
#define WAKE_TRY_FIELD(var, expr, raw, field)                    \
    auto var = droppable((expr), (raw), DroppedField::field, o); \
    if (!var) return var.error()

Result<void> hdt(Fields f, Observation& o) noexcept {
    WAKE_CHECK(letter(f[1], 'T'));
    WAKE_TRY(heading, angle_deg(f[0]));
    if (!*heading) return Error::empty_field;
    o.heading_true_deg = *heading;
    return {};
}

/// THS mode: A autonomous, E estimated, M manual, S simulator, V not valid.
Result<void> ths(Fields f, Observation& o) noexcept {
    const std::string_view m = f[1];
    if (m == "V") return Error::invalid_status;
    if (m != "A" && m != "E" && m != "M" && m != "S") return Error::bad_field;
    WAKE_TRY(heading, angle_deg(f[0]));
    if (!*heading) return Error::empty_field;
    o.heading_true_deg = *heading;
    return {};
}

/// HDG: magnetic sensor heading, deviation, variation. Magnetic heading = sensor + deviation;
/// true heading = magnetic + variation, only when the sender gives the variation. A dropped
/// deviation counts as none given (the sensor heading is the magnetic heading), as an empty
/// one does; a dropped variation gives no true heading.
Result<void> hdg(Fields f, Observation& o) noexcept {
    WAKE_TRY(sensor, angle_deg(f[0]));
    WAKE_TRY_FIELD(deviation, east_west(f[1], f[2]), f[1], magnetic_deviation);
    WAKE_TRY_FIELD(variation, east_west(f[3], f[4]), f[3], magnetic_variation);
    if (!*sensor) return Error::empty_field;
    const double magnetic = wrap_deg(**sensor + deviation->value_or(0.0));
    o.heading_magnetic_deg = magnetic;
    if (*variation) {
        o.magnetic_variation_deg = **variation;
        o.heading_true_deg = wrap_deg(magnetic + **variation);
    }
    return {};
}

/// VHW: heading true, T, heading magnetic, M, speed through water in knots, N, in km/h, K.
Result<void> vhw(Fields f, Observation& o) noexcept {
    WAKE_CHECK(letter(f[1], 'T'));
    WAKE_CHECK(letter(f[3], 'M'));
    WAKE_CHECK(letter(f[5], 'N'));
    WAKE_CHECK(letter(f[7], 'K'));
    WAKE_TRY_FIELD(heading_true, angle_deg(f[0]), f[0], heading_true);
    WAKE_TRY_FIELD(heading_magnetic, angle_deg(f[2]), f[2], heading_magnetic);
    WAKE_TRY_FIELD(knots, speed(f[4]), f[4], stw);
    WAKE_TRY_FIELD(kmh, speed(f[6]), f[6], stw);
    if (!*heading_true && !*heading_magnetic && !*knots && !*kmh) return nothing_left(o);
    o.heading_true_deg = *heading_true;
    o.heading_magnetic_deg = *heading_magnetic;
    if (*knots) {
        o.stw_kn = *knots;
    } else if (*kmh) {
        o.stw_kn = **kmh * knots_per_kmh;
    }
    return {};
}

/// VTG: COG true, T, COG magnetic, M, SOG knots, N, SOG km/h, K, mode (NMEA 2.3+).
Result<void> vtg(Fields f, Observation& o) noexcept {
    if (f.size() > 8) WAKE_CHECK(mode(f[8]));
    WAKE_CHECK(letter(f[1], 'T'));
    WAKE_CHECK(letter(f[3], 'M'));
    WAKE_CHECK(letter(f[5], 'N'));
    WAKE_CHECK(letter(f[7], 'K'));
    WAKE_TRY_FIELD(cog, angle_deg(f[0]), f[0], cog);
    // The magnetic course is checked (a field that does not parse rejects the line) but not
    // kept, so one out of range drops nothing the observation would have had.
    auto cog_magnetic = angle_deg(f[2]);
    if (!cog_magnetic && cog_magnetic.error() != Error::out_of_range) return cog_magnetic.error();
    WAKE_TRY_FIELD(knots, speed(f[4]), f[4], sog);
    WAKE_TRY_FIELD(kmh, speed(f[6]), f[6], sog);
    if (!*cog && !*knots && !*kmh) return nothing_left(o);
    o.cog_true_deg = *cog;
    if (*knots) {
        o.sog_kn = *knots;
    } else if (*kmh) {
        o.sog_kn = **kmh * knots_per_kmh;
    }
    return {};
}

/// Whether an RMC's eleventh field is a mode indicator standing where the variation's E/W
/// should be: receivers that leave the direction field out altogether write 11 fields, the
/// mode last. Motorola T805 (SiRF III): `...,181207,0,A*77`
/// (../shared/corpora/gpsd-daemon/motorola-t805.log); Saab R4: `...,010611,,A*6A`
/// (saab-r4.log). gpsd decodes both. E and W are never mode letters, so it is unambiguous.
bool rmc_mode_in_direction_field(Fields f) noexcept {
    return f.size() == 11 && f[10].size() == 1 && f[10][0] != 'E' && f[10][0] != 'W';
}

/// The variation of an RMC: gpsd's leniency where the meaning is clear. An empty value with a
/// direction letter (`,,W,` from a u-blox-style receiver) and a 0 without a direction are "no
/// variation" and "0°"; a non-zero value without a direction has no sign and is dropped.
Number rmc_variation(std::string_view value, std::string_view dir) noexcept {
    if (value.empty()) {
        if (dir.empty() || dir == "E" || dir == "W") return std::optional<double>{};
        return Error::bad_field;
    }
    if (dir.empty()) {
        Number n = number(value);
        if (!n) return n;
        if (**n < 0.0 || **n > 180.0) return Error::out_of_range;
        return **n == 0.0 ? n : Number{std::optional<double>{}};
    }
    return east_west(value, dir);
}

/// RMC: time, status, lat, N/S, lon, E/W, SOG kn, COG true, date, variation, E/W, mode (2.3+),
/// navigational status (4.1+, not used). Older senders stop after the variation's E/W (11
/// fields); some leave the E/W out and put the mode there (rmc_mode_in_direction_field).
Result<void> rmc(Fields f, Observation& o) noexcept {
    WAKE_CHECK(status(f[1]));
    const bool shifted = rmc_mode_in_direction_field(f);
    if (shifted) WAKE_CHECK(mode(f[10]));
    if (f.size() > 11) WAKE_CHECK(mode(f[11]));
    WAKE_TRY_FIELD(time, utc_time(f[0]), f[0], utc_time);
    WAKE_TRY(lat, coordinate(f[2], f[3], 90.0, 'N', 'S'));
    WAKE_TRY(lon, coordinate(f[4], f[5], 180.0, 'E', 'W'));
    WAKE_TRY_FIELD(sog, speed(f[6]), f[6], sog);
    WAKE_TRY_FIELD(cog, angle_deg(f[7]), f[7], cog);
    WAKE_TRY_FIELD(date, rmc_date(f[8]), f[8], utc_date);
    WAKE_TRY_FIELD(variation, rmc_variation(f[9], shifted ? std::string_view{} : f[10]), f[9],
                   magnetic_variation);
    if (!*lat || !*lon) return Error::empty_field;  // status A promises a position
    o.lat_deg = *lat;
    o.lon_deg = *lon;
    o.sog_kn = *sog;
    o.cog_true_deg = *cog;
    o.utc_time_s_of_day = *time;
    o.utc_date_yyyymmdd = *date;
    o.magnetic_variation_deg = *variation;
    return {};
}

/// GGA: time, lat, N/S, lon, E/W, fix quality (0 invalid .. 8 simulation), satellites, HDOP,
/// altitude, M, geoid separation, M, age of differential data, station id. Only the first six
/// are read: receivers that send nothing after the fix quality but commas, one short of the
/// standard's 14 fields (Saab R4: `$GPGGA,130711,5012.790800,N,00806.879600,W,2,,,,,,,*6A`,
/// ../shared/corpora/gpsd-daemon/saab-r4.log), are decoded as gpsd decodes them.
Result<void> gga(Fields f, Observation& o) noexcept {
    if (f[5].size() != 1 || !is_digit(f[5][0])) return Error::bad_field;
    if (f[5][0] == '0') return Error::invalid_status;
    if (f[5][0] > '8') return Error::out_of_range;
    WAKE_TRY_FIELD(time, utc_time(f[0]), f[0], utc_time);
    WAKE_TRY(lat, coordinate(f[1], f[2], 90.0, 'N', 'S'));
    WAKE_TRY(lon, coordinate(f[3], f[4], 180.0, 'E', 'W'));
    if (!*lat || !*lon) return Error::empty_field;
    o.lat_deg = *lat;
    o.lon_deg = *lon;
    o.utc_time_s_of_day = *time;
    return {};
}

/// GLL: lat, N/S, lon, E/W, time, status, mode (2.3+).
Result<void> gll(Fields f, Observation& o) noexcept {
    WAKE_CHECK(status(f[5]));
    if (f.size() > 6) WAKE_CHECK(mode(f[6]));
    WAKE_TRY(lat, coordinate(f[0], f[1], 90.0, 'N', 'S'));
    WAKE_TRY(lon, coordinate(f[2], f[3], 180.0, 'E', 'W'));
    WAKE_TRY_FIELD(time, utc_time(f[4]), f[4], utc_time);
    if (!*lat || !*lon) return Error::empty_field;
    o.lat_deg = *lat;
    o.lon_deg = *lon;
    o.utc_time_s_of_day = *time;
    return {};
}

/// ROT: rate of turn in degrees per minute, negative when the bow turns to port; status.
Result<void> rot(Fields f, Observation& o) noexcept {
    WAKE_CHECK(status(f[1]));
    WAKE_TRY(rate, number(f[0]));
    if (!*rate) return Error::empty_field;
    o.rot_deg_per_min = *rate;
    return {};
}

/// ZDA: time, day, month, year (four digits), local zone hours, local zone minutes.
Result<void> zda(Fields f, Observation& o) noexcept {
    WAKE_TRY_FIELD(time, utc_time(f[0]), f[0], utc_time);
    const std::string_view day = f[1];
    const std::string_view month = f[2];
    const std::string_view year = f[3];
    if (!day.empty() || !month.empty() || !year.empty()) {
        if (day.size() != 2 || month.size() != 2 || year.size() != 4 || !all_digits(day) ||
            !all_digits(month) || !all_digits(year)) {
            return Error::bad_field;
        }
        WAKE_TRY_FIELD(date, make_date(digits_value(year), digits_value(month), digits_value(day)),
                       std::string_view{}, utc_date);
        o.utc_date_yyyymmdd = *date;
    }
    if (!*time && !o.utc_date_yyyymmdd) return nothing_left(o);
    o.utc_time_s_of_day = *time;
    return {};
}

#undef WAKE_TRY
#undef WAKE_CHECK
#undef WAKE_TRY_FIELD

struct SentenceKind {
    std::string_view formatter;
    std::size_t min_fields;  // as the standard defines the sentence (oldest form accepted)
    Result<void> (*decode)(Fields, Observation&) noexcept;
};

constexpr SentenceKind kinds[] = {
    {"GGA", 6, gga}, {"GLL", 6, gll}, {"HDG", 5, hdg}, {"HDT", 2, hdt}, {"RMC", 11, rmc},
    {"ROT", 2, rot}, {"THS", 2, ths}, {"VHW", 8, vhw}, {"VTG", 8, vtg}, {"ZDA", 6, zda},
};
static_assert(std::size(kinds) == supported_formatters.size());

}  // namespace

Result<Observation> parse(std::string_view line, const ParseOptions& options) {
    const Result<Frame> framed = frame(line, options);
    if (!framed) return framed.error();
    if (framed->start != '$') return Error::unknown_sentence;  // `!` is AIS: see ais.hpp
    for (const SentenceKind& kind : kinds) {
        if (kind.formatter != framed->formatter) continue;
        if (framed->field_count() < kind.min_fields) return Error::too_few_fields;
        Observation o;
        if (const Result<void> r = kind.decode(framed->fields(), o); !r) return r.error();
        o.identity = Identity::own_ship;
        o.talker = framed->talker;
        o.sentence = framed->formatter;
        return o;
    }
    return Error::unknown_sentence;
}

}  // namespace wake::codec::nmea
