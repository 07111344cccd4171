// Modbus polling source; see modbus_source.hpp.
#include "ingest/modbus_source.hpp"

#include <asio/post.hpp>

#include <algorithm>
#include <charconv>
#include <exception>

#include "config/modbus_map.hpp"
#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

namespace {

/// `text` as an integer in [lo, hi], or nothing.
std::optional<long> integer_in(std::string_view text, long lo, long hi) {
    long v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || end != text.data() + text.size() || v < lo || v > hi) {
        return std::nullopt;
    }
    return v;
}

}  // namespace

common::SetupResult<ModbusUri> parse_modbus_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    ModbusUri out;
    modbus::Endpoint& e = out.endpoint;
    if (u.scheme == "modbus-tcp") {
        if (!u.has_authority) return fail("expected modbus-tcp://HOST[:PORT]?…");
        e.host = u.host;
        if (u.has_port) {
            if (auto port = uri::check_port(u, 1); !port) return std::move(port).error();
            e.port = u.port_text;
        }
    } else if (u.scheme == "modbus-rtu") {
        if (u.has_authority || u.path.empty()) {
            return fail("expected modbus-rtu:DEVICE?… (a serial device such as /dev/ttyUSB0)");
        }
        e.rtu = true;
        e.device = u.path;
    } else {
        return fail("expected modbus-tcp://HOST[:PORT] or modbus-rtu:DEVICE");
    }
    for (const auto& [key, value] : u.query) {
        const auto bad = [&, &k = key, &v = value](const char* what) {
            return fail("query " + k + "=" + uri::quoted(v) + ": expected " + what);
        };
        if (key == "unit") {
            // A serial line's addresses are 1..247 (0 is broadcast, which nobody answers);
            // over TCP the unit id is the gateway's to route by.
            const auto v = e.rtu ? integer_in(value, 1, 247) : integer_in(value, 0, 255);
            if (!v) return bad(e.rtu ? "a unit id 1..247" : "a unit id 0..255");
            e.unit = static_cast<int>(*v);
        } else if (key == "map") {
            if (value.empty()) return bad("a map name");
            out.map = value;
        } else if (key == "interval_ms") {
            const auto v = integer_in(value, 10, 60000);
            if (!v) return bad("milliseconds 10..60000");
            out.interval_s = static_cast<double>(*v) / 1e3;
        } else if (e.rtu && key == "baud") {
            const auto v = integer_in(value, 300, 4000000);
            if (!v) return bad("a baud rate 300..4000000");
            e.baud = static_cast<int>(*v);
        } else if (e.rtu && key == "parity") {
            if (value != "N" && value != "E" && value != "O") return bad("N, E or O");
            e.parity = value[0];
        } else if (e.rtu && key == "data") {
            const auto v = integer_in(value, 5, 8);
            if (!v) return bad("data bits 5..8");
            e.data_bits = static_cast<int>(*v);
        } else if (e.rtu && key == "stop") {
            const auto v = integer_in(value, 1, 2);
            if (!v) return bad("stop bits 1 or 2");
            e.stop_bits = static_cast<int>(*v);
        } else {
            return fail("unknown query key " + uri::quoted(key) +
                        (e.rtu ? " (unit, map, interval_ms, baud, parity, data, stop)"
                               : " (unit, map, interval_ms)"));
        }
    }
    return out;
}

namespace {

struct ModbusKindOptions final : SourceOptions {
    ModbusSourceOptions modbus;
};

class ModbusKind final : public SourceKind {
public:
    explicit ModbusKind(bool rtu) : rtu_(rtu) {}
    [[nodiscard]] std::string_view scheme() const noexcept override {
        return rtu_ ? "modbus-rtu" : "modbus-tcp";
    }
    [[nodiscard]] std::string_view form() const noexcept override {
        return rtu_ ? "modbus-rtu:DEVICE[?baud=B&parity=N|E|O&unit=ID&map=NAME&interval_ms=MS]"
                    : "modbus-tcp://HOST[:PORT][?unit=ID&map=NAME&interval_ms=MS]";
    }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_modbus_uri(uri));
    }
    [[nodiscard]] std::span<const std::string_view> sections() const noexcept override {
        // Both kinds share the maps; one of them owns the section.
        static constexpr std::string_view keys[] = {"modbus"};
        return rtu_ ? std::span<const std::string_view>{} : std::span{keys};
    }
    [[nodiscard]] common::SetupResult<> check_sections(
        const ConfigDocument& config) const override {
        if (rtu_ || !config.document) return {};
        return common::checked(config::load_modbus_maps(*config.document, config.file));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        using Maps = std::vector<codec::modbus::Map>;
        auto o = std::make_shared<ModbusKindOptions>();
        ModbusSourceOptions& m = o->modbus;
        common::SetupResult<ModbusUri> target = parse_modbus_uri(setting.uri);
        if (!target) return std::move(target).error();
        m.target = std::move(target).value();
        const common::SetupResult<Maps> maps =
            setting.config != nullptr && setting.config->document
                ? config::load_modbus_maps(*setting.config->document, setting.config->file)
                : common::SetupResult<Maps>{config::builtin_modbus_maps()};
        if (!maps) return maps.error();
        const codec::modbus::Map* map = config::find_modbus_map(*maps, m.target.map);
        if (map == nullptr) {
            std::string names;
            for (const auto& x : *maps) names += (names.empty() ? "" : ", ") + x.name;
            return common::SetupError{"no register map \"" + m.target.map + "\" (maps: " + names +
                                      "; write it as [modbus.map." + m.target.map + "])"};
        }
        m.map = std::make_shared<const codec::modbus::Map>(*map);
        if (common::SetupResult<> table = read_table(setting.table, m); !table) {
            return std::move(table).error();
        }
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        ModbusSourceOptions o = dynamic_cast<const ModbusKindOptions&>(options).modbus;
        o.uri = uri;
        return std::make_unique<ModbusSource>(std::move(o), std::move(context.executor),
                                              std::move(context.sink), std::move(context.clock));
    }

private:
    /// The keys of `[source."URI"]` a Modbus source has, where it has a table.
    static common::SetupResult<> read_table(config::TableReader* t, ModbusSourceOptions& m) {
        if (t == nullptr) return {};
        double timeout_ms = m.response_timeout_s * 1e3;
        double first_ms = m.reconnect_first_s * 1e3;
        double max_ms = m.reconnect_max_s * 1e3;
        std::uint32_t retries = static_cast<std::uint32_t>(m.retries);
        if (common::SetupResult<> read = t->number("response_timeout_ms", timeout_ms, 10.0, 60000.0)
                                             .count("retries", retries, 0, 10)
                                             .number("reconnect_first_ms", first_ms, 10.0, 600000.0)
                                             .number("reconnect_max_ms", max_ms, 10.0, 3600000.0)
                                             .status();
            !read) {
            return read;
        }
        if (max_ms < first_ms) {
            return t->fail(
                "reconnect_max_ms",
                "below reconnect_first_ms (" + std::to_string(static_cast<long>(first_ms)) + ")");
        }
        m.response_timeout_s = timeout_ms / 1e3;
        m.retries = static_cast<int>(retries);
        m.reconnect_first_s = first_ms / 1e3;
        m.reconnect_max_s = max_ms / 1e3;
        return {};
    }

    bool rtu_;
};

std::uint64_t seed_of(std::uint64_t given) {
    if (given != 0) return given;
    std::random_device rd;
    return (std::uint64_t{rd()} << 32U) | rd();
}

}  // namespace

const SourceKind& modbus_tcp_source_kind() {
    static const ModbusKind kind{false};
    return kind;
}

const SourceKind& modbus_rtu_source_kind() {
    static const ModbusKind kind{true};
    return kind;
}

ModbusSource::ModbusSource(ModbusSourceOptions options, asio::any_io_executor executor,
                           ObservationSink sink, Clock clock)
    : SourceBase(options.uri, std::move(sink), std::move(clock)),
      options_(std::move(options)),
      timer_(executor),
      backoff_(options_.reconnect_first_s, options_.reconnect_max_s, seed_of(options_.seed)) {
    if (options_.map) reads_ = codec::modbus::plan_reads(options_.map->needed());
}

ModbusStats ModbusCounters::snapshot() const noexcept {
    ModbusStats m;
    const auto get = [&](Event e) {
        return events_[static_cast<std::size_t>(e)].load(std::memory_order_relaxed);
    };
    m.polls = get(Event::poll);
    m.requests = get(Event::request);
    m.timeouts = get(Event::timeout);
    m.crc_errors = get(Event::crc_error);
    m.link_errors = get(Event::link_error);
    m.responses = responses_.load(std::memory_order_relaxed);
    m.response_ns_sum = response_ns_.load(std::memory_order_relaxed);
    for (std::size_t r = 0; r < m.bad_responses.size(); ++r) {
        m.bad_responses[r] = bad_[r].load(std::memory_order_relaxed);
    }
    for (std::size_t c = 0; c < m.exceptions.size(); ++c) {
        m.exceptions[c] = exceptions_[c].load(std::memory_order_relaxed);
    }
    return m;
}

ModbusSource::~ModbusSource() {
    stop();
}

std::error_code ModbusSource::open_feed() {
    if (!options_.map || reads_.empty()) return std::make_error_code(std::errc::invalid_argument);
    stopping_.store(false, std::memory_order_release);
    client_.rearm();
    set_state(SourceState::reconnecting, "connecting to " + options_.target.endpoint.describe());
    asio::post(timer_.get_executor(), [this] { connect(); });
    return {};
}

void ModbusSource::interrupt() noexcept {
    stopping_.store(true, std::memory_order_release);
    client_.interrupt();
}

void ModbusSource::stop() noexcept {
    stopping_.store(true, std::memory_order_release);
    timer_.cancel();
    client_.close();
    set_state(SourceState::stopped);
}

void ModbusSource::schedule(std::chrono::steady_clock::time_point at,
                            void (ModbusSource::*step)()) {
    if (stopping_.load(std::memory_order_acquire)) return;
    timer_.expires_at(at);
    timer_.async_wait([this, step](const std::error_code& ec) {
        if (ec || stopping_.load(std::memory_order_acquire)) return;
        (this->*step)();
    });
}

void ModbusSource::connect() {
    if (stopping_.load(std::memory_order_acquire)) return;
    const modbus::Endpoint& e = options_.target.endpoint;
    if (!client_.connect(e, options_.response_timeout_s)) {
        if (stopping_.load(std::memory_order_acquire)) return;
        set_state(SourceState::reconnecting,
                  "cannot connect to " + e.describe() + ": " + client_.error());
        schedule(std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(backoff_.next())),
                 &ModbusSource::connect);
        return;
    }
    // Live only once a poll has been answered: a TCP gateway may accept and then say nothing.
    if (state() != SourceState::live) {
        set_state(SourceState::reconnecting,
                  "connected to " + e.describe() + ", waiting for the first poll's answers");
    }
    next_poll_ = std::chrono::steady_clock::now();
    poll();
}

bool ModbusSource::read_range(const codec::modbus::Range& range, std::string& why) {
    using E = ModbusCounters::Event;
    bool answered = false;  // the last attempt got an answer, if a wrong one
    for (int attempt = 0; attempt <= options_.retries; ++attempt) {
        if (stopping_.load(std::memory_order_acquire)) {
            why = "stopping";
            return false;
        }
        modbus_counters_.add(E::request);
        const auto sent = std::chrono::steady_clock::now();
        const modbus::Outcome outcome = client_.read(range, values_);
        answered = true;
        switch (outcome) {
            case modbus::Outcome::ok: {
                const auto rtt = std::chrono::steady_clock::now() - sent;
                modbus_counters_.add_response(static_cast<std::uint64_t>(
                    std::chrono::duration_cast<std::chrono::nanoseconds>(rtt).count()));
                counters().add_datagram(values_.size() * 2);
                image_.put(range, values_);
                return true;
            }
            case modbus::Outcome::exception:
                // The slave is there and says no: not retried, the range left out of this poll.
                modbus_counters_.add_exception(client_.exception_code());
                return true;
            case modbus::Outcome::timeout:
                modbus_counters_.add(E::timeout);
                answered = false;
                break;
            case modbus::Outcome::crc_error:
                modbus_counters_.add(E::crc_error);
                break;
            case modbus::Outcome::bad_response:
                // Never applied: another unit's or an earlier request's registers are not these.
                modbus_counters_.add_bad_response(client_.mismatch());
                if (!client_.connected()) {
                    // Its framing lost (the client closed the connection): connect afresh.
                    why = client_.error();
                    return false;
                }
                break;
            case modbus::Outcome::link_error:
                modbus_counters_.add(E::link_error);
                why = client_.error();
                return false;
        }
        // A late or damaged answer must not be read as the next one's.
        client_.flush();
        why = client_.error();
    }
    why = std::string{answered ? "no right answer to " : "no answer to "} +
          std::to_string(options_.retries + 1) + " requests (" + why + ")";
    return false;
}

void ModbusSource::poll() {
    if (stopping_.load(std::memory_order_acquire)) return;
    modbus_counters_.add(ModbusCounters::Event::poll);
    image_.clear();
    for (const codec::modbus::Range& range : reads_) {
        std::string why;
        if (!read_range(range, why)) {
            if (!stopping_.load(std::memory_order_acquire)) lost(std::move(why));
            return;
        }
    }
    if (state() != SourceState::live) {
        backoff_.reset();
        set_live();
    }
    decoded_.clear();
    codec::modbus::decode_map(*options_.map, image_, decoded_);
    const double now = now_s();
    for (codec::Observation& obs : decoded_) {
        try {
            hand_on(std::move(obs), now);
        } catch (const std::exception&) {
            counters().add_receive_error();  // allocation failure: that observation is lost
        }
        counters().add_line();
    }
    // A fixed rate: the next poll an interval after this one began, or at once if it ran over
    // (never a burst to catch up).
    next_poll_ =
        std::max(next_poll_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(options_.target.interval_s)),
                 std::chrono::steady_clock::now());
    schedule(next_poll_, &ModbusSource::poll);
}

void ModbusSource::lost(std::string reason) {
    client_.close();
    const modbus::Endpoint& e = options_.target.endpoint;
    // Its vessels are stale now: the tracker marks them so (link_lost), and they stop emitting
    // instead of running on dead reckoning until stale_after_s.
    for (const codec::modbus::VesselBlock& b : options_.map->vessels) {
        codec::Observation gone;
        gone.link_lost = true;
        gone.sentence = "MODBUS";
        if (!b.key.empty()) gone.vessel_key = b.key;
        try {
            hand_on_uncounted(std::move(gone), now_s());
        } catch (const std::exception&) {
            counters().add_receive_error();
        }
    }
    set_state(SourceState::reconnecting, e.describe() + ": " + reason);
    schedule(std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(backoff_.next())),
             &ModbusSource::connect);
}

}  // namespace wake::ingest
