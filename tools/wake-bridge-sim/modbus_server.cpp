// The Modbus TCP server and RTU slave; see modbus_server.hpp.
//
// libmodbus's server side is a context per transport over one socket at a time: modbus_receive
// reads a request from the context's socket, modbus_reply answers it from a modbus_mapping_t.
// Several TCP clients share the TCP context, each request read and answered with the context
// pointed at its client's socket (modbus_set_socket), as libmodbus's own many-clients example
// does, in a poll() loop over the listening socket, the clients and the serial line. Once poll
// says a socket is readable, modbus_receive reads the rest of the request waiting at most the
// byte timeout between pieces (100 ms on TCP, where a request arrives in one segment; libmodbus's
// 500 ms on a serial line): the most a client sending half a request stalls the others.
#include "modbus_server.hpp"

#include <fcntl.h>
#include <modbus/modbus.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <deque>
#include <vector>

#include "common/host_port.hpp"
#include "modbus_rtu_frame.hpp"
#include "uri/uri.hpp"

namespace wake::bridge_sim {
namespace {

using clock = ModbusServer::clock;

/// What the command line names cannot be opened: a port in use, a device missing.
common::SetupError cannot_open(std::string message) {
    return {std::move(message), common::SetupError::Kind::unreadable};
}

/// Write functions (Modbus Application Protocol v1.1b3 §6): refused, the registers being the
/// simulator's state.
bool is_write(std::uint8_t function) noexcept {
    switch (function) {
        case MODBUS_FC_WRITE_SINGLE_COIL:
        case MODBUS_FC_WRITE_SINGLE_REGISTER:
        case MODBUS_FC_WRITE_MULTIPLE_COILS:
        case MODBUS_FC_WRITE_MULTIPLE_REGISTERS:
        case MODBUS_FC_MASK_WRITE_REGISTER:
        case MODBUS_FC_WRITE_AND_READ_REGISTERS:
            return true;
        default:
            return false;
    }
}

/// A request as read, with what is to become of it and when.
struct Pending {
    clock::time_point due;
    ModbusOutcome outcome = ModbusOutcome::reply;
    std::array<std::uint8_t, MODBUS_MAX_ADU_LENGTH> request{};
    int length = 0;
};

/// A TCP client or the serial line: its socket and its replies not yet due, in order.
struct Peer {
    int fd = -1;
    std::deque<Pending> pending;
};

/// How long poll() sleeps at most, so a stop request is seen within 100 ms (the run's own
/// sleeps use the same slice).
constexpr auto poll_slice = std::chrono::milliseconds(100);
/// How often a lost serial line is opened again.
constexpr auto reopen_interval = std::chrono::seconds(1);

}  // namespace

class ModbusServer::Impl {
public:
    Impl(ModbusImage& image, ModbusServerOptions options)
        : image_(image),
          options_(options),
          tcp_faults_(options.faults, options.seed),
          rtu_faults_(options.faults, options.seed) {
        // A mapping over the image's own buffers (libmodbus reads them in modbus_reply; it
        // writes only for the write functions, which never reach it).
        mapping_.nb_bits = static_cast<int>(image.coil_buffer().size());
        mapping_.tab_bits = image.coil_buffer().data();
        mapping_.nb_registers = static_cast<int>(image.holding_buffer().size());
        mapping_.tab_registers = image.holding_buffer().data();
        mapping_.nb_input_registers = static_cast<int>(image.input_buffer().size());
        mapping_.tab_input_registers = image.input_buffer().data();
    }

    ~Impl() {
        for (Peer& c : clients_) ::close(c.fd);
        if (listen_fd_ >= 0) ::close(listen_fd_);
        if (tcp_ != nullptr) {
            // The sockets are closed above; modbus_free only frees the context.
            modbus_set_socket(tcp_, -1);
            modbus_free(tcp_);
        }
        if (rtu_ != nullptr) {
            if (line_.fd >= 0) modbus_close(rtu_);  // restores the line's settings
            modbus_free(rtu_);
        }
    }

    common::SetupResult<> listen_tcp(std::string_view host_port) {
        // No default address: where a gateway listens is the user's choice to make.
        if (host_port.empty() || host_port.front() == ':') {
            return common::SetupError{uri::quoted(host_port) +
                                      ": give the address to listen on (127.0.0.1: this machine "
                                      "alone)"};
        }
        const common::SetupResult<uri::Uri> parsed =
            uri::parse("modbus-tcp://" + std::string{host_port});
        if (!parsed) return common::SetupError{"expected HOST:PORT, got " + uri::quoted(host_port)};
        const uri::Uri& u = *parsed;
        if (const auto port = uri::check_port(u, 0); !port) {
            return common::SetupError{uri::quoted(host_port) + ": " + port.error().message};
        }
        const std::string port_text = std::to_string(*u.port);
        tcp_ = modbus_new_tcp_pi(u.host.c_str(), port_text.c_str());
        if (tcp_ == nullptr) {
            return cannot_open(std::string{"modbus_new_tcp_pi: "} + modbus_strerror(errno));
        }
        // Room in the backlog for the refused ones too: they are accepted and closed.
        listen_fd_ = modbus_tcp_pi_listen(tcp_, static_cast<int>(2 * max_modbus_clients));
        if (listen_fd_ < 0) {
            return cannot_open("cannot listen on " + std::string{host_port} + ": " +
                               modbus_strerror(errno));
        }
        sockaddr_storage bound{};
        socklen_t size = sizeof bound;
        char host[NI_MAXHOST];
        char port[NI_MAXSERV];
        if (::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &size) != 0 ||
            ::getnameinfo(reinterpret_cast<sockaddr*>(&bound), size, host, sizeof host, port,
                          sizeof port, NI_NUMERICHOST | NI_NUMERICSERV) != 0) {
            return cannot_open("getsockname: " + std::string{std::strerror(errno)});
        }
        tcp_endpoint_ =
            "modbus-tcp://" + common::host_port(host, static_cast<std::uint16_t>(std::stoi(port)));
        modbus_set_byte_timeout(tcp_, 0, 100000);
        return {};
    }

    common::SetupResult<> open_rtu(const std::string& device, const SerialSettings& serial) {
        rtu_ = modbus_new_rtu(device.c_str(), serial.baud, serial.parity, serial.data_bits,
                              serial.stop_bits);
        if (rtu_ == nullptr) {
            return cannot_open(device + ": " + modbus_strerror(errno));
        }
        modbus_set_slave(rtu_, options_.unit.value_or(1));
        if (modbus_connect(rtu_) != 0) {
            return cannot_open(device + ": " + modbus_strerror(errno));
        }
        line_.fd = modbus_get_socket(rtu_);
        rtu_endpoint_ = "modbus-rtu:" + device;
        return {};
    }

    void serve_until(clock::time_point until, const std::atomic<bool>& stop) {
        clock::time_point now = clock::now();
        do {
            send_due(now);
            if (rtu_ != nullptr && line_.fd < 0 && now >= reopen_at_) reopen_line(now);
            fds_.clear();
            if (listen_fd_ >= 0) fds_.push_back({listen_fd_, POLLIN, 0});
            for (const Peer& c : clients_) fds_.push_back({c.fd, POLLIN, 0});
            if (line_.fd >= 0) fds_.push_back({line_.fd, POLLIN, 0});
            clock::time_point wake = std::min(until, now + poll_slice);
            for (const Peer& c : clients_) {
                if (!c.pending.empty()) wake = std::min(wake, c.pending.front().due);
            }
            if (!line_.pending.empty()) wake = std::min(wake, line_.pending.front().due);
            const auto timeout = std::max<clock::duration>(wake - now, clock::duration::zero());
            // Rounded up, so a wait for a reply due in 0.3 ms does not spin.
            const int timeout_ms =
                static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
            const int ready = ::poll(fds_.data(), fds_.size(), timeout_ms);
            now = clock::now();
            if (ready > 0) {
                handle_ready(now);
                now = clock::now();
            }
        } while (now < until && !stop.load(std::memory_order_relaxed));
        send_due(now);
    }

    [[nodiscard]] const std::string& tcp_endpoint() const noexcept { return tcp_endpoint_; }
    [[nodiscard]] const std::string& rtu_endpoint() const noexcept { return rtu_endpoint_; }
    [[nodiscard]] const ModbusCounts& tcp_counts() const noexcept { return tcp_counts_; }
    [[nodiscard]] const ModbusCounts& rtu_counts() const noexcept { return rtu_counts_; }

private:
    void handle_ready(clock::time_point now) {
        std::size_t i = 0;
        const bool accept_ready = listen_fd_ >= 0 && (fds_[i++].revents & POLLIN) != 0;
        // The clients' entries follow in clients_' order; they are closed after the loop, so
        // the indices hold.
        for (Peer& c : clients_) {
            if (fds_[i++].revents != 0) receive_tcp(c, now);
        }
        if (line_.fd >= 0 && i < fds_.size() && fds_[i].fd == line_.fd && fds_[i].revents != 0) {
            receive_rtu(fds_[i].revents, now);
        }
        std::erase_if(clients_, [](const Peer& c) { return c.fd < 0; });
        if (accept_ready) accept_client();
    }

    void accept_client() {
        int s = listen_fd_;
        const int fd = modbus_tcp_pi_accept(tcp_, &s);
        if (fd < 0) {
            ++tcp_counts_.errors;
            return;
        }
        if (clients_.size() >= max_modbus_clients) {
            ::close(fd);
            ++tcp_counts_.refused;
            return;
        }
        // Replies are small and a client waits for each: Nagle's algorithm would hold one back
        // behind a delayed ACK when a client sends requests back to back.
        const int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        clients_.push_back(Peer{fd, {}});
        ++tcp_counts_.clients;
    }

    void close_client(Peer& c) {
        ::close(c.fd);
        c.fd = -1;
        c.pending.clear();
    }

    void receive_tcp(Peer& c, clock::time_point now) {
        modbus_set_socket(tcp_, c.fd);
        Pending p;
        p.length = modbus_receive(tcp_, p.request.data());
        if (p.length < 0) {
            // The client closed (ECONNRESET: libmodbus's name for a read of 0 bytes too) or
            // sent what is not a request (EMBBADDATA: a length past the protocol's; ETIMEDOUT:
            // cut short). Either way the connection's framing is gone: close it.
            if (errno != ECONNRESET) ++tcp_counts_.bad_frames;
            close_client(c);
            return;
        }
        if (p.length == 0) return;
        const int header = modbus_get_header_length(tcp_);
        const std::uint8_t unit = p.request[static_cast<std::size_t>(header - 1)];
        if (options_.unit && unit != *options_.unit) {
            ++tcp_counts_.ignored;
            if (modbus_reply_exception(tcp_, p.request.data(), MODBUS_EXCEPTION_GATEWAY_TARGET) <
                0) {
                ++tcp_counts_.errors;
                close_client(c);
            } else {
                ++tcp_counts_.replies;
            }
            return;
        }
        ++tcp_counts_.requests;
        if (!decide(tcp_faults_, tcp_counts_, p, /*tcp=*/true, now)) {
            if (p.outcome == ModbusOutcome::drop) close_client(c);
            return;
        }
        enqueue(c, std::move(p), now, /*tcp=*/true);
    }

    void receive_rtu(short revents, clock::time_point now) {
        if ((revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 && (revents & POLLIN) == 0) {
            lose_line(now);
            return;
        }
        Pending p;
        p.length = modbus_receive(rtu_, p.request.data());
        if (p.length < 0) {
            if (errno == EMBBADCRC || errno == EMBBADDATA || errno == ETIMEDOUT ||
                errno == EMBXILFUN) {
                // Noise or a frame cut short: what is left of it is thrown away, so the next
                // frame starts clean.
                ++rtu_counts_.bad_frames;
                modbus_flush(rtu_);
            } else {
                lose_line(now);
            }
            return;
        }
        // 0: a frame for another slave (libmodbus checks the address before the CRC).
        if (p.length == 0 || p.request[0] == MODBUS_BROADCAST_ADDRESS) {
            ++rtu_counts_.ignored;
            return;
        }
        ++rtu_counts_.requests;
        if (!decide(rtu_faults_, rtu_counts_, p, /*tcp=*/false, now)) return;
        enqueue(line_, std::move(p), now, /*tcp=*/false);
    }

    /// Draws `p`'s faults; false when it gets no reply (silent or dropped).
    bool decide(ModbusFaultInjector& faults, ModbusCounts& counts, Pending& p, bool tcp,
                clock::time_point now) {
        if (options_.silenced != nullptr && options_.silenced->load(std::memory_order_relaxed)) {
            ++counts.silent;
            return false;
        }
        const bool can_corrupt =
            !tcp && options_.faults.crc > 0.0 &&
            rtu_read_reply({p.request.data(), static_cast<std::size_t>(p.length)}, image_.tables())
                .has_value();
        const ModbusFaultDecision d = faults.decide(tcp, can_corrupt);
        p.outcome = d.outcome;
        p.due = now + d.delay;
        switch (d.outcome) {
            case ModbusOutcome::silent:
                ++counts.silent;
                return false;
            case ModbusOutcome::drop:
                ++counts.dropped;
                return false;
            case ModbusOutcome::exception:
                ++counts.exceptions;
                break;
            case ModbusOutcome::bad_crc:
                ++counts.bad_crc;
                break;
            case ModbusOutcome::reply:
                break;
        }
        if (d.delay.count() > 0) ++counts.slow;
        return true;
    }

    /// Queues `p` behind the peer's earlier replies (a client matches replies to requests in
    /// order), or sends it now if it is due and nothing is ahead of it.
    void enqueue(Peer& peer, Pending p, clock::time_point now, bool tcp) {
        if (!peer.pending.empty()) p.due = std::max(p.due, peer.pending.back().due);
        if (peer.pending.empty() && p.due <= now) {
            send(peer, p, tcp, now);
            return;
        }
        peer.pending.push_back(std::move(p));
    }

    void send_due(clock::time_point now) {
        for (Peer& c : clients_) {
            while (c.fd >= 0 && !c.pending.empty() && c.pending.front().due <= now) {
                const Pending p = std::move(c.pending.front());
                c.pending.pop_front();
                send(c, p, /*tcp=*/true, now);
            }
        }
        std::erase_if(clients_, [](const Peer& c) { return c.fd < 0; });
        while (line_.fd >= 0 && !line_.pending.empty() && line_.pending.front().due <= now) {
            const Pending p = std::move(line_.pending.front());
            line_.pending.pop_front();
            send(line_, p, /*tcp=*/false, now);
        }
    }

    /// Sends `p`'s reply, as it stands now, to `peer`.
    void send(Peer& peer, const Pending& p, bool tcp, clock::time_point now) {
        modbus_t* ctx = tcp ? tcp_ : rtu_;
        ModbusCounts& counts = tcp ? tcp_counts_ : rtu_counts_;
        modbus_set_socket(ctx, peer.fd);
        const int header = modbus_get_header_length(ctx);
        const std::uint8_t function = p.request[static_cast<std::size_t>(header)];
        int rc = 0;
        switch (p.outcome) {
            case ModbusOutcome::exception:
                rc = modbus_reply_exception(ctx, p.request.data(), options_.faults.exception_code);
                break;
            case ModbusOutcome::bad_crc: {
                std::optional<std::vector<std::uint8_t>> frame = rtu_read_reply(
                    {p.request.data(), static_cast<std::size_t>(p.length)}, image_.tables());
                // Built when the fault was drawn, so it builds now: the tables never resize.
                if (!frame) return;
                frame->back() ^= 0xFFU;  // the CRC's high byte, sent last
                rc = write_all(peer.fd, *frame);
                break;
            }
            case ModbusOutcome::reply:
                rc = is_write(function) ? modbus_reply_exception(ctx, p.request.data(),
                                                                 MODBUS_EXCEPTION_ILLEGAL_FUNCTION)
                                        : modbus_reply(ctx, p.request.data(), p.length, &mapping_);
                break;
            case ModbusOutcome::silent:
            case ModbusOutcome::drop:
                return;
        }
        if (rc < 0) {
            ++counts.errors;
            if (tcp) {
                close_client(peer);
            } else {
                lose_line(now);
            }
            return;
        }
        ++counts.replies;
    }

    /// Writes all of `bytes` to a descriptor that may be non-blocking (libmodbus opens serial
    /// lines with O_NDELAY): 0, or -1 on an error.
    static int write_all(int fd, const std::vector<std::uint8_t>& bytes) {
        std::size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
            if (n > 0) {
                done += static_cast<std::size_t>(n);
                continue;
            }
            if (n < 0 && errno == EINTR) continue;
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
                pollfd p{fd, POLLOUT, 0};
                if (::poll(&p, 1, 1000) > 0) continue;
            }
            return -1;
        }
        return 0;
    }

    void lose_line(clock::time_point now) {
        ++rtu_counts_.errors;
        modbus_close(rtu_);
        line_.fd = -1;
        line_.pending.clear();
        reopen_at_ = now + reopen_interval;
    }

    void reopen_line(clock::time_point now) {
        if (modbus_connect(rtu_) == 0) {
            line_.fd = modbus_get_socket(rtu_);
        } else {
            reopen_at_ = now + reopen_interval;
        }
    }

    ModbusImage& image_;
    ModbusServerOptions options_;
    modbus_mapping_t mapping_{};
    ModbusFaultInjector tcp_faults_;
    ModbusFaultInjector rtu_faults_;
    ModbusCounts tcp_counts_;
    ModbusCounts rtu_counts_;

    modbus_t* tcp_ = nullptr;
    int listen_fd_ = -1;
    std::vector<Peer> clients_;
    std::string tcp_endpoint_;

    modbus_t* rtu_ = nullptr;
    Peer line_;
    clock::time_point reopen_at_{};
    std::string rtu_endpoint_;

    std::vector<pollfd> fds_;
};

ModbusServer::ModbusServer(ModbusImage& image, ModbusServerOptions options)
    : impl_(std::make_unique<Impl>(image, options)) {}

ModbusServer::~ModbusServer() = default;

common::SetupResult<> ModbusServer::listen_tcp(std::string_view host_port) {
    return impl_->listen_tcp(host_port);
}

common::SetupResult<> ModbusServer::open_rtu(const std::string& device,
                                             const SerialSettings& serial) {
    return impl_->open_rtu(device, serial);
}

std::string ModbusServer::tcp_endpoint() const {
    return impl_->tcp_endpoint();
}

std::string ModbusServer::rtu_endpoint() const {
    return impl_->rtu_endpoint();
}

void ModbusServer::serve_until(clock::time_point until, const std::atomic<bool>& stop) {
    impl_->serve_until(until, stop);
}

const ModbusCounts& ModbusServer::tcp_counts() const noexcept {
    return impl_->tcp_counts();
}

const ModbusCounts& ModbusServer::rtu_counts() const noexcept {
    return impl_->rtu_counts();
}

}  // namespace wake::bridge_sim
