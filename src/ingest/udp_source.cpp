// UDP source; see udp_source.hpp.
#include "ingest/udp_source.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <exception>

#include <asio/ip/multicast.hpp>

#include "codec/ship_state_datagram.hpp"
#include "common/host_port.hpp"
#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

common::SetupResult<UdpEndpoint> parse_udp_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    if (uri::scheme_of(text) != "udp" || text.substr(3, 3) != "://") {
        return fail("expected udp://HOST:PORT");
    }
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    if (!u.query.empty()) return fail("unexpected query after the port");
    if (auto port = uri::check_port(u, 0); !port) return std::move(port).error();
    std::string host = u.host == "localhost" ? std::string{"127.0.0.1"} : u.host;
    std::error_code ec;
    const asio::ip::address address = asio::ip::make_address(host, ec);
    if (ec) {
        return fail("host '" + u.host +
                    "' is not an IPv4 address, a bracketed IPv6 address or localhost");
    }
    if (u.bracketed != address.is_v6()) {
        return fail(u.bracketed ? "host '" + u.host + "' in brackets is not an IPv6 address"
                                : "IPv6 host '" + u.host + "' must be in brackets");
    }
    return UdpEndpoint{std::move(host), *u.port};
}

namespace {

struct UdpKindOptions final : SourceOptions {
    UdpSourceOptions udp;
};

class UdpKind final : public SourceKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "udp"; }
    [[nodiscard]] std::string_view form() const noexcept override { return "udp://HOST:PORT"; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_udp_uri(uri));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        config::TableReader* table = setting.table;
        auto o = std::make_shared<UdpKindOptions>();
        if (table != nullptr) {
            double rcvbuf = 0.0;
            auto max_length = static_cast<double>(o->udp.decoder.sentence.max_sentence_length);
            if (common::SetupResult<> read =
                    table->flag("require_checksum", o->udp.require_checksum)
                        .number("receive_buffer_bytes", rcvbuf, 0.0, 1073741824.0)
                        .number("max_sentence_length", max_length, 82.0, 1024.0)
                        .status();
                !read) {
                return std::move(read).error();
            }
            o->udp.receive_buffer_bytes = static_cast<int>(rcvbuf);
            o->udp.decoder.sentence.max_sentence_length = static_cast<std::size_t>(max_length);
        }
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        UdpSourceOptions o = dynamic_cast<const UdpKindOptions&>(options).udp;
        o.uri = uri;
        return std::make_unique<UdpSource>(std::move(o), std::move(context.executor),
                                           std::move(context.sink), std::move(context.clock));
    }
};

}  // namespace

const SourceKind& udp_source_kind() {
    static const UdpKind kind;
    return kind;
}

UdpSource::UdpSource(UdpSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
                     Clock clock)
    : SourceBase(options.uri, std::move(sink), std::move(clock)),
      options_(std::move(options)),
      socket_(executor),
      decoder_([&] {
          codec::DecoderOptions d = options_.decoder;
          d.sentence.require_checksum = options_.require_checksum;
          return d;
      }()) {}

UdpSource::~UdpSource() {
    stop();
}

std::error_code UdpSource::open_feed() {
    const auto ep = parse_udp_uri(uri());
    if (!ep) return std::make_error_code(std::errc::invalid_argument);
    std::error_code ec;
    const asio::ip::address address = asio::ip::make_address(ep->host, ec);
    if (ec) return ec;
    const bool multicast = address.is_multicast();
    // A multicast group is received on the wildcard address of its family.
    const asio::ip::udp::endpoint local{
        multicast ? (address.is_v4() ? asio::ip::address{asio::ip::address_v4::any()}
                                     : asio::ip::address{asio::ip::address_v6::any()})
                  : address,
        ep->port};
    socket_.open(local.protocol(), ec);
    if (ec) return ec;
    if (multicast) {
        socket_.set_option(asio::ip::udp::socket::reuse_address(true), ec);
        if (ec) return ec;
    }
    if (options_.receive_buffer_bytes > 0) {
        // SO_RCVBUFFORCE passes net.core.rmem_max where the process may (CAP_NET_ADMIN, as a
        // daemon started by root); elsewhere SO_RCVBUF, which the kernel caps there.
        const int bytes = options_.receive_buffer_bytes;
        if (::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RCVBUFFORCE, &bytes,
                         sizeof bytes) != 0) {
            socket_.set_option(asio::socket_base::receive_buffer_size(bytes), ec);
            if (ec) return ec;
        }
    }
    // Linux: every datagram then carries the count of those the kernel dropped on this
    // socket for want of buffer space (socket(7), SO_RXQ_OVFL). Not fatal where missing.
    const int on = 1;
    (void)::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    socket_.bind(local, ec);
    if (ec) return ec;
    socket_.non_blocking(true, ec);
    if (ec) return ec;
    if (multicast) {
        socket_.set_option(asio::ip::multicast::join_group(address), ec);
        if (ec) return ec;
    }
    bound_uri_ = find_bound_uri();
    set_live();
    receive();
    return {};
}

void UdpSource::stop() noexcept {
    std::error_code ignored;
    socket_.close(ignored);
    set_state(SourceState::stopped);
}

std::string UdpSource::bound_uri() const {
    return bound_uri_.empty() ? uri() : bound_uri_;
}

std::string UdpSource::find_bound_uri() const {
    std::error_code ec;
    const auto ep = socket_.local_endpoint(ec);
    if (ec) return uri();
    // A group is received on the wildcard address; the group is what identifies the source.
    asio::ip::address a = ep.address();
    if (const auto configured = parse_udp_uri(uri())) {
        std::error_code bad;
        const auto group = asio::ip::make_address(configured->host, bad);
        if (!bad && group.is_multicast()) a = group;
    }
    std::string out = "udp://";
    out += common::host_port(a.to_string(), ep.port());
    return out;
}

void UdpSource::receive() {
    // Readiness, then recvmsg() by hand: asio's receive_from has no way to hand back the
    // ancillary data that carries the kernel's drop count.
    socket_.async_wait(asio::ip::udp::socket::wait_read, [this](const std::error_code& ec) {
        if (ec == asio::error::operation_aborted || !socket_.is_open()) return;
        if (ec) {
            counters().add_receive_error();
        } else {
            try {
                drain();
            } catch (const std::exception&) {
                // Allocation failure while decoding: that datagram is lost, the source goes on.
                counters().add_receive_error();
            }
        }
        if (socket_.is_open()) receive();
    });
}

void UdpSource::drain() {
    // Everything queued now, a bounded number at a time so that a flood cannot starve what
    // else shares this thread (the daemon gives each source a thread of its own; a test may
    // run one beside its own work).
    constexpr int max_per_wakeup = 256;
    for (int i = 0; i < max_per_wakeup; ++i) {
        iovec iov{buffer_.data(), buffer_.size()};
        alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
        msghdr msg{};
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof control;
        const ssize_t n = ::recvmsg(socket_.native_handle(), &msg, MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) return;
            if (errno == EINTR) continue;
            counters().add_receive_error();  // ICMP errors and the like: the socket stays usable
            return;
        }
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                std::uint32_t dropped = 0;
                std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
                // A running count since the option was set; unsigned difference survives wrap.
                counters().add_kernel_drops(
                    static_cast<std::uint32_t>(dropped - kernel_drops_seen_));
                kernel_drops_seen_ = dropped;
            }
        }
        handle(static_cast<std::size_t>(n));
    }
}

void UdpSource::handle(std::size_t bytes) {
    const double now = now_s();
    const std::string_view datagram{buffer_.data(), bytes};
    // Each line is counted once its outcome is (SourceCounters: `lines` publishes the rest).
    if (codec::is_ship_state_datagram(datagram)) {
        codec::decode_ship_state_datagram(datagram, [&](codec::Result<codec::Observation>&& r) {
            if (!r) {
                counters().add_reject(r.error());
            } else {
                hand_on(std::move(*r), now);
            }
            counters().add_line();
        });
    } else {
        decoder_.decode_datagram(datagram, now,
                                 [&](codec::Result<std::optional<codec::Observation>>&& r) {
                                     if (!r) {
                                         counters().add_reject(r.error());
                                     } else if (!r->has_value()) {  // an AIS fragment waiting
                                         counters().add_fragment();
                                     } else {
                                         hand_on(std::move(**r), now);
                                     }
                                     counters().add_line();
                                 });
        counters().set_ais(decoder_.ais_stats());
    }
    counters().add_datagram(bytes);
}

}  // namespace wake::ingest
