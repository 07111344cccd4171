// UDP source; see udp_source.hpp.
#include "ingest/udp_source.hpp"

#include "codec/ship_state_datagram.hpp"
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
    common::SetupResult<std::string> host = datagram_host(u);
    if (!host) return std::move(host).error();
    return UdpEndpoint{std::move(host).value(), *u.port};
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
      receiver_(std::move(executor), counters(),
                [this](std::string_view datagram) { handle(datagram); }),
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
    if (const std::error_code ec =
            receiver_.open({.host = ep->host,
                            .port = ep->port,
                            .receive_buffer_bytes = options_.receive_buffer_bytes});
        ec) {
        return ec;
    }
    if (const std::string bound = receiver_.bound_host_port(ep->host); !bound.empty()) {
        bound_uri_ = "udp://" + bound;
    }
    set_live();
    return {};
}

void UdpSource::stop() noexcept {
    receiver_.close();
    set_state(SourceState::stopped);
}

std::string UdpSource::bound_uri() const {
    return bound_uri_.empty() ? uri() : bound_uri_;
}

void UdpSource::handle(std::string_view datagram) {
    const double now = now_s();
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
    counters().add_datagram(datagram.size());
}

}  // namespace wake::ingest
