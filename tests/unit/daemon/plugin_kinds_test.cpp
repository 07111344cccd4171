// A source kind and an output kind that only this test knows, plugged into a real Daemon by
// registration and a configuration file alone: no daemon file names them. The feed's
// observations reach the output's ticks through the pipeline (sources → queues → tracker →
// fleet → snapshot → outputs), each kind reads its own `[source."URI"]` / `[output."URI"]`
// keys, and each reports its own metric families beside the daemon's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <thread>

#include <asio/io_context.hpp>
#include <asio/post.hpp>

#include "config/toml_reader.hpp"
#include "daemon/daemon.hpp"
#include "ingest/source_kind.hpp"
#include "metrics/registry.hpp"
#include "stream/output_kind.hpp"

namespace {

using namespace std::chrono_literals;

// --- The test's source kind: test-feed:NAME, one own-ship fix at the position its table says.

struct FeedOptions final : wake::ingest::SourceOptions {
    double lat_deg = 0.0;
    double lon_deg = 0.0;
};

class FeedSource final : public wake::ingest::Source {
public:
    FeedSource(std::string uri, const FeedOptions& options, wake::ingest::SourceContext context)
        : uri_(std::move(uri)), options_(options), context_(std::move(context)) {}
    wake::common::SetupResult<> start() override {
        state_ = wake::ingest::SourceState::live;
        // On its receive thread, as a socket's handler would.
        asio::post(context_.executor, [this] {
            wake::codec::Observation o;
            o.sentence = "FIX";
            o.lat_deg = options_.lat_deg;
            o.lon_deg = options_.lon_deg;
            o.heading_true_deg = 90.0;
            o.sog_kn = 12.0;
            counters_.add_line();
            counters_.add_observation(o);
            context_.sink(std::move(o), context_.clock());
            sent_.fetch_add(1);
        });
        return {};
    }
    void stop() noexcept override { state_ = wake::ingest::SourceState::stopped; }
    const std::string& name() const noexcept override { return uri_; }
    std::string bound_uri() const override { return uri_; }
    wake::ingest::SourceState state() const noexcept override { return state_; }
    wake::ingest::SourceStats stats() const override { return counters_.snapshot(); }
    void add_metrics(wake::metrics::Registry& registry, const std::string& label) const override {
        registry.family("wake_test_feed_fixes_total", wake::metrics::Type::counter,
                        "Fixes the test's feed sent");
        registry.add_collector([this, label](wake::metrics::Samples& m) {
            m.add("wake_test_feed_fixes_total", static_cast<double>(sent_.load()), label);
        });
    }

private:
    std::string uri_;
    FeedOptions options_;
    wake::ingest::SourceContext context_;
    wake::ingest::SourceCounters counters_;
    std::atomic<wake::ingest::SourceState> state_{wake::ingest::SourceState::stopped};
    std::atomic<std::uint64_t> sent_{0};
};

class FeedKind final : public wake::ingest::SourceKind {
public:
    std::string_view scheme() const noexcept override { return "test-feed"; }
    std::string_view form() const noexcept override { return "test-feed:NAME"; }
    wake::common::SetupResult<> check_uri(std::string_view uri) const override {
        if (uri.size() <= 10) return wake::common::SetupError{"expected test-feed:NAME"};
        return {};
    }
    wake::common::SetupResult<std::shared_ptr<const wake::ingest::SourceOptions>> read_options(
        const wake::ingest::SourceSetting& setting) const override {
        auto o = std::make_shared<FeedOptions>();
        if (setting.table != nullptr) {
            if (wake::common::SetupResult<> read =
                    setting.table->number("lat", o->lat_deg, -89.0, 89.0)
                        .number("lon", o->lon_deg, -180.0, 180.0)
                        .status();
                !read) {
                return std::move(read).error();
            }
        }
        return std::shared_ptr<const wake::ingest::SourceOptions>{std::move(o)};
    }
    std::unique_ptr<wake::ingest::Source> make(const std::string& uri,
                                               const wake::ingest::SourceOptions& options,
                                               wake::ingest::SourceContext context) const override {
        return std::make_unique<FeedSource>(uri, dynamic_cast<const FeedOptions&>(options),
                                            std::move(context));
    }
};

// --- The test's output kind: test-out:NAME, which writes down what each tick brought.

struct TallyOptions final : wake::stream::OutputOptions {
    std::string label = "unnamed";
};

struct Seen {
    std::mutex mutex;
    std::condition_variable changed;
    std::uint64_t ticks = 0;              // publish_fleet calls
    std::uint64_t ticks_with_fix = 0;     // of those, with the feed's vessel at its position
    std::uint64_t ticks_with_births = 0;  // publish_particles with that vessel's births filled
    double lat_deg = 0.0;
};

class TallyOutput final : public wake::stream::Output {
public:
    TallyOutput(std::string uri, std::string label, Seen& seen)
        : uri_(std::move(uri)), label_(std::move(label)), seen_(seen) {}
    wake::common::SetupResult<> start() override { return {}; }
    void stop() noexcept override {}
    std::string bound_uri() const override { return uri_; }
    bool active() const noexcept override { return true; }
    wake::stream::SnapshotContent publish_fleet(const wake::stream::Snapshot& snap) override {
        const std::lock_guard lock{seen_.mutex};
        ++seen_.ticks;
        for (const auto& v : snap.vessels()) {
            if (!v.has_position) continue;
            ++seen_.ticks_with_fix;
            seen_.lat_deg = v.lat_deg;
        }
        seen_.changed.notify_all();
        return {.positions = false,
                .births = true,
                .live_sets = true,
                .births_encodings = {},
                .live_set_every = 0,
                .live_parts = false};
    }
    void publish_particles(const wake::stream::Snapshot& snap) override {
        if (!snap.has_births) return;
        const std::lock_guard lock{seen_.mutex};
        for (const auto& v : snap.vessels()) {
            if (!v.births.particles.empty()) {
                ++seen_.ticks_with_births;
                break;
            }
        }
        seen_.changed.notify_all();
    }
    void add_metrics(wake::metrics::Registry& registry) const override {
        registry.family("wake_test_output_ticks_total", wake::metrics::Type::counter,
                        "Ticks the test's output took");
        registry.add_collector([this](wake::metrics::Samples& m) {
            const std::lock_guard lock{seen_.mutex};
            m.add("wake_test_output_ticks_total", static_cast<double>(seen_.ticks),
                  "output=\"" + label_ + "\"");
        });
    }

private:
    std::string uri_;
    std::string label_;
    Seen& seen_;
};

class TallyKind final : public wake::stream::OutputKind {
public:
    explicit TallyKind(Seen& seen) : seen_(seen) {}
    std::string_view scheme() const noexcept override { return "test-out"; }
    std::string_view form() const noexcept override { return "test-out:NAME"; }
    wake::common::SetupResult<> check_uri(std::string_view uri) const override {
        if (uri.size() <= 9) return wake::common::SetupError{"expected test-out:NAME"};
        return {};
    }
    wake::common::SetupResult<std::shared_ptr<const wake::stream::OutputOptions>> read_options(
        wake::config::TableReader* table) const override {
        auto o = std::make_shared<TallyOptions>();
        if (table != nullptr) {
            if (wake::common::SetupResult<> read = table->text("label", o->label).status(); !read) {
                return std::move(read).error();
            }
        }
        return std::shared_ptr<const wake::stream::OutputOptions>{std::move(o)};
    }
    std::unique_ptr<wake::stream::Output> make(
        const std::string& uri, const wake::stream::OutputOptions& options,
        wake::stream::OutputContext /*context*/) const override {
        return std::make_unique<TallyOutput>(uri, dynamic_cast<const TallyOptions&>(options).label,
                                             seen_);
    }

private:
    Seen& seen_;
};

std::string write_config(const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("plugin-kinds-" + std::to_string(::getpid()) + ".toml");
    std::ofstream{path} << text;
    return path.string();
}

TEST(PluginKinds, ATestSourceAndOutputRunThroughTheDaemonByRegistrationAlone) {
    static const FeedKind feed_kind;
    static Seen seen;
    static const TallyKind tally_kind{seen};
    ASSERT_TRUE(wake::ingest::register_source_kind(&feed_kind));
    ASSERT_TRUE(wake::stream::register_output_kind(&tally_kind));

    const std::string file = write_config(R"(
stream = "tcp://127.0.0.1:0"
metrics = ""
sources = ["test-feed:one"]
outputs = ["test-out:tally"]

[source."test-feed:one"]
lat = 50.25
lon = -1.5

[output."test-out:tally"]
label = "tally-one"
)");
    wake::daemon::SetupResult<wake::daemon::DaemonConfig> loaded =
        wake::daemon::load_daemon_config(file);
    std::filesystem::remove(file);
    ASSERT_TRUE(loaded) << loaded.error().message;
    wake::daemon::DaemonConfig config = std::move(loaded).value();
    ASSERT_EQ(config.outputs.size(), 1U);

    asio::io_context io{1};
    wake::daemon::Daemon daemon{io, std::move(config)};
    const wake::daemon::SetupResult<> started = daemon.start();
    ASSERT_TRUE(started) << started.error().message;
    const std::string ready = daemon.ready_line();
    EXPECT_NE(ready.find(" sources=test-feed:one"), std::string::npos) << ready;
    EXPECT_TRUE(ready.ends_with(" outputs=test-out:tally")) << ready;
    std::thread runner{[&] { io.run(); }};

    bool fixed = false;
    {
        std::unique_lock lock{seen.mutex};
        fixed = seen.changed.wait_for(
            lock, 20s, [] { return seen.ticks_with_fix > 0 && seen.ticks_with_births > 0; });
    }
    // The daemon's metrics are read on its thread, where the components they read live.
    std::promise<std::string> text;
    asio::post(io, [&] { text.set_value(daemon.metrics_text()); });
    const std::string metrics = text.get_future().get();
    asio::post(io, [&] { daemon.stop(); });
    runner.join();

    ASSERT_TRUE(fixed) << "ticks " << seen.ticks << ", with the fix " << seen.ticks_with_fix
                       << ", with its births " << seen.ticks_with_births;
    // The position the feed's own table set, through the tracker's frame and back.
    EXPECT_NEAR(seen.lat_deg, 50.25, 1e-6);
    EXPECT_NE(metrics.find("# TYPE wake_test_feed_fixes_total counter\n"
                           "wake_test_feed_fixes_total{source=\"test-feed:one\"} 1\n"),
              std::string::npos)
        << metrics;
    EXPECT_NE(metrics.find("wake_test_output_ticks_total{output=\"tally-one\"} "),
              std::string::npos);
    // What every source reports comes with it, from the pipeline's own families.
    EXPECT_NE(metrics.find("wake_sentences_total{source=\"test-feed:one\",sentence=\"FIX\"} 1\n"),
              std::string::npos);
    EXPECT_NE(metrics.find("wake_vessels 1\n"), std::string::npos);
}

TEST(PluginKinds, AnOutputTheTableCannotTakeIsAConfigurationErrorWithItsLine) {
    struct Case {
        const char* legend;
        const char* text;
        const char* problem;  ///< after `FILE:`
    };
    const Case cases[] = {
        {"no kind has the scheme", "outputs = [\"nowhere:x\"]\n",
         "1: outputs: \"nowhere:x\": unsupported scheme 'nowhere' (outputs are tcp://HOST:PORT"},
        {"the stream is not an output", "outputs = [\"tcp://127.0.0.1:0\"]\n",
         "1: outputs: \"tcp://127.0.0.1:0\": the stream server is `stream`, not an output"},
        {"not an array", "outputs = \"view:\"\n", "1: outputs: expected an array of URIs"},
        {"not a string", "outputs = [1]\n", "1: outputs: expected a string URI"},
        {"a table for an output not listed", "[output.\"tcp://x:1\"]\nlabel = \"a\"\n",
         "1: output.\"tcp://x:1\": not in outputs"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string file = write_config(c.text);
        const auto loaded = wake::daemon::load_daemon_config(file);
        std::filesystem::remove(file);
        ASSERT_FALSE(loaded);
        EXPECT_EQ(loaded.error().message.rfind(file + ":" + c.problem, 0), 0U)
            << loaded.error().message;
    }
}

}  // namespace
