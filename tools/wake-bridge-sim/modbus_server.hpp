// The bridge simulator's Modbus output: a ModbusImage served as a Modbus TCP server (several
// clients at once) and as an RTU slave on a serial line or a pty, through libmodbus's server
// side, so that waked's Modbus source can be run against a gateway whose every register is
// known. It runs in the run's own thread: run_bridge_sim waits through serve_until() between
// steps, so the registers change only between requests and nothing is shared with another
// thread. Faults (modbus_faults.hpp) are drawn per request; a late reply is queued, not slept
// on, so one slow answer never holds up another client.
//
// The registers are read-only: a write function (5, 6, 15, 16, 22, 23) is answered with
// exception 1, illegal function, as a gateway that only publishes state answers it; the next
// step would overwrite a written value anyway.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/setup_error.hpp"
#include "modbus_faults.hpp"
#include "modbus_image.hpp"

namespace wake::bridge_sim {

/// A serial line's character format. Modbus over serial line v1.02 §2.5.1: 8 data bits, even
/// parity by default, 1 stop bit (2 without parity, so every character is 11 bits); §2.5.1 and
/// §3.3.1 make 19,200 and 9,600 bit/s the rates every device has, 19,200 the default.
struct SerialSettings {
    int baud = 19200;
    char parity = 'E';  ///< 'N', 'E' or 'O'
    int data_bits = 8;
    int stop_bits = 1;
};

/// Most TCP clients served at once; a further connection is accepted and closed at once (a
/// refusal the client sees straight away, rather than a connection left in the backlog). Real
/// gateways allow a handful (often 4 to 16); 8 is enough for a daemon and a few pollers.
inline constexpr std::size_t max_modbus_clients = 8;

struct ModbusServerOptions {
    /// The unit id answered. RTU: the slave address, 1..247 (default 1); a frame for another
    /// address is ignored, and a broadcast (address 0) is never answered (v1.02 §2.1). TCP: nothing
    /// answers every unit id, echoing it (a Modbus TCP device is addressed by its IP, and the
    /// Messaging on TCP/IP Implementation Guide v1.0b §4.4.2 has it ignore the unit id); a
    /// given id makes every other one get exception 11, gateway target device failed to
    /// respond, as a TCP-to-RTU gateway answers for a slave that is not on its line.
    std::optional<std::uint8_t> unit;
    ModbusFaultRates faults;
    std::uint64_t seed = 1;
    /// While set, every request is read and not answered (counted as silent); SIGUSR1 toggles
    /// it in wake-bridge-sim. Null: never.
    const std::atomic<bool>* silenced = nullptr;
};

/// What one transport did; faults counted as they are applied.
struct ModbusCounts {
    std::uint64_t requests = 0;    ///< for this unit, faulted ones included
    std::uint64_t replies = 0;     ///< frames sent, exception replies included
    std::uint64_t ignored = 0;     ///< for another unit, or RTU broadcasts
    std::uint64_t bad_frames = 0;  ///< not readable as a request (bad CRC, too long, cut short)
    std::uint64_t silent = 0;
    std::uint64_t exceptions = 0;  ///< injected exception replies
    std::uint64_t slow = 0;
    std::uint64_t dropped = 0;
    std::uint64_t bad_crc = 0;
    std::uint64_t clients = 0;  ///< TCP connections accepted and served
    std::uint64_t refused = 0;  ///< TCP connections closed at once: max_modbus_clients reached
    std::uint64_t errors = 0;   ///< replies that could not be sent; the serial line lost
};

class ModbusServer {
public:
    using clock = std::chrono::steady_clock;

    /// Serves `image`, which must outlive the server.
    ModbusServer(ModbusImage& image, ModbusServerOptions options);
    ~ModbusServer();
    ModbusServer(const ModbusServer&) = delete;
    ModbusServer& operator=(const ModbusServer&) = delete;

    /// Listens on `host_port` (HOST:PORT, an IPv6 address in brackets; port 0: a free one).
    /// The reason if it cannot.
    [[nodiscard]] common::SetupResult<> listen_tcp(std::string_view host_port);
    /// Opens `device` as an RTU slave; the reason if it cannot.
    [[nodiscard]] common::SetupResult<> open_rtu(const std::string& device,
                                                 const SerialSettings& serial);

    /// `modbus-tcp://HOST:PORT` with the address and port bound; empty without TCP.
    [[nodiscard]] std::string tcp_endpoint() const;
    /// `modbus-rtu:DEVICE`; empty without RTU.
    [[nodiscard]] std::string rtu_endpoint() const;

    /// Answers requests and sends the replies due until `until` or `stop`, at least once over
    /// what is ready when `until` has already passed.
    void serve_until(clock::time_point until, const std::atomic<bool>& stop);

    [[nodiscard]] const ModbusCounts& tcp_counts() const noexcept;
    [[nodiscard]] const ModbusCounts& rtu_counts() const noexcept;

private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::bridge_sim
