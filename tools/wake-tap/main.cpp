// wake-tap: subscribes to a wake stream and shows what arrives, one line per frame (a summary,
// or JSON with --json), optionally with every particle, and a top-view PNG of the last frame.
// For checking a running server from a shell, and for the integration tests. With --births it
// subscribes in births mode and shows the frames it rebuilds from the births (client::LiveSet),
// in the same form. A dds://DOMAIN URI reads the wakes a DDS domain carries instead
// (dds::DdsFeed: the same births and fleet messages, rebuilt from the samples), births mode
// always.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <asio/io_context.hpp>

#include "common/picture_size.hpp"
#include "dds/dds_feed.hpp"
#include "dds/dds_uri.hpp"
#include "raster/views.hpp"
#include "stream/stream_client.hpp"
#include "stream/stream_uri.hpp"
#include "stream/wire.hpp"
#include "tap.hpp"
#include "version/version.hpp"

namespace {

int fail(const std::string& message) {
    std::cerr << "wake-tap: " << message << '\n';
    return 1;
}

std::size_t particle_count(const wake::v1::ParticleFrame& frame) {
    std::size_t n = 0;
    for (const auto& vp : frame.vessels()) {
        for (const auto& run : vp.runs()) n += run.count();
    }
    return n;
}

// Only the vessels asked for, in a message from a source that cannot filter (a DDS domain).
void keep_only(const std::set<std::string>& keys, wake::v1::ServerMessage& msg) {
    if (keys.empty()) return;
    const auto filter = [&](auto* vessels) {
        for (int i = vessels->size() - 1; i >= 0; --i) {
            if (!keys.contains(vessels->Get(i).key())) vessels->DeleteSubrange(i, 1);
        }
    };
    if (msg.has_fleet()) filter(msg.mutable_fleet()->mutable_vessels());
    if (msg.has_births()) filter(msg.mutable_births()->mutable_vessels());
}

bool write_png(const wake::tap::FramePairer& pairer, const std::string& path, int width,
               int height) {
    const wake::raster::Scene scene = wake::tap::scene_of(pairer.fleet(), pairer.particles());
    const wake::raster::ViewBox box = wake::raster::fit_view(scene, width, height);
    return wake::raster::render_top_view(scene, width, height, box).write_png(path);
}

}  // namespace

/// The largest side of a picture the CPU rasteriser draws (its memory: 16384² × 3 bytes).
constexpr int max_picture_side = 16384;

int main(int argc, char** argv) {
    CLI::App app{"Subscribes to a wake stream server and prints what it sends"};
    app.set_version_flag("--version", wake::version::line("wake-tap"));
    std::string uri_text;
    bool json = false;
    std::uint64_t frames = 0;
    std::vector<std::string> vessels;
    bool dump_particles = false;
    std::string png;
    std::string size = "1600x1000";
    std::string encoding;
    bool births = false;
    float resolution_m = 0.0F;
    double rate_hz = 0.0;
    double timeout_s = 5.0;
    app.add_option("uri", uri_text,
                   "server, tcp://HOST:PORT (HOST: IPv4, [IPv6] or localhost), or a DDS domain, "
                   "dds://DOMAIN[?partition=NAME] (births mode; --encoding, --resolution and "
                   "--rate are the publisher's there)")
        ->required();
    app.add_flag("--json", json, "one JSON line per frame instead of a summary line");
    app.add_option("--frames", frames, "stop after this many particle frames (0: never)");
    app.add_option("--vessel", vessels, "only this vessel key (repeatable; default all)");
    app.add_flag("--dump-particles", dump_particles,
                 "with --json, every particle's ENU position per emitter");
    app.add_option("--png", png, "top-view PNG of the last frame received, written at exit");
    app.add_option("--size", size, "picture size WxH")->check([](const std::string& s) {
        return wake::common::picture_size_problem(s, max_picture_side);
    });
    app.add_option("--encoding", encoding,
                   "particle encoding asked for: float32 (12 bytes a particle), int16 (6) or "
                   "int16-delta (about 4.5); with --births float32 (exact launch states) or "
                   "int16 (quantized; the default there)")
        ->check(CLI::IsMember({"float32", "int16", "int16-delta"}));
    app.add_flag("--births", births,
                 "births mode: receive each particle once at its birth and rebuild every frame "
                 "from the births (--rate does not apply)");
    app.add_option("--resolution", resolution_m, "int16 quantum in metres (server default 0.05)")
        ->check(CLI::Range(0.0F, 1.0F));
    app.add_option("--rate", rate_hz, "most frames per second of simulation time (0: every tick)")
        ->check(CLI::Range(0.0, 1000.0));
    app.add_option("--timeout", timeout_s, "seconds to wait for the connection and each message")
        ->check(CLI::Range(0.001, 86400.0));
    std::string record;
    app.add_option("--record", record,
                   "write every message received to this file, as the stream frames them "
                   "(wake-view plays it back: wake-view file:FILE)");
    bool dds_stats = false;
    app.add_flag("--dds-stats", dds_stats,
                 "with dds://, one line of the feed's counts on stderr at exit (samples, births "
                 "late and lost, refused)");
    CLI11_PARSE(app, argc, argv);
    const auto [width, height] = *wake::common::parse_picture_size(size, max_picture_side);
    const auto timeout = std::chrono::duration_cast<wake::stream::StreamClient::Timeout>(
        std::chrono::duration<double>(timeout_s));

    std::function<std::error_code(wake::v1::ServerMessage&)> read;
    std::function<std::uint64_t()> bytes_received;
    std::string where = uri_text;
    std::unique_ptr<wake::dds::DdsFeed> feed;
    asio::io_context io;
    std::unique_ptr<wake::stream::StreamClient> client;
    const std::set<std::string> only(vessels.begin(), vessels.end());
    if (uri_text.starts_with("dds:")) {
        if (!encoding.empty() || resolution_m > 0.0F || rate_hz > 0.0) {
            std::cerr << "wake-tap: --encoding, --resolution and --rate are the publisher's "
                         "with dds://\n";
            return 2;
        }
        auto dds_uri = wake::dds::parse_dds_uri(uri_text);
        if (!dds_uri) {
            std::cerr << "wake-tap: " << dds_uri.error().message << '\n';
            return 2;
        }
        auto opened = wake::dds::DdsFeed::open(*dds_uri);
        if (!opened) return fail(opened.error().message);
        feed = std::move(*opened);
        read = [&](wake::v1::ServerMessage& m) {
            const std::error_code ec = feed->read(m, timeout);
            if (!ec) keep_only(only, m);
            return ec == std::errc::timed_out ? asio::error::timed_out : ec;
        };
        bytes_received = [] { return std::uint64_t{0}; };
    } else {
        const auto parsed = wake::stream::parse_stream_uri(uri_text);
        if (!parsed) {
            std::cerr << "wake-tap: " << parsed.error().message << '\n';
            return 2;
        }
        const wake::stream::StreamUri& uri = *parsed;
        where = where;
        client = std::make_unique<wake::stream::StreamClient>(io);
        if (const std::error_code ec = client->connect(uri, timeout)) {
            return fail("cannot connect to " + where + ": " + ec.message());
        }
        wake::v1::Subscribe subscribe;
        for (const std::string& v : vessels) subscribe.add_vessel_keys(v);
        subscribe.set_max_rate_hz(rate_hz);
        if (encoding.empty()) encoding = births ? "int16" : "float32";
        subscribe.set_encoding(encoding == "int16"         ? wake::v1::ENCODING_INT16
                               : encoding == "int16-delta" ? wake::v1::ENCODING_INT16_DELTA
                                                           : wake::v1::ENCODING_FLOAT32);
        if (resolution_m > 0.0F) subscribe.set_resolution_m(resolution_m);
        // Also in births mode: a server that predates it ignores the mode and sends full
        // frames, which the pairer shows as well.
        subscribe.set_include_particles(true);
        if (births) subscribe.set_mode(wake::v1::MODE_BIRTHS);
        if (const std::error_code ec = client->subscribe(subscribe, timeout)) {
            return fail("cannot subscribe at " + where + ": " + ec.message());
        }
        read = [&](wake::v1::ServerMessage& m) { return client->read(m, timeout); };
        bytes_received = [&] { return client->bytes_received(); };
    }

    std::ofstream recording;
    if (!record.empty()) {
        recording.open(record, std::ios::binary | std::ios::trunc);
        if (!recording) return fail("cannot write " + record);
    }
    wake::tap::FramePairer pairer;
    wake::v1::ServerMessage msg;
    int status = 0;
    std::uint64_t bytes_before = 0;
    while (frames == 0 || pairer.frames() < frames) {
        if (const std::error_code ec = read(msg)) {
            if (ec == asio::error::timed_out) {
                char seconds[32];
                std::snprintf(seconds, sizeof seconds, "%g", timeout_s);
                status = fail("no message from " + where + " within " + seconds + " s");
            } else if (ec == asio::error::eof) {
                status = fail(where + " closed the connection after " +
                              std::to_string(pairer.frames()) + " frame(s)");
            } else {
                status = fail("reading from " + where + ": " + ec.message());
            }
            break;
        }
        if (recording.is_open()) {
            const std::string bytes = wake::stream::serialize_delimited(msg);
            recording.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        }
        if (!pairer.take(msg)) {
            if (msg.has_births() &&
                pairer.last_births() == wake::client::LiveSet::Outcome::bad_message) {
                status = fail(std::string{"undecodable births from "} + where + ": " +
                              wake::client::births_error_name(pairer.live_set().last_error()));
                break;
            }
            continue;
        }
        if (json) {
            std::cout << wake::tap::json_line(pairer.fleet(), pairer.particles(), dump_particles)
                      << std::endl;
        } else {
            const std::uint64_t bytes = bytes_received() - bytes_before;
            std::printf("tick %llu  t=%.3f s  %d vessel(s)  %zu particles  %.1f kB\n",
                        static_cast<unsigned long long>(pairer.particles().tick()),
                        pairer.particles().time_s(), pairer.fleet().vessels_size(),
                        particle_count(pairer.particles()), static_cast<double>(bytes) / 1000.0);
            std::fflush(stdout);
        }
        bytes_before = bytes_received();
    }
    if (feed != nullptr && dds_stats) {
        const wake::dds::DdsFeed::Stats& st = feed->stats();
        std::fprintf(stderr,
                     "wake-tap: dds fleet_samples=%llu births_parts=%llu births_samples=%llu "
                     "live_sets=%llu births_late=%llu births_stale=%llu births_lost=%llu "
                     "bad_samples=%llu foreign_samples=%llu other_shard=%llu clocks=%llu "
                     "vessels_gone=%llu ticks=%llu\n",
                     static_cast<unsigned long long>(st.fleet_samples),
                     static_cast<unsigned long long>(st.births_parts),
                     static_cast<unsigned long long>(st.births_samples),
                     static_cast<unsigned long long>(st.live_sets),
                     static_cast<unsigned long long>(st.births_late),
                     static_cast<unsigned long long>(st.births_stale),
                     static_cast<unsigned long long>(st.births_lost),
                     static_cast<unsigned long long>(st.bad_samples),
                     static_cast<unsigned long long>(st.foreign_samples),
                     static_cast<unsigned long long>(st.other_shard),
                     static_cast<unsigned long long>(st.clocks),
                     static_cast<unsigned long long>(st.vessels_gone),
                     static_cast<unsigned long long>(st.ticks));
    }
    if (recording.is_open() && !recording.flush()) return fail("cannot write " + record);
    if (!png.empty()) {
        if (pairer.frames() == 0) return fail("no frame received: " + png + " not written");
        if (!write_png(pairer, png, width, height)) return fail("cannot write " + png);
    }
    return status;
}
