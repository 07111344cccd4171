// SocketCAN source; see can_source.hpp.
#include "ingest/can_source.hpp"

#include <algorithm>
#include <chrono>
#include <exception>

#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

common::SetupResult<std::string> parse_can_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    if (u.scheme != "can" || !u.has_authority) return fail("expected can://IFNAME");
    if (u.has_port || u.bracketed) return fail("expected can://IFNAME (an interface, no port)");
    if (!u.query.empty()) return fail("unexpected query after the interface");
    if (!can::valid_interface_name(u.host)) {
        return fail("interface " + uri::quoted(u.host) +
                    " is not a network interface name (1 to 15 characters, no '/' or ':')");
    }
    return u.host;
}

namespace {

struct CanKindOptions final : SourceOptions {
    CanSourceOptions can;
};

class CanKind final : public SourceKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "can"; }
    [[nodiscard]] std::string_view form() const noexcept override { return "can://IFNAME"; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_can_uri(uri));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        config::TableReader* table = setting.table;
        auto o = std::make_shared<CanKindOptions>();
        if (table != nullptr) {
            double rcvbuf = 0.0;
            if (common::SetupResult<> read =
                    table->flag("own_key_by_address", o->can.own_key_by_address)
                        .flag("kernel_filter", o->can.kernel_filter)
                        .number("receive_buffer_bytes", rcvbuf, 0.0, 1073741824.0)
                        .status();
                !read) {
                return std::move(read).error();
            }
            o->can.receive_buffer_bytes = static_cast<int>(rcvbuf);
        }
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        CanSourceOptions o = dynamic_cast<const CanKindOptions&>(options).can;
        o.uri = uri;
        return std::make_unique<CanSource>(std::move(o), std::move(context.executor),
                                           std::move(context.sink), std::move(context.clock));
    }
};

double realtime_now_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace

const SourceKind& can_source_kind() {
    static const CanKind kind;
    return kind;
}

CanSource::CanSource(CanSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
                     Clock clock)
    : SourceBase(options.uri, std::move(sink), std::move(clock)),
      options_(std::move(options)),
      interface_(parse_can_uri(uri()).value_or(std::string{})),
      descriptor_(executor),
      timer_(executor) {}

CanSource::~CanSource() {
    stop();
}

std::error_code CanSource::open_feed() {
    if (interface_.empty()) return std::make_error_code(std::errc::invalid_argument);
    if (!can::kernel_has_can())
        return std::make_error_code(std::errc::address_family_not_supported);
    stopping_ = false;
    backoff_s_ = options_.reconnect_first_s;
    if (!try_open()) retry_later();
    return {};
}

void CanSource::stop() noexcept {
    stopping_ = true;
    timer_.cancel();
    close_socket();
    set_state(SourceState::stopped);
}

void CanSource::close_socket() noexcept {
    if (descriptor_.is_open()) {
        std::error_code ignored;
        descriptor_.cancel(ignored);
        (void)descriptor_.release();  // the socket owns the descriptor
    }
    socket_.close();
}

bool CanSource::try_open() {
    bool up = false;
    if (const std::error_code ec = can::interface_up(interface_, up); ec) {
        set_state(SourceState::reconnecting, ec == std::errc::no_such_device
                                                 ? "no interface " + interface_
                                                 : interface_ + ": " + ec.message());
        return false;
    }
    if (!up) {
        set_state(SourceState::reconnecting, "interface " + interface_ + " is down");
        return false;
    }
    can::SocketOptions o;
    if (options_.kernel_filter) o.filters = can::n2k_filters(codec::n2k::decoded_pgns());
    o.receive_buffer_bytes = options_.receive_buffer_bytes;
    if (const std::error_code ec = socket_.open(interface_, o); ec) {
        set_state(SourceState::reconnecting, "cannot open " + interface_ + ": " + ec.message());
        return false;
    }
    std::error_code ec;
    descriptor_.assign(socket_.native_handle(), ec);
    if (ec) {
        socket_.close();
        set_state(SourceState::reconnecting, "cannot watch " + interface_ + ": " + ec.message());
        return false;
    }
    backoff_s_ = options_.reconnect_first_s;
    set_live();
    wait();
    return true;
}

void CanSource::retry_later() {
    if (stopping_) return;
    timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(backoff_s_)));
    backoff_s_ = std::min(backoff_s_ * 2.0, options_.reconnect_max_s);
    timer_.async_wait([this](const std::error_code& ec) {
        if (ec || stopping_) return;
        if (!try_open()) retry_later();
    });
}

void CanSource::lost(std::string reason) {
    close_socket();
    set_state(SourceState::reconnecting, std::move(reason));
    retry_later();
}

void CanSource::wait() {
    descriptor_.async_wait(
        asio::posix::stream_descriptor::wait_read, [this](const std::error_code& ec) {
            if (ec == asio::error::operation_aborted || stopping_ || !socket_.is_open()) {
                return;
            }
            if (ec) {
                counters().add_receive_error();
                lost(interface_ + ": " + ec.message());
                return;
            }
            drain();
        });
}

void CanSource::drain() {
    // What is queued, a bounded number at a time so that a busy bus cannot starve what else
    // shares this thread.
    constexpr int max_per_wakeup = 256;
    can::Received r;
    for (int i = 0; i < max_per_wakeup; ++i) {
        const std::error_code ec = socket_.receive(r);
        if (ec == std::errc::resource_unavailable_try_again) break;
        if (ec == std::errc::network_down) {
            counters().add_receive_error();
            lost("interface " + interface_ + " is down");
            return;
        }
        if (ec == std::errc::no_such_device) {
            counters().add_receive_error();
            lost("no interface " + interface_);
            return;
        }
        if (ec) {
            counters().add_receive_error();  // a frame of a size the kernel should not give
            continue;
        }
        if (r.dropped != 0) counters().add_kernel_drops(r.dropped);
        try {
            handle(r);
        } catch (const std::exception&) {
            counters().add_receive_error();  // allocation failure: that frame is lost
        }
    }
    wait();
}

void CanSource::handle(const can::Received& r) {
    const double now = now_s();
    const double real = realtime_now_s();
    const double stamp = r.kernel_time_s > 0.0 ? r.kernel_time_s : real;
    // How long it waited in the socket's queue, as the kernel's stamp tells (a clock step
    // between the two readings is taken as no wait).
    const double waited = std::clamp(real - stamp, 0.0, 1.0);
    auto result = decoder_.decode_frame(r.frame, stamp);
    counters().set_fast_packets(decoder_.fast_packet_stats());
    counters().add_datagram(r.frame.length);
    if (!result) {
        counters().add_reject(result.error());
    } else if (!*result) {
        counters().add_fast_packet_frame();  // a fast packet waiting for more frames
    } else {
        codec::Observation& obs = **result;
        if (options_.own_key_by_address) key_own_ship_by_address(obs);
        hand_on(std::move(obs), now - waited);
    }
    counters().add_line();
}

}  // namespace wake::ingest
