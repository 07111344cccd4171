// `modbus-tcp://HOST:PORT?…` and `modbus-rtu:DEVICE?…`: a bridge gateway's registers, polled.
//
// A Modbus master (modbus_client.hpp) that reads the registers and coils of a
// register map (codec/modbus_map.hpp, `[modbus.map.NAME]`) every interval, in the fewest
// requests the map allows, and hands the tracker one observation per vessel block each poll.
//
//   modbus-tcp://HOST[:PORT]?unit=ID&map=NAME&interval_ms=MS               (port 502)
//   modbus-rtu:DEVICE?baud=B&parity=N|E|O&data=8&stop=1&unit=ID&map=NAME&interval_ms=MS
//
// unit: the slave id (default 1); map: default "default"; interval_ms: 100 by default
// (10..60,000); baud 19,200, parity E, 8 data bits and 1 stop bit by default (Modbus over
// Serial Line v1.02 §2.5.1: even parity is the default).
//
// Robustness. Each request has a deadline for its whole answer, response_timeout_ms (500; on
// an RTU line plus the answer's own time on the wire, Client::request_deadline_s), however its
// bytes trickle in. An answer is used only if it answers the request (transaction and unit id,
// function, lengths, CRC: codec/modbus_frame.hpp); one that does not is counted by reason and
// never applied. A request that times out, or whose answer is not its own or fails its CRC, is
// sent again up to `retries` (2) times (over TCP an answer whose framing is lost ends the
// connection instead);
// an exception answer is counted by its code and not retried (the slave answered: the range is
// left out of that poll and the rest is used). A range that gets no answer after its retries,
// or a connection that fails, means the slave is lost: its vessels are marked stale at once
// (they stop emitting), the source goes `reconnecting` with the reason, and connects again
// after a backoff that doubles from reconnect_first_ms (200) to reconnect_max_ms (5,000), each
// wait drawn between half and all of it (jitter, so that many pollers of one gateway do not
// come back in step). Options of `[source."URI"]`: response_timeout_ms, retries,
// reconnect_first_ms, reconnect_max_ms.
//
// Runs on the thread of the executor it is given, one the source has to itself: the client
// blocks, so a slow or hung slave delays this source alone, never a tick or another source.
// name(), bound_uri(), state(), state_reason(), stats() and modbus_stats() may be called from
// any thread; interrupt() too, to cut a wait short at stop.
#pragma once

#include <asio/any_io_executor.hpp>
#include <asio/steady_timer.hpp>

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "codec/modbus_map.hpp"
#include "ingest/modbus_client.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"

namespace wake::ingest {

/// The `modbus-tcp` and `modbus-rtu` kinds.
[[nodiscard]] const SourceKind& modbus_tcp_source_kind();
[[nodiscard]] const SourceKind& modbus_rtu_source_kind();

/// What a Modbus URI says.
struct ModbusUri {
    modbus::Endpoint endpoint;
    std::string map = "default";
    double interval_s = 0.1;
};
/// `text` read as a modbus-tcp:// or modbus-rtu: URI, or the problem.
[[nodiscard]] common::SetupResult<ModbusUri> parse_modbus_uri(std::string_view text);

/// Waits between attempts to reach a device: doubling from `first_s` to at most `max_s`, each
/// drawn uniformly from half to all of the current step, so never above `max_s`.
class Backoff {
public:
    Backoff(double first_s, double max_s, std::uint64_t seed) noexcept
        : first_s_(first_s), max_s_(max_s), step_s_(first_s), rng_(seed) {}
    /// The next wait, in seconds.
    double next() noexcept {
        const double step = step_s_;
        step_s_ = std::min(step_s_ * 2.0, max_s_);
        return std::uniform_real_distribution<double>{step / 2.0, step}(rng_);
    }
    /// After a success: the next wait starts from first_s again.
    void reset() noexcept { step_s_ = first_s_; }

private:
    double first_s_, max_s_, step_s_;
    std::mt19937_64 rng_;
};

struct ModbusSourceOptions {
    std::string uri;
    ModbusUri target;
    std::shared_ptr<const codec::modbus::Map> map;
    double response_timeout_s = 0.5;
    int retries = 2;
    double reconnect_first_s = 0.2;
    double reconnect_max_s = 5.0;
    /// The jitter's seed; 0: a random one.
    std::uint64_t seed = 0;
};

/// What a Modbus master (modbus-tcp:, modbus-rtu:) asked and how each request ended.
struct ModbusStats {
    std::uint64_t polls = 0;      ///< rounds of the map's reads
    std::uint64_t requests = 0;   ///< read requests sent, retries included
    std::uint64_t responses = 0;  ///< answered with data
    std::uint64_t timeouts = 0;
    std::uint64_t crc_errors = 0;   ///< RTU answers with a wrong CRC
    std::uint64_t link_errors = 0;  ///< the connection or line failed under a request
    /// Answers not to the request sent, by codec::modbus::Mismatch.
    std::array<std::uint64_t, codec::modbus::mismatch_count> bad_responses{};
    /// Exception answers by their code as sent, 0..255: v1.1b3 §7 defines 1..11, but a slave
    /// may send any byte, and each is counted as what it is.
    std::array<std::uint64_t, 256> exceptions{};
    /// Round trips of the requests answered with data, summed.
    std::uint64_t response_ns_sum = 0;
};

/// A Modbus master's requests and how each ended (ModbusStats), as the polling thread counts
/// them and any thread reads them.
class ModbusCounters {
public:
    /// The polling thread only.
    enum class Event : std::uint8_t { poll, request, timeout, crc_error, link_error };
    static constexpr std::size_t event_count = static_cast<std::size_t>(Event::link_error) + 1;
    void add(Event e) noexcept {
        events_[static_cast<std::size_t>(e)].fetch_add(1, std::memory_order_relaxed);
    }
    void add_response(std::uint64_t round_trip_ns) noexcept {
        responses_.fetch_add(1, std::memory_order_relaxed);
        response_ns_.fetch_add(round_trip_ns, std::memory_order_relaxed);
    }
    /// By the code as the slave sent it, whatever byte that is.
    void add_exception(int code) noexcept {
        exceptions_[static_cast<std::size_t>(code) & 0xFFU].fetch_add(1, std::memory_order_relaxed);
    }
    void add_bad_response(codec::modbus::Mismatch why) noexcept {
        bad_[static_cast<std::size_t>(why)].fetch_add(1, std::memory_order_relaxed);
    }
    /// Any thread.
    [[nodiscard]] ModbusStats snapshot() const noexcept;

private:
    using Counter = std::atomic<std::uint64_t>;
    std::array<Counter, event_count> events_{};
    Counter responses_{0};
    Counter response_ns_{0};
    std::array<Counter, codec::modbus::mismatch_count> bad_{};
    std::array<Counter, 256> exceptions_{};
};

class ModbusSource final : public SourceBase {
public:
    ModbusSource(ModbusSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
                 Clock clock);
    ~ModbusSource() override;

    /// Starts connecting (on the executor's thread); an error only for a map that reads
    /// nothing.
    [[nodiscard]] common::SetupResult<> start() override { return common::opened(open_feed()); }
    /// On the executor's thread, or once that thread has stopped.
    void stop() noexcept override;
    void interrupt() noexcept override;
    /// Its requests, zero before the first; any thread.
    [[nodiscard]] ModbusStats modbus_stats() const { return modbus_counters_.snapshot(); }
    /// wake_modbus_*: polls, requests and how each ended (modbus_metrics.cpp).
    void add_metrics(metrics::Registry& registry, const std::string& label) const override;

private:
    /// start()'s work: the operating system's reason when it cannot open.
    [[nodiscard]] std::error_code open_feed();
    void connect();
    void poll();
    /// Reads one range with its retries; false when the slave is lost (the reason in `why`).
    bool read_range(const codec::modbus::Range& range, std::string& why);
    void lost(std::string reason);
    void schedule(std::chrono::steady_clock::time_point at, void (ModbusSource::*step)());

    ModbusSourceOptions options_;
    std::vector<codec::modbus::Range> reads_;
    asio::steady_timer timer_;
    modbus::Client client_;
    Backoff backoff_;
    codec::modbus::RegisterImage image_;
    std::vector<std::uint16_t> values_;
    std::vector<codec::Observation> decoded_;
    std::chrono::steady_clock::time_point next_poll_{};
    ModbusCounters modbus_counters_;
    std::atomic<bool> stopping_{false};
};

}  // namespace wake::ingest
