// wake-tap: subscribes to a wake stream and shows what arrives, one line per frame (a summary,
// or JSON with --json), optionally with every particle, and a top-view PNG of the last frame.
// For checking a running server from a shell, and for the integration tests. With --births it
// subscribes in births mode and shows the frames it rebuilds from the births (client::LiveSet),
// in the same form.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <asio/io_context.hpp>

#include "common/picture_size.hpp"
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
    app.add_option("uri", uri_text, "server, tcp://HOST:PORT (HOST: IPv4, [IPv6] or localhost)")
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
    CLI11_PARSE(app, argc, argv);
    const auto [width, height] = *wake::common::parse_picture_size(size, max_picture_side);

    const auto parsed = wake::stream::parse_stream_uri(uri_text);
    if (!parsed) {
        std::cerr << "wake-tap: " << parsed.error().message << '\n';
        return 2;
    }
    const wake::stream::StreamUri& uri = *parsed;
    const auto timeout = std::chrono::duration_cast<wake::stream::StreamClient::Timeout>(
        std::chrono::duration<double>(timeout_s));

    asio::io_context io;
    wake::stream::StreamClient client{io};
    if (const std::error_code ec = client.connect(uri, timeout)) {
        return fail("cannot connect to " + uri.to_string() + ": " + ec.message());
    }
    wake::v1::Subscribe subscribe;
    for (const std::string& v : vessels) subscribe.add_vessel_keys(v);
    subscribe.set_max_rate_hz(rate_hz);
    if (encoding.empty()) encoding = births ? "int16" : "float32";
    subscribe.set_encoding(encoding == "int16"         ? wake::v1::ENCODING_INT16
                           : encoding == "int16-delta" ? wake::v1::ENCODING_INT16_DELTA
                                                       : wake::v1::ENCODING_FLOAT32);
    if (resolution_m > 0.0F) subscribe.set_resolution_m(resolution_m);
    // Also in births mode: a server that predates it ignores the mode and sends full frames,
    // which the pairer shows as well.
    subscribe.set_include_particles(true);
    if (births) subscribe.set_mode(wake::v1::MODE_BIRTHS);
    if (const std::error_code ec = client.subscribe(subscribe, timeout)) {
        return fail("cannot subscribe at " + uri.to_string() + ": " + ec.message());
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
        if (const std::error_code ec = client.read(msg, timeout)) {
            if (ec == asio::error::timed_out) {
                char seconds[32];
                std::snprintf(seconds, sizeof seconds, "%g", timeout_s);
                status = fail("no message from " + uri.to_string() + " within " + seconds + " s");
            } else if (ec == asio::error::eof) {
                status = fail(uri.to_string() + " closed the connection after " +
                              std::to_string(pairer.frames()) + " frame(s)");
            } else {
                status = fail("reading from " + uri.to_string() + ": " + ec.message());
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
                status = fail(std::string{"undecodable births from "} + uri.to_string() + ": " +
                              wake::client::births_error_name(pairer.live_set().last_error()));
                break;
            }
            continue;
        }
        if (json) {
            std::cout << wake::tap::json_line(pairer.fleet(), pairer.particles(), dump_particles)
                      << std::endl;
        } else {
            const std::uint64_t bytes = client.bytes_received() - bytes_before;
            std::printf("tick %llu  t=%.3f s  %d vessel(s)  %zu particles  %.1f kB\n",
                        static_cast<unsigned long long>(pairer.particles().tick()),
                        pairer.particles().time_s(), pairer.fleet().vessels_size(),
                        particle_count(pairer.particles()), static_cast<double>(bytes) / 1000.0);
            std::fflush(stdout);
        }
        bytes_before = client.bytes_received();
    }
    if (recording.is_open() && !recording.flush()) return fail("cannot write " + record);
    if (!png.empty()) {
        if (pairer.frames() == 0) return fail("no frame received: " + png + " not written");
        if (!write_png(pairer, png, width, height)) return fail("cannot write " + png);
    }
    return status;
}
