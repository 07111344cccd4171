// A Modbus master over TCP or an RTU serial line: libmodbus's context, owned, with every
// outcome of a read told apart (an answer, a timeout, an exception by code, a CRC error, a
// malformed answer, the link gone), which libmodbus reports only through errno.
//
// Blocking, as libmodbus is: each read waits at most the response timeout. The source that
// uses it (modbus_source.hpp) runs it on a thread of its own. interrupt() may be called from
// another thread to cut a wait short at stop: a TCP socket is shut down at once; a serial line
// returns by its timeout.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "codec/modbus.hpp"

struct _modbus;  // libmodbus's context (modbus_t)

namespace wake::ingest::modbus {

/// Where a master reaches its slave.
struct Endpoint {
    bool rtu = false;
    // TCP
    std::string host;
    std::string port = "502";
    // RTU
    std::string device;
    int baud = 19200;
    char parity = 'E';  ///< 'N', 'E' or 'O'
    int data_bits = 8;
    int stop_bits = 1;
    /// The unit (slave) id: 1..247 on a serial line; 0..255 over TCP (gateways route by it).
    int unit = 1;

    /// "modbus-tcp://HOST:PORT" or "modbus-rtu:DEVICE", for messages.
    [[nodiscard]] std::string describe() const;
};

enum class Outcome : std::uint8_t {
    ok,
    timeout,       ///< no (whole) answer within the response timeout
    exception,     ///< the slave answered with a Modbus exception (code())
    crc_error,     ///< RTU: an answer whose CRC is wrong
    bad_response,  ///< an answer of the wrong length, function, slave or transaction
    link_error,    ///< the connection or device failed (reset, closed, I/O error)
};

class Client {
public:
    Client() = default;
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    /// Makes the context and connects (TCP: at most the response timeout; RTU: opens the line).
    /// False, with why in error(), if it could not.
    bool connect(const Endpoint& endpoint, double response_timeout_s);
    void close() noexcept;
    [[nodiscard]] bool connected() const noexcept { return ctx_ != nullptr; }

    /// Reads `range` into `out` (registers; coils one a word, 0 or 1).
    Outcome read(const codec::modbus::Range& range, std::vector<std::uint16_t>& out);
    /// After an exception: its code (1..255).
    [[nodiscard]] int exception_code() const noexcept { return exception_code_; }
    /// What went wrong last, for a state reason ("Connection refused", "Response timed out").
    [[nodiscard]] const std::string& error() const noexcept { return error_; }
    /// Drops what is waiting on the line (a late answer to a timed-out request).
    void flush() noexcept;

    /// Any thread: cuts short a wait under way (TCP) and makes reads fail until connect().
    void interrupt() noexcept;

private:
    Outcome classify(int err);

    _modbus* ctx_ = nullptr;
    // The socket interrupt() shuts down, under the lock so that close() cannot free its number
    // for reuse in between.
    std::mutex socket_mutex_;
    int socket_ = -1;
    std::atomic<bool> interrupted_{false};
    bool rtu_ = false;
    int exception_code_ = 0;
    std::string error_;
    std::vector<std::uint8_t> bits_;
};

}  // namespace wake::ingest::modbus
