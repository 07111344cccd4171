// A flood of AIS position reports from many distinct vessels, as the flood test and the flood
// benchmark send it to waked: the case where a fleet of thousands of MMSIs (a busy
// AIS feed, or a replay sped up) arrives faster than one thread could both receive it and tick.
//
// Every vessel is a class A position report (message 1, one `!AIVDM` sentence per datagram, as
// AIS receivers on a bridge network send them) at 10 kn, spread over a few kilometres around
// the origin the tests configure (51.95 N 4.05 E), so that every one is inside world_radius_km
// and emits: the tick is as heavy as a full fleet makes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "codec/ais_writer.hpp"
#include "waked_harness.hpp"  // UdpSender

namespace wake::testing {

/// MMSIs of the flood: MID 200 belongs to no country (ITU Maritime Identification Digits), so
/// these cannot alias a real ship; the flood's vessels are first_mmsi, first_mmsi + 1, ….
inline constexpr std::uint32_t flood_first_mmsi = 200'000'000;

/// One position report for `mmsi`, the `index`-th vessel of a flood, on a 200 m grid.
inline std::string flood_report(std::uint32_t mmsi, std::size_t index) {
    wake::codec::ais::AisPosition p;
    p.mmsi = mmsi;
    const auto row = static_cast<double>(index / 100);
    const auto column = static_cast<double>(index % 100);
    // 200 m steps: 0.0018° of latitude, 0.0029° of longitude at 52° N.
    p.lat_deg = 51.95 + (row - 100.0) * 0.0018;
    p.lon_deg = 4.05 + (column - 50.0) * 0.0029;
    p.sog_kn = 10.0;
    p.heading_deg = static_cast<double>((index * 37) % 360);
    p.cog_deg = p.heading_deg;
    return wake::codec::ais::write_ais_type1(p, 'A');
}

/// `count` datagrams, one report of each of the vessels first_mmsi … first_mmsi + count − 1.
inline std::vector<std::string> flood_datagrams(std::size_t count,
                                                std::uint32_t first_mmsi = flood_first_mmsi) {
    std::vector<std::string> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        out.push_back(flood_report(first_mmsi + static_cast<std::uint32_t>(i), i));
    }
    return out;
}

}  // namespace wake::testing
