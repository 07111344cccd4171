// Own-ship NMEA 0183 sentences as a bridge's sensors write them: GNSS (RMC, GGA, VTG), gyro
// (HDT), rate-of-turn indicator (ROT) and speed log (VHW), plus the NMEA 0183 v4.10 tag block
// that IEC 61162-450 puts before each sentence. Pure string building, no sockets, so the tests
// can parse what is written without a network.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace wake::codec::nmea {

/// `start` + body + `*hh` + CR LF, with the checksum in upper-case hex.
[[nodiscard]] std::string finish_sentence(char start, std::string_view body);

/// A latitude as NMEA's `ddmm.mmmmmm,N` (6 decimals of minutes: under 2 mm).
[[nodiscard]] std::string format_lat(double lat_deg);
/// A longitude as `dddmm.mmmmmm,E`.
[[nodiscard]] std::string format_lon(double lon_deg);

/// UTC broken down from Unix seconds (leap seconds not counted, as Unix time does not).
struct UtcTime {
    int year = 1970;
    int month = 1;
    int day = 1;
    int hour = 0;
    int minute = 0;
    double second = 0.0;  ///< [0, 60)
};
[[nodiscard]] UtcTime utc_of(double unix_time_s) noexcept;

[[nodiscard]] std::string write_hdt(double heading_deg, std::string_view talker);
[[nodiscard]] std::string write_vtg(double cog_deg, double sog_kn, std::string_view talker);
[[nodiscard]] std::string write_rmc(double unix_time_s, double lat_deg, double lon_deg,
                                    double sog_kn, double cog_deg, std::string_view talker);
[[nodiscard]] std::string write_gga(double unix_time_s, double lat_deg, double lon_deg,
                                    int satellites, double hdop, double altitude_m,
                                    std::string_view talker);
/// Rate of turn in degrees per minute, negative to port (NMEA 0183 ROT).
[[nodiscard]] std::string write_rot(double rate_deg_min, std::string_view talker);
[[nodiscard]] std::string write_vhw(double heading_deg, double speed_kn, std::string_view talker);

/// `\s:SOURCE,c:UNIXTIME*hh\`: the NMEA 0183 v4.10 tag block, checksum over the characters
/// between the backslashes before `*`.
[[nodiscard]] std::string write_tag_block(std::string_view source, std::int64_t unix_time_s);

}  // namespace wake::codec::nmea
