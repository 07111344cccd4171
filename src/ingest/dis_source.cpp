// DIS source; see dis_source.hpp.
#include "ingest/dis_source.hpp"

#include <charconv>
#include <chrono>
#include <span>
#include <utility>

#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

namespace dis = codec::dis;

common::SetupResult<DisSourceOptions> parse_dis_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    if (uri::scheme_of(text) != "dis" || text.substr(3, 3) != "://") {
        return fail("expected dis://HOST[:PORT][?exercise=N]");
    }
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    DisSourceOptions o;
    if (!u.port_text.empty()) {
        if (auto port = uri::check_port(u, 0); !port) return std::move(port).error();
        o.port = *u.port;
    }
    common::SetupResult<std::string> host = datagram_host(u);
    if (!host) return std::move(host).error();
    o.host = std::move(host).value();
    for (const auto& [key, value] : u.query) {
        if (key != "exercise") {
            return fail("unknown query key " + uri::quoted(key) + " (exercise)");
        }
        unsigned n = 0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
        if (ec != std::errc{} || end != value.data() + value.size() || n > 255) {
            return fail("exercise: an exercise id 0..255, not " + uri::quoted(value));
        }
        o.exercise = static_cast<std::uint8_t>(n);
    }
    o.uri = std::string{text};
    return o;
}

namespace {

/// `[dis.entity_type."PATTERN"]`: length_m, beam_m, ship_type, label.
common::SetupResult<std::vector<dis::EntityClass>> load_entity_classes(const toml::table& doc,
                                                                       const std::string& file) {
    std::vector<dis::EntityClass> out;
    const toml::table* section = doc["dis"].as_table();
    if (section == nullptr) {
        if (doc.contains("dis")) return common::SetupError{file + ": dis: a table"};
        return out;
    }
    config::TableReader r{*section, file, "dis"};
    r.table("entity_type", [&](const toml::table& types, const std::string& path) {
        config::TableReader t{types, file, path};
        for (const auto& [key, node] : types) {
            const std::string pattern{key.str()};
            const auto parsed = dis::parse_entity_pattern(pattern);
            if (!parsed) {
                return common::SetupResult<>{
                    t.fail(pattern,
                           "not an entity type pattern (KIND.DOMAIN.COUNTRY.CATEGORY."
                           "SUBCATEGORY.SPECIFIC.EXTRA, numbers or *, trailing ones optional)")};
            }
            const toml::table* entry = node.as_table();
            if (entry == nullptr) {
                return common::SetupResult<>{t.fail(pattern, "a table (length_m, beam_m, …)")};
            }
            dis::EntityClass c;
            c.pattern = *parsed;
            c.label = pattern;
            std::uint32_t ship_type = 0;
            config::TableReader e{*entry, file, path + ".\"" + pattern + "\""};
            if (common::SetupResult<> read = e.number("length_m", c.length_m, 1.0, 500.0)
                                                 .number("beam_m", c.beam_m, 0.5, 100.0)
                                                 .count("ship_type", ship_type, 0, 99)
                                                 .text("label", c.label)
                                                 .finish();
                !read) {
                return read;
            }
            if (c.length_m <= 0.0 || c.beam_m <= 0.0) {
                return common::SetupResult<>{t.fail(pattern, "needs length_m and beam_m")};
            }
            c.ais_ship_type = ship_type;
            t.known(pattern);
            out.push_back(std::move(c));
        }
        return t.finish();
    });
    if (common::SetupResult<> done = r.finish(); !done) return std::move(done).error();
    return out;
}

struct DisKindOptions final : SourceOptions {
    DisSourceOptions dis;
};

class DisKind final : public SourceKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "dis"; }
    [[nodiscard]] std::string_view form() const noexcept override {
        return "dis://HOST[:PORT][?exercise=N]";
    }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_dis_uri(uri));
    }
    [[nodiscard]] std::span<const std::string_view> sections() const noexcept override {
        static constexpr std::string_view keys[] = {"dis"};
        return keys;
    }
    [[nodiscard]] common::SetupResult<> check_sections(
        const ConfigDocument& config) const override {
        if (!config.document) return {};
        return common::checked(load_entity_classes(*config.document, config.file));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        auto o = std::make_shared<DisKindOptions>();
        common::SetupResult<DisSourceOptions> parsed = parse_dis_uri(setting.uri);
        if (!parsed) return std::move(parsed).error();
        o->dis = std::move(parsed).value();
        DisSourceOptions& d = o->dis;
        if (config::TableReader* t = setting.table; t != nullptr) {
            double rcvbuf = 0.0;
            double interval_ms = d.dead_reckon_interval_s * 1e3;
            std::uint32_t max_entities = static_cast<std::uint32_t>(d.max_entities);
            if (common::SetupResult<> read =
                    t->number("receive_buffer_bytes", rcvbuf, 0.0, 1073741824.0)
                        .number("timeout_s", d.timeout_s, 1.0, 3600.0)
                        .number("dead_reckon_interval_ms", interval_ms, 10.0, 10000.0)
                        .count("max_entities", max_entities, 1, 1000000)
                        .status();
                !read) {
                return std::move(read).error();
            }
            d.receive_buffer_bytes = static_cast<int>(rcvbuf);
            d.dead_reckon_interval_s = interval_ms / 1e3;
            d.max_entities = max_entities;
        }
        if (setting.config != nullptr && setting.config->document) {
            auto classes = load_entity_classes(*setting.config->document, setting.config->file);
            if (!classes) return std::move(classes).error();
            d.entity_classes = std::move(classes).value();
        }
        const auto defaults = dis::default_entity_classes();
        d.entity_classes.insert(d.entity_classes.end(), defaults.begin(), defaults.end());
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        DisSourceOptions o = dynamic_cast<const DisKindOptions&>(options).dis;
        o.uri = uri;
        return std::make_unique<DisSource>(std::move(o), std::move(context.executor),
                                           std::move(context.sink), std::move(context.clock));
    }
};

}  // namespace

const SourceKind& dis_source_kind() {
    static const DisKind kind;
    return kind;
}

DisSource::DisSource(DisSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
                     Clock clock)
    : SourceBase(options.uri, std::move(sink), std::move(clock)),
      options_(std::move(options)),
      receiver_(executor, counters(), [this](std::string_view datagram) { handle(datagram); }),
      timer_(executor) {}

DisSource::~DisSource() {
    stop();
}

common::SetupResult<> DisSource::start() {
    const std::error_code ec =
        receiver_.open({.host = options_.host,
                        .port = options_.port,
                        .receive_buffer_bytes = options_.receive_buffer_bytes,
                        .share_port = true});
    if (ec) return common::opened(ec);
    std::string bound = receiver_.bound_host_port(options_.host);
    if (!bound.empty()) {
        bound_uri_ = "dis://" + bound;
        if (options_.exercise) bound_uri_ += "?exercise=" + std::to_string(*options_.exercise);
    }
    running_ = true;
    set_live();
    schedule();
    return {};
}

void DisSource::stop() noexcept {
    running_ = false;
    receiver_.close();
    timer_.cancel();
    set_state(SourceState::stopped);
}

std::string DisSource::bound_uri() const {
    return bound_uri_.empty() ? uri() : bound_uri_;
}

const dis::EntityClass* DisSource::class_of(const dis::EntityType& type) const {
    return dis::match_entity_class(options_.entity_classes, type);
}

codec::Observation DisSource::observation_of(const dis::EntityState& s, const dis::EntityClass* c) {
    codec::Observation obs = dis::observation_of(s);
    if (c != nullptr) {
        // The PDU's location is the entity's origin, which DIS puts at its centre (IEEE
        // 1278.1-2012 §6.2.79, "entity coordinate system").
        obs.to_bow_m = obs.to_stern_m = c->length_m / 2.0;
        obs.to_port_m = obs.to_starboard_m = c->beam_m / 2.0;
        if (c->ais_ship_type != 0) obs.ship_type = c->ais_ship_type;
    }
    return obs;
}

codec::Observation DisSource::removal(const dis::EntityId& id) {
    codec::Observation gone;
    gone.vessel_key = dis::vessel_key(id);
    gone.talker = "DIS";
    gone.sentence = "ESPDU";
    gone.removed = true;
    return gone;
}

void DisSource::handle(std::string_view datagram) {
    const double now = now_s();
    const std::span<const std::uint8_t> bytes{
        reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()};
    // Each PDU is one line (DIS 7 bundles several into a datagram).
    dis::decode_all(bytes, [&](codec::Result<dis::Pdu>&& pdu) {
        if (!pdu) {
            counters().add_reject(pdu.error());
        } else {
            const dis::PduHeader& header =
                std::visit([](const auto& p) -> const dis::PduHeader& { return p.header; }, *pdu);
            if (options_.exercise && header.exercise != *options_.exercise) {
                counters().add_reject(codec::Error::other_exercise);
            } else if (auto* state = std::get_if<dis::EntityState>(&*pdu)) {
                entity_state(std::move(*state), now);
            } else {
                remove_entity(std::get<dis::RemoveEntity>(*pdu), now);
            }
        }
        counters().add_line();
    });
    counters().add_datagram(datagram.size());
}

void DisSource::entity_state(dis::EntityState&& pdu, double now) {
    if (!dis::is_surface_platform(pdu.type)) {
        counters().add_reject(codec::Error::not_surface);
        return;
    }
    if (dis::deactivated(pdu)) {
        entities_.erase(pdu.id);
        hand_on(removal(pdu.id), now);
        return;
    }
    // The table is searched once per entity and type, not for every PDU and reckoning.
    const auto it = entities_.find(pdu.id);
    const dis::EntityClass* c = it != entities_.end() && it->second.state.type == pdu.type
                                    ? it->second.entity_class
                                    : class_of(pdu.type);
    codec::Observation obs = observation_of(pdu, c);
    if (it != entities_.end()) {
        it->second = {std::move(pdu), now, c};
    } else if (entities_.size() < options_.max_entities) {
        const dis::EntityId id = pdu.id;
        entities_.emplace(id, Entity{std::move(pdu), now, c});
    }
    hand_on(std::move(obs), now);
}

void DisSource::remove_entity(const dis::RemoveEntity& pdu, double now) {
    // IEEE 1278.1-2012 §5.6.5.3: the receiving entity is the one to remove; 0xFFFF in a field
    // of its id stands for all (ALL_SITES, ALL_APPLIC, ALL_ENTITIES, §6.1.6).
    const dis::EntityId& r = pdu.receiving;
    const auto matches = [&](const dis::EntityId& id) {
        return (r.site == dis::all_entities || r.site == id.site) &&
               (r.application == dis::all_entities || r.application == id.application) &&
               (r.entity == dis::all_entities || r.entity == id.entity);
    };
    bool counted = false;
    for (auto it = entities_.begin(); it != entities_.end();) {
        if (!matches(it->first)) {
            ++it;
            continue;
        }
        // The PDU is one line and one observation; its further removals are the source's own.
        if (!counted) {
            hand_on(removal(it->first), now);
            counted = true;
        } else {
            hand_on_uncounted(removal(it->first), now);
        }
        it = entities_.erase(it);
    }
    // One not being reckoned (past max_entities, or already timed out) may still be tracked.
    if (!counted) hand_on(removal(r), now);
}

void DisSource::schedule() {
    timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options_.dead_reckon_interval_s)));
    timer_.async_wait([this](const std::error_code& ec) {
        if (ec || !running_) return;
        reckon();
        schedule();
    });
}

void DisSource::reckon() {
    const double now = now_s();
    for (auto it = entities_.begin(); it != entities_.end();) {
        const double age = now - it->second.arrived_s;
        if (age > options_.timeout_s) {
            hand_on_uncounted(removal(it->first), now);
            it = entities_.erase(it);
            continue;
        }
        if (age > 0.0) {
            hand_on_uncounted(
                observation_of(dis::extrapolate(it->second.state, age), it->second.entity_class),
                now);
        }
        ++it;
    }
}

}  // namespace wake::ingest
