// The bridge simulator's steps; see bridge_sim.hpp.
//
// Bridge Command 5.11 sends one sentence kind per 100 ms of simulated time, so its positions
// arrive about once a second. Here every step carries the whole own-ship set, so a
// listener gets position, heading and speed at the full step rate and the wake it draws
// follows the truth as closely as the rate allows.
#include "bridge_sim.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>
#include <utility>

#include "codec/ship_state_datagram.hpp"
#include "model/rng.hpp"
#include "proto_writer.hpp"

namespace wake::bridge_sim {
namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

// Talkers as the devices of a real bridge use them (NMEA 0183 v4.10 talker identifiers).
constexpr std::string_view gnss_talker = "GP";  // GPS receiver
constexpr std::string_view gyro_talker = "HE";  // north-seeking gyro
constexpr std::string_view rot_talker = "TI";   // turn rate indicator
constexpr std::string_view log_talker = "VD";   // Doppler speed log

/// A plausible open-sky GNSS fix for GGA: satellites in use, HDOP, antenna height above MSL.
constexpr int gga_satellites = 10;
constexpr double gga_hdop = 0.9;
constexpr double gga_altitude_m = 15.0;

double heading_deg_of(const model::TruthState& t) noexcept {
    double deg = t.heading_rad * rad_to_deg;
    deg = std::fmod(deg, 360.0);
    return deg < 0.0 ? deg + 360.0 : deg;
}

double speed_kn_of(const model::TruthState& t) noexcept {
    return t.speed_mps / model::knot_mps;
}

double rate_deg_min_of(const model::TruthState& t) noexcept {
    return t.rate_of_turn_radps * rad_to_deg * 60.0;
}

/// A call sign for a vessel the scenario names none for: stable, 7 characters at most (the
/// message 5 field), and built from the MMSI so two vessels never share one.
std::string made_up_callsign(std::uint32_t mmsi) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "WK%05u", static_cast<unsigned>(mmsi % 100000U));
    return buffer;
}

/// Whole Unix seconds of a step's time. Steps of 0.1 s add up to 9.999999999998 rather than
/// 10, so a microsecond of slack keeps the second in which a step falls the intended one.
std::int64_t whole_seconds(double unix_time_s) noexcept {
    return static_cast<std::int64_t>(std::floor(unix_time_s + 1e-6));
}

const model::VesselClass* find_class(const std::vector<model::VesselClass>& classes,
                                     const std::string& name) {
    if (classes.empty()) return nullptr;
    if (name.empty()) return &classes.front();
    for (const model::VesselClass& c : classes) {
        if (c.name == name) return &c;
    }
    return nullptr;
}

}  // namespace

std::uint32_t made_up_mmsi(std::string_view vessel_id) noexcept {
    return 200000000U + static_cast<std::uint32_t>(model::fnv1a64(vessel_id) % 1000000U);
}

int ship_type_of_class(std::string_view vessel_class) noexcept {
    if (vessel_class == "ferry") return 60;  // passenger ship
    if (vessel_class == "tug") return 52;
    return 70;  // cargo ship
}

std::string_view format_name(Format f) noexcept {
    switch (f) {
        case Format::nmea:
            return "nmea";
        case Format::iec61162_450:
            return "iec61162-450";
        case Format::proto:
            return "proto";
    }
    return "?";
}

common::SetupResult<BridgeSim> BridgeSim::create(const model::Scenario& scenario,
                                                 const std::vector<model::VesselClass>& classes,
                                                 BridgeSimOptions options) {
    if (scenario.vessels.empty()) return common::SetupError{"the scenario has no vessels"};
    std::vector<SimVessel> vessels;
    std::size_t own = 0;
    bool found = options.own_id.empty();
    for (std::size_t i = 0; i < scenario.vessels.size(); ++i) {
        const model::ScenarioVessel& v = scenario.vessels[i];
        if (!found && v.id == options.own_id) {
            own = i;
            found = true;
        }
        SimVessel s;
        s.id = v.id;
        s.name = v.name.empty() ? v.id : v.name;
        s.mmsi = v.mmsi != 0 ? v.mmsi : made_up_mmsi(v.id);
        s.callsign = made_up_callsign(s.mmsi);
        const model::VesselClass* c = find_class(classes, v.vessel_class);
        s.length_m = v.length_m > 0.0 ? v.length_m : (c ? c->default_length_m : 0.0);
        s.beam_m = v.beam_m > 0.0 ? v.beam_m : (c ? c->default_beam_m : 0.0);
        s.ship_type = ship_type_of_class(v.vessel_class);
        vessels.push_back(std::move(s));
    }
    if (!found) {
        return common::SetupError{"no vessel with id '" + options.own_id + "' in the scenario"};
    }
    return BridgeSim{std::move(options), std::move(vessels), own};
}

BridgeSim::BridgeSim(BridgeSimOptions options, std::vector<SimVessel> vessels, std::size_t own)
    : options_(std::move(options)),
      vessels_(std::move(vessels)),
      own_(own),
      faults_(options_.faults, options_.seed),
      n2k_(options_.can_addresses) {}

codec::ais::AisPosition BridgeSim::ais_position(const model::ScenarioPlayer& player,
                                                std::size_t i) const {
    const model::TruthState& t = player.truth(i);
    const model::Geodetic g = player.frame().to_geodetic({t.east_m, t.north_m, 0.0});
    codec::ais::AisPosition p;
    p.mmsi = vessels_[i].mmsi;
    p.rate_deg_min = rate_deg_min_of(t);
    p.sog_kn = speed_kn_of(t);
    p.lat_deg = g.lat_deg;
    p.lon_deg = g.lon_deg;
    // No current in a scenario: the ship goes where it heads.
    p.cog_deg = heading_deg_of(t);
    p.heading_deg = p.cog_deg;
    p.utc_second = static_cast<int>(whole_seconds(unix_time(player)) % 60);
    return p;
}

codec::ais::AisStatic BridgeSim::ais_static(std::size_t i) const {
    const SimVessel& v = vessels_[i];
    codec::ais::AisStatic s;
    s.mmsi = v.mmsi;
    s.name = v.name;
    s.callsign = v.callsign;
    s.ship_type = v.ship_type;
    s.to_bow_m = static_cast<int>(std::lround(v.length_m / 2.0));
    s.to_stern_m = s.to_bow_m;
    s.to_port_m = static_cast<int>(std::lround(v.beam_m / 2.0));
    s.to_starboard_m = s.to_port_m;
    return s;
}

codec::n2k::OwnShipFix BridgeSim::own_ship_fix(const model::ScenarioPlayer& player) const {
    const model::TruthState& t = player.truth(own_);
    const model::Geodetic g = player.frame().to_geodetic({t.east_m, t.north_m, 0.0});
    codec::n2k::OwnShipFix f;
    f.unix_time_s = unix_time(player);
    f.lat_deg = g.lat_deg;
    f.lon_deg = g.lon_deg;
    f.heading_deg = heading_deg_of(t);
    // No current or wind in a scenario: the ship goes where it heads, as fast through the
    // water as over the ground.
    f.cog_deg = f.heading_deg;
    f.sog_kn = speed_kn_of(t);
    f.stw_kn = f.sog_kn;
    f.rate_deg_min = rate_deg_min_of(t);
    f.satellites = gga_satellites;
    f.hdop = gga_hdop;
    f.altitude_m = gga_altitude_m;
    return f;
}

std::vector<std::string> BridgeSim::own_ship_sentences(const model::ScenarioPlayer& player) const {
    const codec::n2k::OwnShipFix f = own_ship_fix(player);
    std::vector<std::string> out;
    out.reserve(6);
    out.push_back(codec::nmea::write_rmc(f.unix_time_s, f.lat_deg, f.lon_deg, f.sog_kn, f.cog_deg,
                                         gnss_talker));
    out.push_back(codec::nmea::write_gga(f.unix_time_s, f.lat_deg, f.lon_deg, f.satellites, f.hdop,
                                         f.altitude_m, gnss_talker));
    out.push_back(codec::nmea::write_vtg(f.cog_deg, f.sog_kn, gnss_talker));
    out.push_back(codec::nmea::write_hdt(f.heading_deg, gyro_talker));
    out.push_back(codec::nmea::write_rot(f.rate_deg_min, rot_talker));
    out.push_back(codec::nmea::write_vhw(f.heading_deg, f.stw_kn, log_talker));
    return out;
}

std::vector<std::string> BridgeSim::ais_sentences(const model::ScenarioPlayer& player,
                                                  bool with_static) {
    // Class A and B transponders alternate their reports between the two AIS channels.
    const char channel = step_count_ % 2 == 0 ? 'A' : 'B';
    std::vector<std::string> out;
    for (std::size_t i = 0; i < vessels_.size(); ++i) {
        if (i == own_) continue;
        const codec::ais::AisPosition p = ais_position(player, i);
        if (options_.ais_class == AisClass::a) {
            out.push_back(codec::ais::write_ais_type1(p, channel));
        } else {
            out.push_back(codec::ais::write_ais_type18(p, channel));
        }
        if (!with_static) continue;
        const codec::ais::AisStatic s = ais_static(i);
        if (options_.ais_class == AisClass::a) {
            for (std::string& fragment : codec::ais::write_ais_type5(s, sequence_id_, 'A')) {
                out.push_back(std::move(fragment));
            }
            sequence_id_ = (sequence_id_ + 1) % 10;
        } else {
            out.push_back(codec::ais::write_ais_type24a(s, 'A'));
            out.push_back(codec::ais::write_ais_type24b(s, 'A'));
        }
    }
    return out;
}

std::vector<codec::n2k::CanFrame> BridgeSim::can_frames(const model::ScenarioPlayer& player) {
    const bool with_static = static_due(player, next_can_static_s_);
    const bool class_a = options_.ais_class == AisClass::a;
    std::vector<codec::n2k::CanFrame> out;
    n2k_.own_ship(own_ship_fix(player), out);
    for (std::size_t i = 0; i < vessels_.size(); ++i) {
        if (i == own_) continue;
        n2k_.ais_position(ais_position(player, i), class_a, out);
        if (with_static) n2k_.ais_static(ais_static(i), class_a, out);
    }
    n2k_.next_cycle();
    return out;
}

bool BridgeSim::static_due(const model::ScenarioPlayer& player, double& next_s) const {
    const bool due = player.time_s() + 1e-9 >= next_s;
    if (due) next_s += options_.static_interval_s;
    return due;
}

void BridgeSim::pack(const std::vector<std::string>& items, std::string_view header,
                     std::vector<std::string>& out) const {
    std::string datagram{header};
    for (const std::string& item : items) {
        if (datagram.size() > header.size() &&
            datagram.size() + item.size() > options_.max_datagram_bytes) {
            out.push_back(std::move(datagram));
            datagram.assign(header);
        }
        datagram.append(item);
    }
    if (datagram.size() > header.size()) out.push_back(std::move(datagram));
}

std::vector<ShipStateFields> BridgeSim::ship_states(const model::ScenarioPlayer& player) const {
    std::vector<ShipStateFields> out;
    out.reserve(vessels_.size());
    for (std::size_t i = 0; i < vessels_.size(); ++i) {
        const model::TruthState& t = player.truth(i);
        const model::Geodetic g = player.frame().to_geodetic({t.east_m, t.north_m, 0.0});
        ShipStateFields& f = out.emplace_back();
        f.key = vessels_[i].id;
        f.mmsi = vessels_[i].mmsi;
        f.name = vessels_[i].name;
        f.lat_deg = g.lat_deg;
        f.lon_deg = g.lon_deg;
        f.heading_deg = heading_deg_of(t);
        f.speed_kn = speed_kn_of(t);
        f.cog_deg = f.heading_deg;
        f.sog_kn = f.speed_kn;
        f.rate_of_turn_deg_min = rate_deg_min_of(t);
        f.length_m = vessels_[i].length_m;
        f.beam_m = vessels_[i].beam_m;
        f.unix_time_s = unix_time(player);
    }
    return out;
}

std::vector<std::string> BridgeSim::datagrams(const model::ScenarioPlayer& player) {
    const bool with_static = static_due(player, next_static_s_);
    std::vector<std::string> out;

    if (options_.format == Format::proto) {
        std::vector<std::string> records;
        for (const ShipStateFields& f : ship_states(player)) {
            records.push_back(encode_ship_state_record(f));
        }
        pack(faults_.apply(std::move(records)), codec::ship_state_magic, out);
        ++step_count_;
        return out;
    }

    // The own ship's sensors and the AIS receiver are separate devices on a bridge, so their
    // sentences travel in separate datagrams.
    std::vector<std::string> own = faults_.apply(own_ship_sentences(player));
    std::vector<std::string> ais = faults_.apply(ais_sentences(player, with_static));
    ++step_count_;
    if (options_.format == Format::iec61162_450) {
        // IEC 61162-450: sentence datagrams start with "UdPbC" and NUL.
        constexpr std::string_view header{"UdPbC\0", 6};
        const std::string tag =
            codec::nmea::write_tag_block(options_.tag_source, whole_seconds(unix_time(player)));
        for (std::vector<std::string>* group : {&own, &ais}) {
            for (std::string& s : *group) s.insert(0, tag);
        }
        pack(own, header, out);
        pack(ais, header, out);
    } else {
        pack(own, {}, out);
        pack(ais, {}, out);
    }
    return out;
}

RunStats run_bridge_sim(model::ScenarioPlayer& player, BridgeSim& sim, const RunOptions& options,
                        const RunSinks& sinks, const std::atomic<bool>& stop) {
    using clock = std::chrono::steady_clock;
    assert(options.rate_hz > 0.0);
    RunStats stats;
    const double dt_s = 1.0 / options.rate_hz;
    const bool paced = options.speedup > 0.0 && std::isfinite(options.speedup);
    const bool bounded = options.seconds > 0.0;
    // Steps at t = 0, dt, … strictly before `seconds`; the epsilon keeps a product that comes
    // out as 20.000000000000004 at 20 steps.
    const auto total_steps =
        bounded ? static_cast<std::uint64_t>(std::ceil(options.seconds * options.rate_hz - 1e-9))
                : 0U;
    const clock::time_point start = clock::now();
    for (std::uint64_t k = 0; !bounded || k < total_steps; ++k) {
        if (stop.load(std::memory_order_relaxed)) break;
        if (paced) {
            const auto due =
                start + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(
                            static_cast<double>(k) * dt_s / options.speedup));
            if (sinks.wait) {
                sinks.wait(due);
            } else {
                // Sleep in short slices so a signal's stop request is seen within 100 ms.
                while (!stop.load(std::memory_order_relaxed)) {
                    const clock::time_point now = clock::now();
                    if (now >= due) break;
                    std::this_thread::sleep_for(
                        std::min<clock::duration>(due - now, std::chrono::milliseconds(100)));
                }
            }
            if (stop.load(std::memory_order_relaxed)) break;
        } else if (sinks.wait) {
            sinks.wait(clock::now());
        }
        if (sinks.state) sinks.state(player);
        if (sinks.datagrams) {
            for (const std::string& d : sim.datagrams(player)) {
                ++stats.datagrams;
                stats.bytes += d.size();
                if (!sinks.datagrams(d)) ++stats.send_failures;
            }
        }
        if (sinks.frames) {
            const double unix_time_s = sim.unix_time(player);
            for (const codec::n2k::CanFrame& f : sim.can_frames(player)) {
                ++stats.can_frames;
                if (!sinks.frames(unix_time_s, f)) ++stats.can_send_failures;
            }
        }
        ++stats.steps;
        player.step(dt_s);
    }
    return stats;
}

}  // namespace wake::bridge_sim
