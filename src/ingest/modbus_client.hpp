// A Modbus master over TCP or an RTU serial line that believes an answer only once it is the
// answer to the request just sent (codec/modbus_frame.hpp checks each), and gives every request
// a deadline for the whole answer, however slowly its bytes come.
//
// Its own framing on its own socket or line rather than libmodbus's (3.1.6, Debian 12):
// libmodbus's master ignores the MBAP length and the unit id of a TCP answer, misreads the
// protocol id (only an answer with both its bytes non-zero is refused), reports exception codes
// 0 and 12..255 as its own errors, and waits for an answer byte by byte with a timeout that
// starts again at every byte, so that a slave sending a byte every 0.4 s holds a 500 ms request
// for as long as it likes; none of that can be changed from outside it.
//
// Blocking: each request waits at most request_deadline_s(). The source that uses it
// (modbus_source.hpp) runs it on a thread of its own; interrupt() may be called from another
// thread to cut a wait short at stop, over TCP and RTU alike.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "codec/modbus.hpp"
#include "codec/modbus_frame.hpp"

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
    timeout,       ///< no whole answer by the request's deadline
    exception,     ///< the slave answered with a Modbus exception (exception_code())
    crc_error,     ///< RTU: an answer whose CRC is wrong
    bad_response,  ///< an answer, but not to this request (mismatch())
    link_error,    ///< the connection or device failed (reset, closed, I/O error)
};

class Client {
public:
    Client();
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    /// Connects (TCP: within the response timeout) or opens and sets up the line (RTU). False,
    /// with why in error(), if it could not.
    bool connect(const Endpoint& endpoint, double response_timeout_s);
    void close() noexcept;
    [[nodiscard]] bool connected() const noexcept { return fd_ >= 0; }

    /// Reads `range` into `out` (registers; coils one a word, 0 or 1). After an answer whose
    /// framing is lost (codec::modbus::AnswerCheck::framing_lost) over TCP the connection is
    /// closed: what follows on it cannot be told from an answer.
    Outcome read(const codec::modbus::Range& range, std::vector<std::uint16_t>& out);
    /// After an exception: its code, as sent (0..255).
    [[nodiscard]] int exception_code() const noexcept { return exception_code_; }
    /// After a bad response: what was wrong with it.
    [[nodiscard]] codec::modbus::Mismatch mismatch() const noexcept { return mismatch_; }
    /// What went wrong last, for a state reason ("Connection refused", "response timeout: …").
    [[nodiscard]] const std::string& error() const noexcept { return error_; }
    /// Drops what is waiting on the line (a late answer to a timed-out request); on an RTU
    /// line, until it has been silent for an inter-frame gap (at most the response timeout).
    void flush() noexcept;

    /// How long a request for `range` may take, from its first byte sent to its answer's last
    /// received: the response timeout over TCP; on an RTU line the response timeout plus the
    /// time the request and its longest right answer take at the line's rate, so that a slow
    /// line's own transmission is not counted against the slave.
    [[nodiscard]] double request_deadline_s(const codec::modbus::Range& range) const noexcept;

    /// Any thread: cuts short a wait under way (a connect, a request, a flush) and makes every
    /// later one fail at once, until rearm().
    void interrupt() noexcept;
    /// Undoes interrupt(), for a source started again.
    void rearm() noexcept;

private:
    enum class Wait : std::uint8_t { ready, timed_out, interrupted, failed };
    Wait wait_for(short events, std::chrono::steady_clock::time_point deadline);
    bool connect_tcp(const Endpoint& e);
    bool open_rtu(const Endpoint& e);
    Outcome fail_link(std::string why);
    std::string describe(const codec::modbus::Request& q,
                         const codec::modbus::AnswerCheck& c) const;

    int fd_ = -1;
    int wake_fd_ = -1;  ///< an eventfd interrupt() writes, polled beside fd_
    std::atomic<bool> interrupted_{false};
    bool rtu_ = false;
    std::uint8_t unit_ = 1;
    std::uint16_t transaction_ = 0;
    double response_timeout_s_ = 0.5;
    double char_s_ = 0.0;  ///< RTU: one character's time on the line
    int exception_code_ = 0;
    codec::modbus::Mismatch mismatch_ = codec::modbus::Mismatch::length;
    std::string error_;
    std::vector<std::uint8_t> answer_;
};

}  // namespace wake::ingest::modbus
