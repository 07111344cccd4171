// A bridge simulator's network output for a scenario: what the own ship's sensors send as
// NMEA 0183 and what its AIS receiver hears from every other vessel, step by step, and the same
// as an NMEA 2000 bus carries it. BridgeSim turns the scenario player's ground truth at one
// time into that step's datagrams, or its CAN frames, without touching a socket;
// run_bridge_sim() paces the steps and hands them to sinks (the UDP sender, the SocketCAN
// sender, the candump writer, or a test's capture).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "codec/ais_writer.hpp"
#include "codec/n2k.hpp"
#include "codec/n2k_writer.hpp"
#include "codec/nmea0183_writer.hpp"
#include "common/setup_error.hpp"
#include "faults.hpp"
#include "model/scenario.hpp"
#include "model/vessel_class.hpp"

#include "proto_writer.hpp"

namespace wake::bridge_sim {

/// Simulated UTC: 2026-01-01T00:00:00Z, a fixed start so that runs compare byte for byte.
inline constexpr double default_start_unix_s = 1767225600.0;

/// A stable MMSI for a vessel the scenario gives none: MID 200 is allocated to no country
/// (ITU Maritime Identification Digits), so a made-up number cannot alias a real ship.
[[nodiscard]] std::uint32_t made_up_mmsi(std::string_view vessel_id) noexcept;

/// AIS ship type for one of the built-in vessel classes (ITU-R M.1371-5 "type of ship"):
/// ferry 60 passenger, tug 52, anything else 70 cargo.
[[nodiscard]] int ship_type_of_class(std::string_view vessel_class) noexcept;

enum class Format : std::uint8_t {
    nmea,          ///< bare sentences, CR LF after each, as Bridge Command sends them
    iec61162_450,  ///< IEC 61162-450: `UdPbC\0` header, a tag block before each sentence
    proto,         ///< proto/wake/v1 ShipState records after "WKS1"
};
enum class AisClass : std::uint8_t {
    a,  ///< messages 1 and 5
    b,  ///< messages 18 and 24
};

[[nodiscard]] std::string_view format_name(Format f) noexcept;

/// Ethernet's 1500-byte MTU less the IPv4 (20) and UDP (8) headers: datagrams no larger are
/// never fragmented on a bridge LAN.
inline constexpr std::size_t default_max_datagram_bytes = 1472;

struct BridgeSimOptions {
    Format format = Format::nmea;
    AisClass ais_class = AisClass::a;
    std::string own_id;  ///< the own ship's scenario id; empty: the first vessel
    double start_unix_s = default_start_unix_s;
    /// Static reports (messages 5, 24) this often, first at the start. ITU-R M.1371-5 has
    /// them every 6 minutes; every few seconds lets a listener started mid-run learn names and
    /// sizes quickly.
    double static_interval_s = 6.0;
    std::size_t max_datagram_bytes = default_max_datagram_bytes;
    FaultRates faults;
    std::uint64_t seed = 1;
    /// IEC 61162-450 tag block `s:` source.
    std::string tag_source = "WAKESIM";
    /// NMEA 2000 source addresses of the own ship's sensors and of the AIS receiver.
    codec::n2k::N2kAddresses can_addresses;
};

/// A scenario vessel with everything a report needs resolved once.
struct SimVessel {
    std::string id;
    std::string name;
    std::uint32_t mmsi = 0;
    std::string callsign;
    double length_m = 0.0;
    double beam_m = 0.0;
    int ship_type = 70;
};

class BridgeSim {
public:
    /// The simulator of `scenario`, its vessels' sizes filled in from `classes`; refused when
    /// the scenario has no vessels or no vessel `options.own_id` (the message names which).
    [[nodiscard]] static common::SetupResult<BridgeSim> create(
        const model::Scenario& scenario, const std::vector<model::VesselClass>& classes,
        BridgeSimOptions options);

    /// The datagrams of the step at `player`'s current time, faults applied. Advances the
    /// static-report schedule and the AIS sequence id, so call it once per step.
    [[nodiscard]] std::vector<std::string> datagrams(const model::ScenarioPlayer& player);

    /// Every vessel's state at the player's time, as a ShipState says it (the proto format's
    /// records, and the DDS ShipState_ samples of --dds).
    [[nodiscard]] std::vector<ShipStateFields> ship_states(
        const model::ScenarioPlayer& player) const;

    /// What the own ship's sensors measure at the player's time (NMEA 0183 and 2000 alike).
    [[nodiscard]] codec::n2k::OwnShipFix own_ship_fix(const model::ScenarioPlayer& player) const;
    /// The own ship's sentences at the player's time: RMC, GGA, VTG, HDT, ROT, VHW.
    [[nodiscard]] std::vector<std::string> own_ship_sentences(
        const model::ScenarioPlayer& player) const;
    /// Every other vessel's AIS sentences for this step; `with_static` adds the static reports.
    [[nodiscard]] std::vector<std::string> ais_sentences(const model::ScenarioPlayer& player,
                                                         bool with_static);

    /// The step's NMEA 2000 frames: the own ship's 127250, 127251, 128259, 129025, 129026 and
    /// 129029, every other vessel's 129038 (class A) or 129039 (class B), and on the static
    /// schedule 129794 or 129809 and 129810. Faults are not applied (they are the UDP
    /// sentences'). Advances the SID and a static schedule of its own that keeps time with the
    /// datagrams', so call it once per step.
    [[nodiscard]] std::vector<codec::n2k::CanFrame> can_frames(const model::ScenarioPlayer& player);

    [[nodiscard]] std::size_t own_index() const noexcept { return own_; }
    [[nodiscard]] const std::vector<SimVessel>& vessels() const noexcept { return vessels_; }
    [[nodiscard]] const FaultCounts& fault_counts() const noexcept { return faults_.counts(); }
    [[nodiscard]] const BridgeSimOptions& options() const noexcept { return options_; }

    /// AIS position fields of vessel `i` at the player's time.
    [[nodiscard]] codec::ais::AisPosition ais_position(const model::ScenarioPlayer& player,
                                                       std::size_t i) const;
    /// AIS static fields of vessel `i`: the antenna at the hull centre, so A = B = length / 2
    /// and C = D = beam / 2.
    [[nodiscard]] codec::ais::AisStatic ais_static(std::size_t i) const;

    /// The simulated UTC of the player's time, Unix seconds.
    [[nodiscard]] double unix_time(const model::ScenarioPlayer& player) const noexcept {
        return options_.start_unix_s + player.time_s();
    }

private:
    BridgeSim(BridgeSimOptions options, std::vector<SimVessel> vessels, std::size_t own);

    /// Whether the static reports are due at the player's time on the schedule `next_s`, which
    /// it then advances.
    [[nodiscard]] bool static_due(const model::ScenarioPlayer& player, double& next_s) const;
    /// Packs items into datagrams of at most max_datagram_bytes, each starting with `header`.
    void pack(const std::vector<std::string>& items, std::string_view header,
              std::vector<std::string>& out) const;

    BridgeSimOptions options_;
    std::vector<SimVessel> vessels_;
    std::size_t own_ = 0;
    FaultInjector faults_;
    double next_static_s_ = 0.0;
    codec::n2k::N2kWriter n2k_;
    double next_can_static_s_ = 0.0;
    int sequence_id_ = 0;           ///< IEC 61162-1 sequential message identifier, 0-9
    std::uint64_t step_count_ = 0;  ///< alternates position reports between channels A and B
};

struct RunOptions {
    double rate_hz = 10.0;
    double speedup = 1.0;  ///< 0 (or huge): as fast as possible
    double seconds = 0.0;  ///< simulated seconds to run; 0: until `stop`
};

struct RunStats {
    std::uint64_t steps = 0;
    std::uint64_t datagrams = 0;
    std::uint64_t bytes = 0;
    std::uint64_t send_failures = 0;
    std::uint64_t can_frames = 0;
    std::uint64_t can_send_failures = 0;
};

/// Receives one datagram; false when it could not be sent (counted, the run goes on).
using DatagramSink = std::function<bool(std::string_view)>;
/// Receives one CAN frame with the simulated Unix time of its step; false when it could not be
/// sent (counted, the run goes on).
using FrameSink = std::function<bool(double unix_time_s, const codec::n2k::CanFrame&)>;

/// Receives the player at each step's time, for an output that keeps state rather than sending
/// messages (the Modbus registers).
using StateSink = std::function<void(const model::ScenarioPlayer&)>;
/// Waits until `due` (or until a stop is requested), doing an output's own work meanwhile (a
/// Modbus server answers requests); handed a time already past, it does what is ready without
/// waiting.
using WaitSink = std::function<void(std::chrono::steady_clock::time_point due)>;

/// Where a run's output goes; an empty sink's output is not even made. With `wait` the run
/// waits through it between steps (and calls it once a step even unpaced), else it sleeps.
struct RunSinks {
    DatagramSink datagrams;
    FrameSink frames;
    StateSink state;
    WaitSink wait;
};

/// Steps `player` by 1/rate, sending each step's datagrams and frames to `sinks`, paced by a
/// monotonic clock at `speedup` times real time, until `seconds` of simulated time or `stop`.
RunStats run_bridge_sim(model::ScenarioPlayer& player, BridgeSim& sim, const RunOptions& options,
                        const RunSinks& sinks, const std::atomic<bool>& stop);

}  // namespace wake::bridge_sim
