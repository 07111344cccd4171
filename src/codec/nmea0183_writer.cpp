// NMEA 0183 sentence writers; see nmea0183_writer.hpp. Field layouts follow NMEA 0183 v4.10, except
// that RMC is written in its v2.3 form, without the navigational status field v4.10 appended:
// parsers written for either version accept the shorter sentence.
#include "codec/nmea0183_writer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "codec/framing.hpp"

namespace wake::codec::nmea {
namespace {

/// `value` with `decimals` decimals, never "-0.0": a listener comparing text should not see a
/// sign flip when a rate of turn crosses zero.
std::string fixed(double value, int decimals) {
    const double scale = std::pow(10.0, decimals);
    if (std::llround(value * scale) == 0) value = 0.0;
    // std::to_chars with a precision rounds the exact binary value as printf's "%.*f" does,
    // without the locale and <cstdio> the codec keeps out.
    char buffer[400];
    const auto [end, ec] =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
    return ec == std::errc{} ? std::string(buffer, end) : std::string{};
}

/// `value` in decimal, zero-padded on the left to `width` digits (printf's "%0*lld").
void append_padded(std::string& out, long long value, int width) {
    char buffer[24];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    const auto digits = static_cast<int>(end - buffer);
    if (value >= 0 && digits < width) out.append(static_cast<std::size_t>(width - digits), '0');
    out.append(buffer, end);
}

/// A true bearing to 0.1°, wrapped so that 359.96° prints as 0.0 rather than 360.0.
std::string bearing(double deg) {
    long long tenths = std::llround(deg * 10.0) % 3600;
    if (tenths < 0) tenths += 3600;
    std::string out = std::to_string(tenths / 10);
    out.push_back('.');
    out.push_back(static_cast<char>('0' + tenths % 10));
    return out;
}

/// Degrees as NMEA's d…dmm.mmmmmm with `degree_digits` degree digits. Rounded in integer
/// millionths of a minute so that 59.9999996' carries into the degrees instead of printing
/// as 60.000000.
std::string degrees_minutes(double abs_deg, int degree_digits) {
    constexpr long long micro_per_deg = 60LL * 1000000LL;
    const long long total = std::llround(abs_deg * static_cast<double>(micro_per_deg));
    const long long deg = total / micro_per_deg;
    const long long micro_min = total % micro_per_deg;
    std::string out;
    append_padded(out, deg, degree_digits);
    append_padded(out, micro_min / 1000000LL, 2);
    out.push_back('.');
    append_padded(out, micro_min % 1000000LL, 6);
    return out;
}

/// UTC of `unix_time_s` to the hundredth of a second, as whole days and centiseconds of day,
/// so that time and date fields never disagree at midnight.
struct Centis {
    long long day = 0;  ///< days since 1970-01-01
    long long of_day = 0;
};
Centis centis_of(double unix_time_s) noexcept {
    constexpr long long per_day = 86400LL * 100LL;
    const long long total = std::llround(unix_time_s * 100.0);
    long long day = total / per_day;
    long long of_day = total % per_day;
    if (of_day < 0) {
        of_day += per_day;
        --day;
    }
    return {day, of_day};
}

/// NMEA's hhmmss.ss.
std::string time_field(const Centis& c) {
    const long long s = c.of_day / 100;
    std::string out;
    append_padded(out, s / 3600, 2);
    append_padded(out, s / 60 % 60, 2);
    append_padded(out, s % 60, 2);
    out.push_back('.');
    append_padded(out, c.of_day % 100, 2);
    return out;
}

struct CivilDate {
    long long year = 1970;
    int month = 1;
    int day = 1;
};

/// The proleptic Gregorian date of a day count from 1970-01-01, by hand rather than through
/// <chrono>, which the codec does not include. Counted in 400-year eras of 146 097 days from
/// 0000-03-01, so that the leap day falls at the end of each counted year (a year that starts
/// in March has its February last).
CivilDate date_of(const Centis& c) noexcept {
    constexpr long long days_per_era = 146097;
    const long long z = c.day + 719468;  // days from 0000-03-01 to 1970-01-01
    const long long era = (z >= 0 ? z : z - (days_per_era - 1)) / days_per_era;
    const long long day_of_era = z - era * days_per_era;  // [0, 146096]
    const long long year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36524 - day_of_era / 146096) / 365;
    const long long day_of_year =
        day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);  // [0, 365]
    const long long month_from_march = (5 * day_of_year + 2) / 153;              // [0, 11]
    CivilDate d;
    d.day = static_cast<int>(day_of_year - (153 * month_from_march + 2) / 5 + 1);
    d.month = static_cast<int>(month_from_march < 10 ? month_from_march + 3 : month_from_march - 9);
    d.year = year_of_era + era * 400 + (d.month <= 2 ? 1 : 0);
    return d;
}

std::string talk(std::string_view talker, std::string_view sentence) {
    std::string body;
    body.reserve(80);
    body.append(talker).append(sentence);
    return body;
}

}  // namespace

std::string finish_sentence(char start, std::string_view body) {
    static constexpr char hex[] = "0123456789ABCDEF";
    const std::uint8_t sum = checksum(body);
    std::string out;
    out.reserve(body.size() + 6);
    out.push_back(start);
    out.append(body);
    out.push_back('*');
    out.push_back(hex[sum >> 4U]);
    out.push_back(hex[sum & 0x0FU]);
    out.append("\r\n");
    return out;
}

std::string format_lat(double lat_deg) {
    return degrees_minutes(std::abs(lat_deg), 2) + (lat_deg < 0.0 ? ",S" : ",N");
}

std::string format_lon(double lon_deg) {
    return degrees_minutes(std::abs(lon_deg), 3) + (lon_deg < 0.0 ? ",W" : ",E");
}

UtcTime utc_of(double unix_time_s) noexcept {
    const Centis c = centis_of(unix_time_s);
    const CivilDate ymd = date_of(c);
    UtcTime t;
    t.year = static_cast<int>(ymd.year);
    t.month = ymd.month;
    t.day = ymd.day;
    const long long s = c.of_day / 100;
    t.hour = static_cast<int>(s / 3600);
    t.minute = static_cast<int>(s / 60 % 60);
    t.second = static_cast<double>(c.of_day % 6000) / 100.0;
    return t;
}

// NMEA 0183 v4.10 HDT: heading, T.
std::string write_hdt(double heading_deg, std::string_view talker) {
    std::string body = talk(talker, "HDT,");
    body.append(bearing(heading_deg)).append(",T");
    return finish_sentence('$', body);
}

// NMEA 0183 v4.10 VTG: COG true, T, COG magnetic, M, SOG kn, N, SOG km/h, K, mode. The magnetic
// course stays empty: a GNSS receiver without a variation model has none to give.
std::string write_vtg(double cog_deg, double sog_kn, std::string_view talker) {
    std::string body = talk(talker, "VTG,");
    body.append(bearing(cog_deg)).append(",T,,M,");
    body.append(fixed(sog_kn, 2)).append(",N,");
    body.append(fixed(sog_kn * 1.852, 2)).append(",K,A");
    return finish_sentence('$', body);
}

// NMEA 0183 v2.3 RMC: time, status, lat, N/S, lon, E/W, SOG kn, COG true, date ddmmyy,
// magnetic variation, E/W, mode. Variation left empty, as for VTG.
std::string write_rmc(double unix_time_s, double lat_deg, double lon_deg, double sog_kn,
                      double cog_deg, std::string_view talker) {
    const Centis c = centis_of(unix_time_s);
    const CivilDate ymd = date_of(c);
    std::string date;
    append_padded(date, ymd.day, 2);
    append_padded(date, ymd.month, 2);
    append_padded(date, ymd.year % 100, 2);
    std::string body = talk(talker, "RMC,");
    body.append(time_field(c)).append(",A,");
    body.append(format_lat(lat_deg)).append(",");
    body.append(format_lon(lon_deg)).append(",");
    body.append(fixed(sog_kn, 2)).append(",");
    body.append(bearing(cog_deg)).append(",");
    body.append(date).append(",,,A");
    return finish_sentence('$', body);
}

// NMEA 0183 v4.10 GGA: time, lat, N/S, lon, E/W, quality (1: GNSS fix), satellites in use,
// HDOP, antenna altitude above mean sea level, M, geoidal separation, M, age of differential
// data, reference station. The separation and differential fields stay empty: no geoid model
// and no differential corrections are simulated.
std::string write_gga(double unix_time_s, double lat_deg, double lon_deg, int satellites,
                      double hdop, double altitude_m, std::string_view talker) {
    std::string sats;
    append_padded(sats, std::clamp(satellites, 0, 99), 2);  // two digits
    std::string body = talk(talker, "GGA,");
    body.append(time_field(centis_of(unix_time_s))).append(",");
    body.append(format_lat(lat_deg)).append(",");
    body.append(format_lon(lon_deg)).append(",1,");
    body.append(sats).append(",");
    body.append(fixed(hdop, 1)).append(",");
    body.append(fixed(altitude_m, 1)).append(",M,,M,,");
    return finish_sentence('$', body);
}

// NMEA 0183 v4.10 ROT: rate of turn in °/min (negative: bow turning to port), status A valid.
std::string write_rot(double rate_deg_min, std::string_view talker) {
    std::string body = talk(talker, "ROT,");
    body.append(fixed(rate_deg_min, 1)).append(",A");
    return finish_sentence('$', body);
}

// NMEA 0183 v4.10 VHW: heading true, T, heading magnetic, M, speed through water kn, N, km/h, K.
std::string write_vhw(double heading_deg, double speed_kn, std::string_view talker) {
    std::string body = talk(talker, "VHW,");
    body.append(bearing(heading_deg)).append(",T,,M,");
    body.append(fixed(speed_kn, 2)).append(",N,");
    body.append(fixed(speed_kn * 1.852, 2)).append(",K");
    return finish_sentence('$', body);
}

std::string write_tag_block(std::string_view source, std::int64_t unix_time_s) {
    static constexpr char hex[] = "0123456789ABCDEF";
    std::string body = "s:";
    body.append(source).append(",c:").append(std::to_string(unix_time_s));
    const std::uint8_t sum = checksum(body);
    std::string out = "\\";
    out.append(body);
    out.push_back('*');
    out.push_back(hex[sum >> 4U]);
    out.push_back(hex[sum & 0x0FU]);
    out.push_back('\\');
    return out;
}

}  // namespace wake::codec::nmea
