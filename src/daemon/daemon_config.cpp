// waked's configuration; see daemon_config.hpp and config/waked.toml.
#include "daemon/daemon_config.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>

#include "config/loaders.hpp"
#include "config/toml_reader.hpp"
#include "ingest/source_kind.hpp"
#include "stream/tcp_output.hpp"

namespace wake::daemon {

namespace {

using config::config_error;

// Every problem returns at once, the first met wins (config_error.hpp): the order below is the
// order in which they are reported.
SetupResult<DaemonConfig> read_daemon_config(const std::string& file, toml::table parsed) {
    using config::TableReader;
    DaemonConfig c;
    c.file = file;
    c.document.document = std::make_shared<const toml::table>(std::move(parsed));
    c.document.file = file;
    const toml::table& doc = *c.document.document;
    TableReader top{doc, file, ""};
    // What the source kinds keep outside their sources' tables (the Modbus maps).
    for (const ingest::SourceKind* kind : ingest::source_kinds()) {
        for (const std::string_view key : kind->sections()) top.known(key);
        if (SetupResult<> sections = kind->check_sections(c.document); !sections) {
            return std::move(sections).error();
        }
    }
    std::string classes_file;
    double max_vessels = static_cast<double>(c.tracker.max_vessels);
    auto source_queue_limit = static_cast<std::uint32_t>(c.source_queue_limit);
    double seed = 1.0;
    auto particle_budget = static_cast<double>(c.particle_budget);
    double threads_number = 0.0;  // threads = N or "auto"
    double world_radius_km = c.tracker.world_radius_m / 1000.0;
    stream::StreamServerOptions& so = c.stream_options;
    auto stream_max_clients = static_cast<double>(so.max_clients);
    auto stream_max_unsubscribed = static_cast<double>(so.max_unsubscribed_clients);
    auto stream_max_per_address = static_cast<double>(so.max_clients_per_address);
    double stream_subscribe_timeout_s = static_cast<double>(so.subscribe_timeout.count()) / 1e3;
    double stream_write_stall_timeout_s = static_cast<double>(so.write_stall_timeout.count()) / 1e3;
    double stream_resubscribe_interval_s =
        static_cast<double>(so.resubscribe_interval.count()) / 1e3;
    auto stream_max_queued_bytes = static_cast<double>(so.max_queued_bytes);
    auto stream_send_buffer_bytes = static_cast<double>(so.send_buffer_bytes);
    auto metrics_max_connections = static_cast<double>(c.metrics_options.max_connections);
    double metrics_request_timeout_s =
        static_cast<double>(c.metrics_options.request_timeout.count()) / 1e3;
    bool sources_given = false;
    if (const toml::node* t = doc.get("threads"); t != nullptr && t->is_string()) {
        top.choice("threads", {"auto"}, [](std::size_t) {});
        c.threads = 0;  // "auto": one per hardware thread
    } else {
        top.number("threads", threads_number, 1.0, 64.0);
        if (top.has("threads")) c.threads = static_cast<unsigned>(threads_number);
    }
    top.choice("clock", {"wall", "log"}, [&](std::size_t i) { c.log_clock = i == 1; });
    double report_every_ticks = 0.0;
    top.number("report_every_ticks", report_every_ticks, 0.0, 1e12);
    c.report_every_ticks = static_cast<std::uint64_t>(report_every_ticks);
    double realtime_priority = 0.0;
    top.number("realtime_priority", realtime_priority, 0.0, 99.0);
    c.realtime_priority = static_cast<int>(realtime_priority);
    if (SetupResult<> done =
            top.number("tick_hz", c.tick_hz, 1.0, 1000.0)
                .number("seed", seed, 0.0, 4294967295.0)
                .number("particle_budget", particle_budget, 1024.0, 1e9)
                .number("births_budget_per_s", c.births_budget_per_s, 1000.0, 1e9)
                .text("stream", c.stream)
                .text("metrics", c.metrics)
                .number("log_interval_s", c.log_interval_s, 0.1, 3600.0)
                .number("max_vessels", max_vessels, 1.0, 100000.0)
                .count("source_queue_limit", source_queue_limit, 1, 1U << 20U)
                .number("field_hold_s", c.tracker.field_hold_s, 0.0, 3600.0)
                .number("world_radius_km", world_radius_km, 1.0, 20000.0)
                .number("stream_max_clients", stream_max_clients, 1.0, 10000.0)
                .number("stream_max_unsubscribed", stream_max_unsubscribed, 1.0, 10000.0)
                .number("stream_max_clients_per_address", stream_max_per_address, 1.0, 10000.0)
                .number("stream_subscribe_timeout_s", stream_subscribe_timeout_s, 0.1, 3600.0)
                .number("stream_write_stall_timeout_s", stream_write_stall_timeout_s, 0.1, 3600.0)
                .number("stream_resubscribe_interval_s", stream_resubscribe_interval_s, 0.0, 3600.0)
                .number("stream_max_queued_bytes", stream_max_queued_bytes, 0.0, 4294967296.0)
                .number("stream_send_buffer_bytes", stream_send_buffer_bytes, 0.0, 1073741824.0)
                .number("metrics_max_connections", metrics_max_connections, 1.0, 10000.0)
                .number("metrics_request_timeout_s", metrics_request_timeout_s, 0.1, 3600.0)
                .text("classes", classes_file)
                .table("origin",
                       [&](const toml::table& t, const std::string& path) {
                           model::Geodetic g;
                           TableReader r{t, file, path};
                           if (SetupResult<> read = r.number("lat", g.lat_deg, -89.0, 89.0)
                                                        .number("lon", g.lon_deg, -180.0, 180.0)
                                                        .finish();
                               !read) {
                               return read;
                           }
                           if (!r.has("lat") || !r.has("lon")) {
                               return SetupResult<>{r.fail("lat", "origin needs lat and lon")};
                           }
                           c.origin = g;
                           return SetupResult<>{};
                       })
                .known("sources")
                .known("source")
                .known("outputs")
                .known("output")
                .known("vessel")
                .known("class")
                .finish();
        !done) {
        return std::move(done).error();
    }
    c.seed = static_cast<std::uint64_t>(seed);
    c.particle_budget = static_cast<std::uint64_t>(particle_budget);
    c.tracker.max_vessels = static_cast<std::size_t>(max_vessels);
    c.source_queue_limit = source_queue_limit;
    c.tracker.world_radius_m = world_radius_km * 1000.0;
    const auto ms = [](double seconds) {
        return std::chrono::milliseconds{static_cast<std::int64_t>(seconds * 1e3)};
    };
    so.max_clients = static_cast<std::size_t>(stream_max_clients);
    so.max_unsubscribed_clients = static_cast<std::size_t>(stream_max_unsubscribed);
    so.max_clients_per_address = static_cast<std::size_t>(stream_max_per_address);
    so.subscribe_timeout = ms(stream_subscribe_timeout_s);
    so.write_stall_timeout = ms(stream_write_stall_timeout_s);
    so.resubscribe_interval = ms(stream_resubscribe_interval_s);
    so.max_queued_bytes = static_cast<std::size_t>(stream_max_queued_bytes);
    so.send_buffer_bytes = static_cast<int>(stream_send_buffer_bytes);
    c.metrics_options.max_connections = static_cast<std::size_t>(metrics_max_connections);
    c.metrics_options.request_timeout = ms(metrics_request_timeout_s);
    if (c.stream.rfind("tcp://", 0) != 0) return top.fail("stream", "expected tcp://HOST:PORT");
    if (!c.metrics.empty() && c.metrics.rfind("http://", 0) != 0) {
        return top.fail("metrics", "expected http://HOST:PORT or \"\"");
    }

    // sources = ["udp://…", …]
    if (const toml::node* n = doc.get("sources")) {
        const toml::array* a = n->as_array();
        if (a == nullptr) return top.fail("sources", "expected an array of URIs");
        c.sources.clear();
        sources_given = true;
        for (const toml::node& e : *a) {
            const auto uri = e.value_exact<std::string>();
            if (!uri) {
                return config_error(file, e.source().begin.line, "sources",
                                    "expected a string URI");
            }
            // No kind takes it, or what it refers to is not there (map=NAME).
            SetupResult<SourceConfig> s = default_source(*uri, &c.document);
            if (!s) {
                return config_error(file, e.source().begin.line, "sources",
                                    "\"" + *uri + "\": " + s.error().message);
            }
            c.sources.push_back(std::move(s).value());
        }
    }
    // outputs = ["URI", …]: outputs after the stream, of stream::output_kinds().
    if (const toml::node* n = doc.get("outputs")) {
        const toml::array* a = n->as_array();
        if (a == nullptr) return top.fail("outputs", "expected an array of URIs");
        for (const toml::node& e : *a) {
            const auto uri = e.value_exact<std::string>();
            const auto line = e.source().begin.line;
            if (!uri) return config_error(file, line, "outputs", "expected a string URI");
            SetupResult<const stream::OutputKind*> kind = stream::find_output_kind(*uri);
            if (!kind) {
                return config_error(file, line, "outputs",
                                    "\"" + *uri + "\": " + kind.error().message);
            }
            // One stream server: its families and the readiness line's stream= are the one.
            if (*kind == &stream::tcp_output_kind()) {
                return config_error(
                    file, line, "outputs",
                    "\"" + *uri + "\": the stream server is `stream`, not an output");
            }
            for (const OutputConfig& known : c.outputs) {
                if (known.uri == *uri) {
                    return config_error(file, line, "outputs", "\"" + *uri + "\": listed twice");
                }
            }
            SetupResult<std::shared_ptr<const stream::OutputOptions>> options =
                (*kind)->read_options(nullptr);
            if (!options) return std::move(options).error();
            c.outputs.push_back({*uri, *kind, std::move(options).value()});
        }
    }
    // [output."URI"]: an output's options, its kind's keys.
    top.table("output", [&](const toml::table& all, const std::string& path) -> SetupResult<> {
        for (const auto& [uri, node] : all) {
            const toml::table* t = node.as_table();
            const std::string p = path + ".\"" + std::string{uri.str()} + "\"";
            if (t == nullptr) {
                return config_error(file, node.source().begin.line, p, "expected a table");
            }
            const auto o = std::find_if(c.outputs.begin(), c.outputs.end(),
                                        [&](const OutputConfig& x) { return x.uri == uri.str(); });
            if (o == c.outputs.end()) {
                return config_error(file, node.source().begin.line, p, "not in outputs");
            }
            TableReader r{*t, file, p};
            SetupResult<std::shared_ptr<const stream::OutputOptions>> options =
                o->kind->read_options(&r);
            if (!options) return std::move(options).error();
            o->options = std::move(options).value();
            if (SetupResult<> done = r.finish(); !done) return done;
        }
        return {};
    });
    if (SetupResult<> outputs = top.status(); !outputs) return std::move(outputs).error();
    (void)sources_given;
    // [source."URI"]: options per source, the daemon's keys here and the rest its kind's. Class
    // names are checked once the classes are in.
    struct ClassRef {
        std::string name;
        TableReader reader;
    };
    std::vector<ClassRef> own_classes;
    top.table("source", [&](const toml::table& all, const std::string& path) -> SetupResult<> {
        for (const auto& [uri, node] : all) {
            const toml::table* t = node.as_table();
            const std::string p = path + ".\"" + std::string{uri.str()} + "\"";
            if (t == nullptr) {
                return config_error(file, node.source().begin.line, p, "expected a table");
            }
            SourceConfig* s = nullptr;
            for (auto& x : c.sources) {
                if (x.uri == uri.str()) s = &x;
            }
            if (s == nullptr) {
                return config_error(file, node.source().begin.line, p, "not in sources");
            }
            double prio = 0.0;
            TableReader r{*t, file, p};
            // The daemon's keys first: a problem in them is reported before any of the kind's.
            if (SetupResult<> read = r.number("priority", prio, -1000.0, 1000.0)
                                         .text("own_key", s->own_key)
                                         .text("own_class", s->own_class)
                                         .status();
                !read) {
                return read;
            }
            SetupResult<std::shared_ptr<const ingest::SourceOptions>> options =
                s->kind->read_options({s->uri, &r, &c.document});
            if (!options) return std::move(options).error();
            s->options = std::move(options).value();
            if (SetupResult<> done = r.finish(); !done) return done;
            s->priority = static_cast<int>(prio);
            if (s->own_key.empty()) return r.fail("own_key", "must not be empty");
            if (!s->own_class.empty()) own_classes.push_back({s->own_class, r});
        }
        return {};
    });
    if (SetupResult<> sources = top.status(); !sources) return std::move(sources).error();

    // Vessel classes: the built-ins, then `classes = "FILE"` (relative to this file), then any
    // [class.NAME] tables here.
    if (!classes_file.empty()) {
        const std::filesystem::path p = std::filesystem::path{file}.parent_path() / classes_file;
        SetupResult<std::vector<model::VesselClass>> classes =
            config::load_vessel_classes(p.string());
        if (!classes) return std::move(classes).error();
        c.classes = std::move(classes).value();
    }
    if (SetupResult<> classes = config::apply_vessel_classes(doc, file, c.classes); !classes) {
        return std::move(classes).error();
    }
    const auto known_class = [&](const std::string& name) {
        return std::any_of(c.classes.begin(), c.classes.end(),
                           [&](const model::VesselClass& vc) { return vc.name == name; });
    };
    for (ClassRef& ref : own_classes) {
        if (!known_class(ref.name)) {
            return ref.reader.fail("own_class", "unknown vessel class \"" + ref.name + "\"");
        }
    }

    // [[vessel]]: sizes and classes of vessels known by MMSI or name.
    if (const toml::node* n = doc.get("vessel")) {
        const toml::array* a = n->as_array();
        if (a == nullptr) return top.fail("vessel", "expected [[vessel]] tables");
        std::size_t i = 0;
        for (const toml::node& e : *a) {
            const toml::table* t = e.as_table();
            const std::string path = "vessel[" + std::to_string(i++) + "]";
            if (t == nullptr) {
                return config_error(file, e.source().begin.line, path, "expected a table");
            }
            track::KnownVessel k;
            TableReader r{*t, file, path};
            // An MMSI is nine digits (ITU-R M.585); 0 is what AIS sends for "none", never a
            // vessel's, so it is refused as a value rather than read as "no mmsi given".
            if (SetupResult<> read = r.text("key", k.key)
                                         .count("mmsi", k.mmsi, 1, 999999999)
                                         .text("name", k.name)
                                         .number("length_m", k.length_m, 1.0, 500.0)
                                         .number("beam_m", k.beam_m, 0.5, 100.0)
                                         .text("class", k.vessel_class)
                                         .finish();
                !read) {
                return std::move(read).error();
            }
            if (k.key.empty() && k.mmsi == 0 && k.name.empty()) {
                return r.fail("mmsi", "a vessel needs a key, an mmsi or a name");
            }
            if (!k.vessel_class.empty() && !known_class(k.vessel_class)) {
                return r.fail("class", "unknown vessel class \"" + k.vessel_class + "\"");
            }
            c.tracker.known.push_back(std::move(k));
        }
    }
    return c;
}

}  // namespace

SetupResult<DaemonConfig> load_daemon_config(const std::string& file) {
    SetupResult<toml::table> doc = config::parse_file(file);
    if (!doc) return std::move(doc).error();
    return read_daemon_config(file, std::move(doc).value());
}

SetupResult<SourceConfig> default_source(const std::string& uri,
                                         const ingest::ConfigDocument* config) {
    SourceConfig s;
    s.uri = uri;
    SetupResult<const ingest::SourceKind*> kind = ingest::find_source_kind(uri);
    if (!kind) return std::move(kind).error();
    s.kind = *kind;
    SetupResult<std::shared_ptr<const ingest::SourceOptions>> options =
        s.kind->read_options({s.uri, nullptr, config});
    if (!options) return std::move(options).error();
    s.options = std::move(options).value();
    return s;
}

SetupResult<> override_sources(DaemonConfig& config, const std::vector<std::string>& uris) {
    std::vector<SourceConfig> out;
    for (const std::string& uri : uris) {
        SetupResult<SourceConfig> s = default_source(uri, &config.document);
        if (!s) return SetupError{uri + ": " + s.error().message};
        for (const SourceConfig& known : config.sources) {
            if (known.uri == uri) *s = known;
        }
        out.push_back(std::move(s).value());
    }
    config.sources = std::move(out);
    return {};
}

namespace {

/// `uri` as an output of the command line: the file's entry where it lists it (with its
/// options), else its kind's defaults; the stream server is no output.
SetupResult<OutputConfig> command_line_output(const DaemonConfig& config, const std::string& uri) {
    SetupResult<const stream::OutputKind*> kind = stream::find_output_kind(uri);
    if (!kind) return SetupError{uri + ": " + kind.error().message};
    if (*kind == &stream::tcp_output_kind()) {
        return SetupError{uri + ": the stream server is --stream, not an output"};
    }
    const auto known = std::find_if(config.outputs.begin(), config.outputs.end(),
                                    [&](const OutputConfig& o) { return o.uri == uri; });
    if (known != config.outputs.end()) return *known;
    SetupResult<std::shared_ptr<const stream::OutputOptions>> options =
        (*kind)->read_options(nullptr);
    if (!options) return SetupError{uri + ": " + options.error().message};
    return OutputConfig{uri, *kind, std::move(options).value()};
}

}  // namespace

SetupResult<> override_outputs(DaemonConfig& config, const std::vector<std::string>& uris) {
    std::vector<OutputConfig> out;
    for (const std::string& uri : uris) {
        SetupResult<OutputConfig> o = command_line_output(config, uri);
        if (!o) return std::move(o).error();
        out.push_back(std::move(o).value());
    }
    config.outputs = std::move(out);
    return {};
}

SetupResult<> add_output(DaemonConfig& config, const std::string& uri) {
    SetupResult<OutputConfig> o = command_line_output(config, uri);
    if (!o) return std::move(o).error();
    const bool listed = std::any_of(config.outputs.begin(), config.outputs.end(),
                                    [&](const OutputConfig& c) { return c.uri == uri; });
    if (!listed) config.outputs.push_back(std::move(o).value());  // else the file's, as it is
    return {};
}

}  // namespace wake::daemon
