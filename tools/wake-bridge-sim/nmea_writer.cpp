// NMEA 0183 sentence writers; see nmea_writer.hpp. Field layouts follow NMEA 0183 v4.10, except
// that RMC is written in its v2.3 form, without the navigational status field v4.10 appended:
// parsers written for either version accept the shorter sentence.
#include "nmea_writer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "codec/framing.hpp"

namespace wake::bridge_sim {
namespace {

/// `value` with `decimals` decimals, never "-0.0": a listener comparing text should not see a
/// sign flip when a rate of turn crosses zero.
std::string fixed(double value, int decimals) {
    const double scale = std::pow(10.0, decimals);
    if (std::llround(value * scale) == 0) value = 0.0;
    char buffer[48];
    const int n = std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0U);
}

/// A true bearing to 0.1°, wrapped so that 359.96° prints as 0.0 rather than 360.0.
std::string bearing(double deg) {
    long long tenths = std::llround(deg * 10.0) % 3600;
    if (tenths < 0) tenths += 3600;
    char buffer[16];
    const int n = std::snprintf(buffer, sizeof buffer, "%lld.%lld", tenths / 10, tenths % 10);
    return std::string(buffer, static_cast<std::size_t>(n));
}

/// Degrees as NMEA's d…dmm.mmmmmm with `degree_digits` degree digits. Rounded in integer
/// millionths of a minute so that 59.9999996' carries into the degrees instead of printing
/// as 60.000000.
std::string degrees_minutes(double abs_deg, int degree_digits) {
    constexpr long long micro_per_deg = 60LL * 1000000LL;
    const long long total = std::llround(abs_deg * static_cast<double>(micro_per_deg));
    const long long deg = total / micro_per_deg;
    const long long micro_min = total % micro_per_deg;
    char buffer[32];
    const int n = std::snprintf(buffer, sizeof buffer, "%0*lld%02lld.%06lld", degree_digits, deg,
                                micro_min / 1000000LL, micro_min % 1000000LL);
    return std::string(buffer, static_cast<std::size_t>(n));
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
    char buffer[16];
    const int n = std::snprintf(buffer, sizeof buffer, "%02lld%02lld%02lld.%02lld", s / 3600,
                                s / 60 % 60, s % 60, c.of_day % 100);
    return std::string(buffer, static_cast<std::size_t>(n));
}

std::chrono::year_month_day date_of(const Centis& c) noexcept {
    return std::chrono::year_month_day{
        std::chrono::sys_days{std::chrono::days{static_cast<int>(c.day)}}};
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
    const std::uint8_t sum = codec::nmea::checksum(body);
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
    const std::chrono::year_month_day ymd = date_of(c);
    UtcTime t;
    t.year = static_cast<int>(ymd.year());
    t.month = static_cast<int>(static_cast<unsigned>(ymd.month()));
    t.day = static_cast<int>(static_cast<unsigned>(ymd.day()));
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
    const std::chrono::year_month_day ymd = date_of(c);
    char date[16];
    std::snprintf(date, sizeof date, "%02u%02u%02d", static_cast<unsigned>(ymd.day()),
                  static_cast<unsigned>(ymd.month()), static_cast<int>(ymd.year()) % 100);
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
    char sats[8];
    std::snprintf(sats, sizeof sats, "%02d", std::clamp(satellites, 0, 99));  // two digits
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
    const std::uint8_t sum = codec::nmea::checksum(body);
    std::string out = "\\";
    out.append(body);
    out.push_back('*');
    out.push_back(hex[sum >> 4U]);
    out.push_back(hex[sum & 0x0FU]);
    out.push_back('\\');
    return out;
}

}  // namespace wake::bridge_sim
