// One input feed of the daemon, and what it counts.
//
// A source owns its sockets, turns what arrives into codec observations and hands each to a
// sink with the time it arrived (simulation time, from the clock the daemon gives it). Bad
// input never leaves the source: it is dropped and counted per reason (codec::Error), and the
// daemon logs a summary of the counts every few seconds, never a line per datagram. Later
// sources (SocketCAN, candump files, Modbus) implement the same interface.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <system_error>

#include "codec/error.hpp"
#include "codec/observation.hpp"

namespace wake::ingest {

enum class SourceState : std::uint8_t { stopped, live, failed };

inline constexpr std::size_t codec_error_count = codec::error_count;

struct SourceStats {
    std::uint64_t datagrams = 0;
    std::uint64_t bytes = 0;
    /// Lines (NMEA 0183 and AIS sentences) and ShipState records that arrived. Each ends as
    /// exactly one of: an observation handed on, a reject (by reason), or a fragment buffered
    /// until its message is whole: lines = observations + rejected() + fragments_buffered.
    std::uint64_t lines = 0;
    std::uint64_t observations = 0;        ///< decoded and handed on
    std::uint64_t fragments_buffered = 0;  ///< AIS fragments taken in to wait for the rest
    std::uint64_t receive_errors = 0;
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

/// Receives every decoded observation of a source with its arrival time.
using ObservationSink = std::function<void(const codec::Observation&, double time_s)>;
/// The daemon's simulation clock, in seconds.
using Clock = std::function<double()>;

class Source {
public:
    virtual ~Source() = default;
    /// Opens sockets. Failure here is a start-up error; later faults only change state().
    [[nodiscard]] virtual std::error_code start() = 0;
    virtual void stop() noexcept = 0;
    /// The URI it was configured with, and where it actually listens (ephemeral ports).
    [[nodiscard]] virtual const std::string& name() const noexcept = 0;
    [[nodiscard]] virtual std::string bound_uri() const = 0;
    [[nodiscard]] virtual SourceState state() const noexcept = 0;
    [[nodiscard]] virtual const SourceStats& stats() const noexcept = 0;
};

}  // namespace wake::ingest
