// Following wakes in a DDS domain as a render client: the FleetState_, Births_ and LiveSet_
// samples of every waked publishing there, turned back into the messages a births
// subscription over TCP brings (a FleetState, then the BirthsFrame of the same tick, the first
// of them a live-set snapshot), so that wake-view, wake-tap and client::LiveSet read a domain
// as they read a stream and know no difference.
//
// DDS delivers a vessel's record when it changes and a shard's tick in parts, each vessel's
// entry (its pose at the tick and its births) in one of them; a best-effort part may be lost
// or come late; a publisher may die and its standby take over with a clock of its own. So the
// feed keeps its own tick, and:
// - Each publisher's ticks are mapped onto the feed's, the wall clock's ticks since 1970
//   (clock_id → offset, set by the source time of the first sample of that clock): shards and
//   a standby that started at other times line up within a tick. A publisher of another step, or a
//   vessel in another world frame (a shard with another origin), is refused and counted.
// - Tick T goes out once a sample of tick T + 1 or later has come, or `flush_after` after T's
//   first sample: a births sample that comes later still is handed over in a later frame with
//   its age, and is not lost. One already inside the vessel's live set is dropped.
// - A vessel's LiveSet_ replaces what the feed handed over of it (the births it had taken
//   since are handed over again after it, aged); births lost in between are counted, and the
//   picture is short of them until they would have died or the next live set.
// - A vessel's FleetState in the frame of tick T is its record with the pose of its entry of T
//   (or the newest before), and its entries are taken from the shard its record names alone.
// Readers of both ownership kinds are made: SHARED writers (one waked) and EXCLUSIVE ones (hot
// standby, shards) are read alike.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "common/setup_error.hpp"
#include "dds/dds_uri.hpp"
#include "stream/client/births.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::dds {

class Participant;

struct DdsFeedOptions {
    std::string profiles_file;
    /// A tick with no later sample goes out this long after its first.
    std::chrono::milliseconds flush_after{50};
    /// The first frame waits at most this for every vessel's live set.
    std::chrono::milliseconds join_wait{1000};
    /// Ticks of a vessel's births kept to hand over again after a late live set.
    std::size_t recent_ticks = 32;
};

class DdsFeed {
public:
    using Timeout = std::chrono::steady_clock::duration;

    struct Stats {
        std::uint64_t fleet_samples = 0;
        std::uint64_t births_parts = 0;    ///< Births_ samples taken
        std::uint64_t births_samples = 0;  ///< their vessel entries
        std::uint64_t live_sets = 0;
        std::uint64_t births_late = 0;      ///< handed over in a later tick's frame, aged
        std::uint64_t births_stale = 0;     ///< dropped: inside a live set already taken
        std::uint64_t births_lost = 0;      ///< ticks of a vessel's births never received
        std::uint64_t bad_samples = 0;      ///< refused (SampleError), any topic
        std::uint64_t foreign_samples = 0;  ///< another step, or another world frame
        std::uint64_t other_shard = 0;      ///< entries of a vessel another shard publishes
        std::uint64_t clocks = 0;           ///< publishers' clocks heard
        std::uint64_t vessels_gone = 0;     ///< instances with no writer left
        std::uint64_t ticks = 0;            ///< ticks handed out
        /// What the samples taken held, as CDR serializes it (about what came over the wire,
        /// less RTPS's headers and any repairs).
        std::uint64_t payload_bytes = 0;
    };

    [[nodiscard]] static common::SetupResult<std::unique_ptr<DdsFeed>> open(
        const DdsUri& uri, DdsFeedOptions options = {});
    ~DdsFeed();
    DdsFeed(const DdsFeed&) = delete;
    DdsFeed& operator=(const DdsFeed&) = delete;

    /// The next message (fleet or births), waiting at most `timeout`; asio-free errors:
    /// std::errc::timed_out when nothing came.
    [[nodiscard]] std::error_code read(v1::ServerMessage& out, Timeout timeout);
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
    /// The publishers' clocks heard, and what each adds to its ticks to make the feed's.
    [[nodiscard]] std::vector<std::uint64_t> clocks() const;
    [[nodiscard]] std::optional<std::int64_t> clock_offset(std::uint64_t clock_id) const;
    /// Publishers of FleetState_ matched now, of either ownership kind.
    [[nodiscard]] int matched_publishers() const noexcept;

private:
    struct Impl;
    explicit DdsFeed(std::unique_ptr<Impl> impl);
    void drain();
    [[nodiscard]] bool decodes(const v1::BirthsFrame_VesselBirths& vb, std::uint64_t tick,
                               double step_s);
    void flush(std::chrono::steady_clock::time_point now);
    void emit(std::uint64_t tick);
    [[nodiscard]] bool rebase(std::uint64_t clock_id, std::uint64_t tick, double step_s,
                              std::uint64_t& out);

    struct Recent {
        std::uint64_t tick = 0;
        v1::BirthsFrame_VesselBirths births;  // with no ages: born at `tick`
    };
    // A vessel's entry of a Births_ tick, not handed out yet.
    struct Entry {
        std::string shard;
        v1::BirthsFrame_VesselBirths births;
        v1::FleetState_Vessel pose;  // where it was then (no key, MMSI, name or sources)
    };
    struct VesselState {
        v1::FleetState_Vessel fleet;  // its record (FleetState_), as of record_tick
        bool has_fleet = false;
        std::uint64_t record_tick = 0;
        std::string shard;           // the record's: whose entries are taken
        v1::FleetState_Vessel pose;  // the newest pose handed out, as of pose_tick
        bool has_pose = false;
        std::uint64_t pose_tick = 0;
        bool live_taken = false;
        std::uint64_t live_tick = 0;  // of the live set handed over last
        bool births_seen = false;
        std::uint64_t last_births = 0;  // the newest births tick taken
        std::deque<Recent> recent;
        std::map<std::uint64_t, Entry> births;  // by tick, not out yet
        bool live_pending = false;
        std::uint64_t pending_live_tick = 0;
        v1::BirthsFrame_VesselBirths pending_live;  // its own ages, at pending_live_tick
    };

    std::unique_ptr<Impl> impl_;
    DdsFeedOptions options_;
    Stats stats_;
    std::map<std::string, VesselState> vessels_;
    std::unordered_map<std::uint64_t, std::int64_t> clock_offsets_;
    double step_s_ = 0.0;
    bool has_origin_ = false;
    double origin_lat_deg_ = 0.0;
    double origin_lon_deg_ = 0.0;
    bool started_ = false;
    bool snapshot_sent_ = false;
    std::uint64_t head_ = 0;       // the newest tick of any births or live set, feed's clock
    std::uint64_t next_tick_ = 0;  // the next to hand out
    std::chrono::steady_clock::time_point next_first_seen_{};
    bool next_seen_ = false;
    std::deque<v1::ServerMessage> out_;
    std::vector<client::Particle> particles_;  // decodes()'s scratch
    std::vector<client::BirthRun> runs_;
};

}  // namespace wake::dds
