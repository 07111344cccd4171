// Modbus master, its own framing on a socket or serial line; see modbus_client.hpp.
#include "ingest/modbus_client.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace wake::ingest::modbus {

namespace mb = codec::modbus;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::string errno_text(int err) {
    return std::strerror(err);
}

SteadyClock::duration seconds(double s) {
    return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

std::string millis_text(double s) {
    return std::to_string(static_cast<long>(std::lround(s * 1e3))) + " ms";
}

/// termios's name for `baud`, or 0 for a rate it has none for.
speed_t termios_speed(int baud) {
    struct Rate {
        int baud;
        speed_t speed;
    };
    static constexpr Rate rates[] = {
        {300, B300},         {600, B600},         {1200, B1200},       {2400, B2400},
        {4800, B4800},       {9600, B9600},       {19200, B19200},     {38400, B38400},
        {57600, B57600},     {115200, B115200},   {230400, B230400},   {460800, B460800},
        {500000, B500000},   {576000, B576000},   {921600, B921600},   {1000000, B1000000},
        {1152000, B1152000}, {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000},
        {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000},
    };
    for (const Rate& r : rates) {
        if (r.baud == baud) return r.speed;
    }
    return 0;
}

}  // namespace

std::string Endpoint::describe() const {
    if (rtu) return "modbus-rtu:" + device;
    const bool v6 = host.find(':') != std::string::npos;
    return "modbus-tcp://" + (v6 ? "[" + host + "]" : host) + ":" + port;
}

Client::Client() : wake_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

Client::~Client() {
    close();
    if (wake_fd_ >= 0) ::close(wake_fd_);
}

void Client::close() noexcept {
    if (fd_ < 0) return;
    ::close(fd_);
    fd_ = -1;
}

void Client::interrupt() noexcept {
    interrupted_.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    if (wake_fd_ >= 0) (void)!::write(wake_fd_, &one, sizeof one);
}

void Client::rearm() noexcept {
    std::uint64_t n = 0;
    if (wake_fd_ >= 0) (void)!::read(wake_fd_, &n, sizeof n);
    interrupted_.store(false, std::memory_order_release);
}

Client::Wait Client::wait_for(short events, SteadyClock::time_point deadline) {
    pollfd p[2] = {{fd_, events, 0}, {wake_fd_, POLLIN, 0}};
    for (;;) {
        if (interrupted_.load(std::memory_order_acquire)) return Wait::interrupted;
        const auto left = deadline - SteadyClock::now();
        if (left <= SteadyClock::duration::zero()) return Wait::timed_out;
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
        const timespec ts{static_cast<time_t>(ns / 1'000'000'000),
                          static_cast<long>(ns % 1'000'000'000)};
        const int n = ::ppoll(p, wake_fd_ >= 0 ? 2 : 1, &ts, nullptr);
        if (n < 0) {
            if (errno == EINTR) continue;
            return Wait::failed;
        }
        if (n == 0) return Wait::timed_out;
        if (p[1].revents != 0) return Wait::interrupted;
        // Errors and hang-ups too: the read or write that follows says which.
        if (p[0].revents != 0) return Wait::ready;
    }
}

bool Client::connect(const Endpoint& e, double response_timeout_s) {
    close();
    rtu_ = e.rtu;
    unit_ = static_cast<std::uint8_t>(e.unit);
    response_timeout_s_ = response_timeout_s;
    if (interrupted_.load(std::memory_order_acquire)) {
        error_ = "interrupted";
        return false;
    }
    const bool ok = e.rtu ? open_rtu(e) : connect_tcp(e);
    if (ok) error_.clear();
    return ok;
}

bool Client::connect_tcp(const Endpoint& e) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* found = nullptr;
    if (const int rc = ::getaddrinfo(e.host.c_str(), e.port.c_str(), &hints, &found); rc != 0) {
        error_ = ::gai_strerror(rc);
        return false;
    }
    const auto deadline = SteadyClock::now() + seconds(response_timeout_s_);
    error_ = "no address";
    for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
        fd_ = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (fd_ < 0) {
            error_ = errno_text(errno);
            continue;
        }
        if (::connect(fd_, a->ai_addr, a->ai_addrlen) != 0) {
            if (errno != EINPROGRESS) {
                error_ = errno_text(errno);
                close();
                continue;
            }
            const Wait w = wait_for(POLLOUT, deadline);
            int err = 0;
            socklen_t len = sizeof err;
            if (w == Wait::ready && ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len) != 0) {
                err = errno;
            }
            if (w != Wait::ready || err != 0) {
                error_ = w == Wait::timed_out
                             ? "connect timed out after " + millis_text(response_timeout_s_)
                         : w == Wait::interrupted ? std::string{"interrupted"}
                         : err != 0               ? errno_text(err)
                                                  : errno_text(errno);
                close();
                if (w == Wait::interrupted) break;
                continue;
            }
        }
        // Requests are small and each waits for its answer: Nagle's delay would only add to
        // every round trip.
        const int one = 1;
        (void)::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        break;
    }
    ::freeaddrinfo(found);
    return fd_ >= 0;
}

bool Client::open_rtu(const Endpoint& e) {
    const speed_t speed = termios_speed(e.baud);
    if (speed == 0) {
        error_ = "no termios rate for " + std::to_string(e.baud) + " baud";
        return false;
    }
    fd_ = ::open(e.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        error_ = errno_text(errno);
        return false;
    }
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
        error_ = errno_text(errno);
        close();
        return false;
    }
    // Raw bytes, the line's character format (Modbus over Serial Line v1.02 §2.5.1: 1 start
    // bit, 8 data bits, a parity bit or a second stop bit), no modem control.
    ::cfmakeraw(&t);
    t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
    constexpr tcflag_t sizes[] = {CS5, CS6, CS7, CS8};
    t.c_cflag |= sizes[std::clamp(e.data_bits, 5, 8) - 5] | CLOCAL | CREAD;
    if (e.parity != 'N') t.c_cflag |= PARENB;
    if (e.parity == 'O') t.c_cflag |= PARODD;
    if (e.stop_bits == 2) t.c_cflag |= CSTOPB;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
        ::tcsetattr(fd_, TCSANOW, &t) != 0) {
        error_ = errno_text(errno);
        close();
        return false;
    }
    (void)::tcflush(fd_, TCIOFLUSH);
    const int bits = 1 + e.data_bits + (e.parity != 'N' ? 1 : 0) + e.stop_bits;
    char_s_ = static_cast<double>(bits) / static_cast<double>(e.baud);
    return true;
}

double Client::request_deadline_s(const mb::Range& range) const noexcept {
    if (!rtu_) return response_timeout_s_;
    const mb::Request q = mb::read_request(range, unit_, 0);
    const std::size_t chars = mb::rtu_request_bytes + 5 + mb::answer_data_bytes(q);
    return response_timeout_s_ + char_s_ * static_cast<double>(chars);
}

Outcome Client::fail_link(std::string why) {
    error_ = std::move(why);
    close();
    return Outcome::link_error;
}

std::string Client::describe(const mb::Request& q, const mb::AnswerCheck& c) const {
    // This text becomes the source's state reason, a label of wake_source_state: what a slave
    // sends picks among a few hundred texts at most (a unit, a function, a byte count), never
    // among the 65,536 of a 16-bit word, which a hostile slave could turn into a new series
    // every poll.
    const auto& a = answer_;
    switch (c.mismatch) {
        case mb::Mismatch::protocol_id:
            return "answer of a protocol id other than 0 (Modbus)";
        case mb::Mismatch::length:
            if (!rtu_ && c.framing_lost) return "answer of an MBAP length outside 2..254";
            return "answer of " + std::to_string(c.size) + " bytes, not the " +
                   std::to_string(mb::answer_data_bytes(q)) + " data bytes asked for";
        case mb::Mismatch::transaction_id:
            return "answer to another transaction than the request's";
        case mb::Mismatch::unit_id:
            return "answer from unit " + std::to_string(a[rtu_ ? 0 : 6]) + ", not " +
                   std::to_string(q.unit);
        case mb::Mismatch::function:
            return "answer of function " + std::to_string(a[rtu_ ? 1 : 7]) + " to function " +
                   std::to_string(q.function);
    }
    return "bad answer";
}

Outcome Client::read(const mb::Range& range, std::vector<std::uint16_t>& out) {
    if (fd_ < 0 || interrupted_.load(std::memory_order_acquire)) {
        error_ = fd_ < 0 ? "not connected" : "interrupted";
        return Outcome::link_error;
    }
    // A new transaction id each request (Modbus Messaging on TCP/IP v1.0b §3.1.3), so that a
    // late answer to an earlier one is told apart.
    const mb::Request q = mb::read_request(range, unit_, ++transaction_);
    const double budget_s = request_deadline_s(range);
    const auto deadline = SteadyClock::now() + seconds(budget_s);

    const auto tcp_bytes = mb::tcp_request(q);
    const auto rtu_bytes = mb::rtu_request(q);
    const std::span<const std::uint8_t> request =
        rtu_ ? std::span<const std::uint8_t>{rtu_bytes} : std::span<const std::uint8_t>{tcp_bytes};
    for (std::size_t sent = 0; sent < request.size();) {
        const ssize_t k =
            rtu_ ? ::write(fd_, request.data() + sent, request.size() - sent)
                 : ::send(fd_, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
        if (k > 0) {
            sent += static_cast<std::size_t>(k);
            continue;
        }
        if (k < 0 && errno != EAGAIN && errno != EINTR) return fail_link(errno_text(errno));
        const Wait w = wait_for(POLLOUT, deadline);
        if (w == Wait::timed_out) {
            error_ = "request not sent within " + millis_text(budget_s);
            return Outcome::timeout;
        }
        if (w != Wait::ready) return fail_link(w == Wait::interrupted ? "interrupted" : "poll");
    }

    answer_.clear();
    for (;;) {
        const mb::AnswerCheck c =
            rtu_ ? mb::check_rtu_answer(q, answer_) : mb::check_tcp_answer(q, answer_);
        switch (c.step) {
            case mb::AnswerCheck::Step::more:
                break;
            case mb::AnswerCheck::Step::data:
                out.resize(range.count);
                mb::unpack_answer(q, c.data, out);
                return Outcome::ok;
            case mb::AnswerCheck::Step::exception:
                exception_code_ = c.exception_code;
                error_ = "exception " + std::to_string(c.exception_code);
                return Outcome::exception;
            case mb::AnswerCheck::Step::crc_error:
                error_ = "answer with a wrong CRC";
                return Outcome::crc_error;
            case mb::AnswerCheck::Step::mismatch:
                mismatch_ = c.mismatch;
                error_ = describe(q, c);
                if (c.framing_lost && !rtu_) close();
                return Outcome::bad_response;
        }
        // The answer so far, and no more: what follows it is the next one's.
        const std::size_t have = answer_.size();
        const Wait w = wait_for(POLLIN, deadline);
        if (w == Wait::timed_out) {
            error_ = "response timeout: " + std::to_string(have) + " of " + std::to_string(c.size) +
                     " bytes within " + millis_text(budget_s);
            return Outcome::timeout;
        }
        if (w != Wait::ready) return fail_link(w == Wait::interrupted ? "interrupted" : "poll");
        answer_.resize(c.size);
        const ssize_t k = rtu_ ? ::read(fd_, answer_.data() + have, c.size - have)
                               : ::recv(fd_, answer_.data() + have, c.size - have, 0);
        if (k > 0) {
            answer_.resize(have + static_cast<std::size_t>(k));
            continue;
        }
        answer_.resize(have);
        if (k == 0 && !rtu_) return fail_link("connection closed by the slave");
        if (k < 0 && errno != EAGAIN && errno != EINTR) return fail_link(errno_text(errno));
    }
}

void Client::flush() noexcept {
    if (fd_ < 0) return;
    std::uint8_t scratch[512];
    if (!rtu_) {
        // What is waiting now, and no more than 64 KiB of it: a slave that sends without pause
        // must not hold the poll here (the next answer's check resynchronises or closes).
        for (int i = 0; i < 128 && ::recv(fd_, scratch, sizeof scratch, MSG_DONTWAIT) > 0; ++i) {
        }
        return;
    }
    // A serial line has no framing but its silences (Modbus over Serial Line v1.02 §2.5.1.1: a
    // frame ends with 3.5 characters of silence): read until the line has been silent that
    // long, or 20 ms, what a pty relay (socat) may take between the chunks of one frame; never
    // beyond the response timeout.
    (void)::tcflush(fd_, TCIFLUSH);
    const auto gap = seconds(std::max(3.5 * char_s_, 0.02));
    const auto end = SteadyClock::now() + seconds(response_timeout_s_);
    while (SteadyClock::now() < end) {
        if (wait_for(POLLIN, std::min(end, SteadyClock::now() + gap)) != Wait::ready) return;
        if (::read(fd_, scratch, sizeof scratch) <= 0) return;
    }
}

}  // namespace wake::ingest::modbus
