// One input feed of the daemon, and what it counts.
//
// A source owns its sockets, turns what arrives into codec observations and hands each to a
// sink with the time it arrived (simulation time, from the clock the daemon gives it). Bad
// input never leaves the source: it is dropped and counted per reason (codec::Error), and the
// daemon logs a summary of the counts every few seconds, never a line per datagram. Every kind
// (UDP, SocketCAN, candump and NMEA logs, Modbus) implements this interface through SourceBase
// (source_base.hpp), which holds what they all have.
//
// A source runs on a receive thread of its own (receive_thread.hpp) while its counters are read
// by the metrics on the tick's thread, so it counts into SourceCounters (atomics) and hands out
// SourceStats, a plain copy, from any thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <system_error>

#include "codec/ais.hpp"
#include "codec/error.hpp"
#include "codec/n2k.hpp"
#include "codec/observation.hpp"
#include "common/setup_error.hpp"
#include "net/log_sink.hpp"

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::ingest {

/// live: receiving; reconnecting: its device or socket went away and it is trying again (with
/// a bounded backoff); failed: it gave up, for state_reason(); stopped: not started, or
/// stopped, or (a file) at its end.
enum class SourceState : std::uint8_t { stopped, live, reconnecting, failed };
[[nodiscard]] constexpr const char* source_state_name(SourceState s) noexcept {
    constexpr const char* names[] = {"stopped", "live", "reconnecting", "failed"};
    return names[static_cast<std::size_t>(s)];
}
inline constexpr std::size_t source_state_count = 4;

inline constexpr std::size_t codec_error_count = codec::error_count;
/// Dropped fields are counted per field and reason: a bounded label set.
inline constexpr std::size_t field_drop_kinds =
    codec::dropped_field_count * codec::drop_reason_count;
[[nodiscard]] constexpr std::size_t field_drop_index(codec::DroppedField f,
                                                     codec::DropReason r) noexcept {
    return static_cast<std::size_t>(f) * codec::drop_reason_count + static_cast<std::size_t>(r);
}

struct SourceStats {
    std::uint64_t datagrams = 0;
    std::uint64_t bytes = 0;
    /// Lines (NMEA 0183 and AIS sentences, CAN frames) and ShipState records that arrived.
    /// Each ends as exactly one of: an observation handed on, a reject (by reason), an AIS
    /// fragment or a fast-packet frame buffered until its message is whole:
    /// lines = observations + rejected() + fragments_buffered + fast_packet_frames_buffered.
    std::uint64_t lines = 0;
    std::uint64_t observations = 0;                 ///< decoded and handed on
    std::uint64_t fragments_buffered = 0;           ///< AIS fragments taken in to wait for the rest
    std::uint64_t fast_packet_frames_buffered = 0;  ///< NMEA 2000 fast-packet frames, likewise
    /// Fields of the observations handed on that were dropped, by field_drop_index().
    std::array<std::uint64_t, field_drop_kinds> fields_dropped{};
    /// The NMEA 2000 fast-packet reassembly (zero for a source without CAN frames).
    codec::n2k::FastPacketStats fast_packets;
    std::uint64_t receive_errors = 0;
    std::uint64_t reconnects = 0;  ///< times it went from reconnecting back to live
    /// Datagrams the kernel dropped because the socket's receive queue was full
    /// (SO_RXQ_OVFL): input lost before it could be counted any other way.
    std::uint64_t kernel_drops = 0;
    std::map<std::string, std::uint64_t, std::less<>> by_sentence;  ///< "RMC", "VDM:1", …
    std::array<std::uint64_t, codec_error_count> rejects{};         ///< by codec::Error

    [[nodiscard]] std::uint64_t rejected() const noexcept {
        std::uint64_t n = 0;
        for (const auto r : rejects) n += r;
        return n;
    }
};

/// The counters behind SourceStats: written by the one thread that receives, read from any.
///
/// Each datagram's counts are complete before `datagrams` counts it, and each line's before
/// `lines` does (release stores, acquire loads first in snapshot()): a snapshot that shows N
/// datagrams or lines shows everything those N produced. Counts of later datagrams may be in it
/// too, so `lines = observations + rejected() + fragments_buffered +
/// fast_packet_frames_buffered` holds exactly only while nothing arrives.
class SourceCounters {
public:
    /// Receiving thread only.
    void add_datagram(std::size_t bytes) noexcept {
        bytes_.fetch_add(bytes, std::memory_order_relaxed);
        datagrams_.fetch_add(1, std::memory_order_release);
    }
    void add_line() noexcept { lines_.fetch_add(1, std::memory_order_release); }
    /// An observation handed on: counted by its sentence, and the fields it dropped.
    void add_observation(const codec::Observation& observation);
    void add_fragment() noexcept { fragments_buffered_.fetch_add(1, std::memory_order_relaxed); }
    void add_fast_packet_frame() noexcept {
        fast_packet_frames_buffered_.fetch_add(1, std::memory_order_relaxed);
    }
    /// The decoder's fast-packet reassembly as it stands now.
    void set_fast_packets(const codec::n2k::FastPacketStats& f) noexcept {
        fast_packets_completed_.store(f.completed, std::memory_order_relaxed);
        fast_packets_late_.store(f.late, std::memory_order_relaxed);
        for (std::size_t i = 0; i < f.dropped.size(); ++i) {
            fast_packets_dropped_[i].store(f.dropped[i], std::memory_order_relaxed);
        }
    }
    void add_reject(codec::Error e) noexcept {
        rejects_[static_cast<std::size_t>(e)].fetch_add(1, std::memory_order_relaxed);
    }
    void add_receive_error() noexcept { receive_errors_.fetch_add(1, std::memory_order_relaxed); }
    void add_reconnect() noexcept { reconnects_.fetch_add(1, std::memory_order_relaxed); }
    /// The decoder's AIS reassembly drops as they stand now.
    void set_ais(const codec::ais::AssemblerStats& a) noexcept {
        ais_timed_out_.store(a.timed_out, std::memory_order_relaxed);
        ais_evicted_.store(a.evicted, std::memory_order_relaxed);
        ais_abandoned_.store(a.abandoned, std::memory_order_relaxed);
    }
    /// Any thread.
    [[nodiscard]] codec::ais::AssemblerStats ais() const noexcept {
        codec::ais::AssemblerStats a;
        a.timed_out = ais_timed_out_.load(std::memory_order_relaxed);
        a.evicted = ais_evicted_.load(std::memory_order_relaxed);
        a.abandoned = ais_abandoned_.load(std::memory_order_relaxed);
        return a;
    }
    void add_kernel_drops(std::uint64_t n) noexcept {
        kernel_drops_.fetch_add(n, std::memory_order_relaxed);
    }

    /// Any thread.
    [[nodiscard]] SourceStats snapshot() const;

    /// Distinct sentence kinds counted by name; more are counted in `observations` only, so
    /// that whatever arrives the map stays small.
    static constexpr std::size_t max_sentence_kinds = 64;

private:
    using Counter = std::atomic<std::uint64_t>;
    Counter datagrams_{0};
    Counter bytes_{0};
    Counter lines_{0};
    Counter observations_{0};
    Counter fragments_buffered_{0};
    Counter fast_packet_frames_buffered_{0};
    std::array<Counter, field_drop_kinds> fields_dropped_{};
    Counter fast_packets_completed_{0};
    Counter fast_packets_late_{0};
    std::array<Counter, codec::n2k::fast_packet_drop_count> fast_packets_dropped_{};
    Counter receive_errors_{0};
    Counter reconnects_{0};
    Counter ais_timed_out_{0};
    Counter ais_evicted_{0};
    Counter ais_abandoned_{0};
    Counter kernel_drops_{0};
    std::array<Counter, codec_error_count> rejects_{};
    // The receiving thread looks kinds up without the lock (it is the only one that changes
    // the map) and takes it to add one; readers take it to walk the map.
    mutable std::mutex sentence_mutex_;
    std::map<std::string, Counter, std::less<>> by_sentence_;
};

/// A source's state and why, set by its own thread and read from any: the reason is stored
/// before the state, so a reader that sees a state sees its reason or a later one.
class StateCell {
public:
    void set(SourceState s, std::string reason) {
        {
            const std::lock_guard lock{mutex_};
            reason_ = std::move(reason);
        }
        state_.store(s, std::memory_order_release);
    }
    [[nodiscard]] SourceState state() const noexcept {
        return state_.load(std::memory_order_acquire);
    }
    [[nodiscard]] std::string reason() const {
        const std::lock_guard lock{mutex_};
        return reason_;
    }

private:
    std::atomic<SourceState> state_{SourceState::stopped};
    mutable std::mutex mutex_;
    std::string reason_;
};

/// An NMEA 2000 own-ship observation keyed by its sender's address (the tracker's
/// OWN_KEY/SOURCE), for buses that carry several ships (`own_key_by_address`).
void key_own_ship_by_address(codec::Observation& observation);

/// Receives every decoded observation of a source with its arrival time, on the source's
/// thread.
using ObservationSink = std::function<void(codec::Observation&&, double time_s)>;
/// The daemon's simulation clock, in seconds.
using Clock = std::function<double()>;

class Source {
public:
    virtual ~Source() = default;
    /// Opens sockets. Failure here is a start-up error; later faults only change state().
    [[nodiscard]] virtual common::SetupResult<> start() = 0;
    virtual void stop() noexcept = 0;
    /// Any thread, before the source's thread is stopped: a source that blocks in a call (a
    /// Modbus request waiting for its answer) cuts the wait short and starts nothing new.
    virtual void interrupt() noexcept {}
    /// The URI it was configured with, and where it actually listens (ephemeral ports).
    [[nodiscard]] virtual const std::string& name() const noexcept = 0;
    [[nodiscard]] virtual std::string bound_uri() const = 0;
    [[nodiscard]] virtual SourceState state() const noexcept = 0;
    /// Why it is reconnecting or failed ("interface vcan0 is down"); empty otherwise.
    [[nodiscard]] virtual std::string state_reason() const { return {}; }
    /// Multi-sentence AIS messages it dropped unfinished (none for a feed without AIS).
    [[nodiscard]] virtual codec::ais::AssemblerStats ais_stats() const noexcept { return {}; }
    /// A kind's own metric families, declared in `registry` with a collector that writes this
    /// source's samples labelled `label` (`source="…"`); what every source reports is the
    /// SourceSet's (source_set.hpp).
    virtual void add_metrics(metrics::Registry& /*registry*/, const std::string& /*label*/) const {}
    /// A copy of the counters, safe from any thread.
    [[nodiscard]] virtual SourceStats stats() const = 0;
    /// On the tick's thread, every log interval: lines about what only its kind counts (a log's
    /// clock jumps), at most one each, never one per datagram.
    virtual void log_summary(const net::LogSink& /*log*/, const std::string& /*name*/) {}
    /// Whether it can be stepped by the daemon's log clock (a log: candump:, file:), made with
    /// SourceContext::stepped; advance_to() then delivers, on the caller's thread, what the log
    /// holds up to `log_s` seconds of its own time, and is false once it has ended.
    [[nodiscard]] virtual bool steppable() const noexcept { return false; }
    virtual bool advance_to(double /*log_s*/) { return false; }
};

}  // namespace wake::ingest
