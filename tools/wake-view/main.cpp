// wake-view: the render client. Subscribes to a waked stream in births mode, keeps every
// particle on the GPU from its birth and draws the fleet and its wakes (src/render), in a
// window, or headless into a PNG for scripts and tests (--screenshot, under Xvfb where there is
// no display).
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "common/picture_size.hpp"
#include "common/stop_signal.hpp"
#include "dds_reader.hpp"
#include "file_source.hpp"
#include "render/camera.hpp"
#include "render/hud.hpp"
#include "render/viewer.hpp"
#include "stream/stream_uri.hpp"
#include "stream_reader.hpp"
#include "version/version.hpp"

namespace {

/// The HUD's key list as --help's footer, laid out as CLI11 lays out the options (indented two,
/// the description from column 30), which help2man reads as a list too: wake-view(1) lists the
/// keys as it lists the options, not as one run-on paragraph.
std::string keys_footer() {
    constexpr std::size_t key_width = 28;
    std::string out = "Keys:";
    std::string_view rest = wake::render::key_help;
    while (!rest.empty()) {
        const std::size_t end = rest.find('\n');
        const std::string_view line = rest.substr(0, end);
        rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
        const std::size_t gap = line.find("  ");
        const std::string_view key = line.substr(0, gap);
        out += "\n  ";
        out += key;
        if (gap == std::string_view::npos) continue;
        out.append(key.size() < key_width ? key_width - key.size() : 1, ' ');
        out += line.substr(gap + 2);
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Draws the fleet and its wakes from a waked stream (births mode)"};
    app.set_version_flag("--version", wake::version::line("wake-view"));
    app.footer(keys_footer());
    std::string uri_text = "tcp://127.0.0.1:7878";
    std::string screenshot;
    int after_frames = 30;
    std::string camera_text = "top";
    std::string size = "1280x720";
    float resolution_m = 0.02F;
    double timeout_s = 30.0;
    bool no_hud = false;
    bool plain = false;
    double top_half_m = 0.0;
    std::size_t max_particles = 16U << 20U;
    app.add_option(
           "uri", uri_text,
           "the daemon's stream, tcp://HOST:PORT; a DDS domain, dds://DOMAIN[?partition=NAME]; "
           "or file:PATH, a wake-tap --record")
        ->capture_default_str();
    app.add_option("--screenshot", screenshot,
                   "render headless (no window shown), write this PNG and exit");
    app.add_option("--after-frames", after_frames,
                   "with --screenshot: frames drawn once the fleet's particles arrived")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    app.add_option("--camera", camera_text, "top, orbit, follow or follow:KEY")
        ->capture_default_str();
    app.add_option("--size", size, "window or picture size, WxH")->capture_default_str();
    app.add_option("--top-half-m", top_half_m,
                   "top view: half the picture's height in metres (0: fit the fleet)");
    app.add_option("--resolution", resolution_m,
                   "births' position quantum in metres (0: exact float32 launch states)")
        ->capture_default_str();
    app.add_option("--timeout", timeout_s,
                   "with --screenshot: seconds to wait for the stream before giving up")
        ->capture_default_str();
    app.add_option("--max-particles", max_particles, "particles the GPU holds at most")
        ->capture_default_str();
    app.add_flag("--no-hud", no_hud, "no labels or panels (pictures to compare)");
    app.add_flag("--plain", plain, "every particle white (W toggles)");
    CLI11_PARSE(app, argc, argv);

    const auto picture = wake::common::parse_picture_size(size, 8192);
    if (!picture) {
        std::cerr << "wake-view: --size: expected WxH between 16x16 and 8192x8192, got '" << size
                  << "'\n";
        return 2;
    }
    const auto [width, height] = *picture;
    std::optional<wake::render::CameraState> camera = wake::render::parse_camera(camera_text);
    if (!camera) {
        std::cerr << "wake-view: --camera: expected top, orbit, follow or follow:KEY, got '"
                  << camera_text << "'\n";
        return 2;
    }
    camera->top_half_height_m = top_half_m;
    // A recording (wake-tap --births --record FILE) instead of a daemon: file:PATH.
    std::unique_ptr<wake::view::FileSource> recording;
    if (uri_text.starts_with("file:")) {
        std::string path = uri_text.substr(5);
        if (path.starts_with("//")) path = path.substr(2);
        auto opened = wake::view::FileSource::open(path, !screenshot.empty());
        if (!opened) {
            std::cerr << "wake-view: " << opened.error().message << '\n';
            return 2;
        }
        recording = std::move(opened).value();
    }
    // A DDS domain: whichever waked publish there.
    std::optional<wake::dds::DdsUri> dds_uri;
    if (uri_text.starts_with("dds:")) {
        auto parsed = wake::dds::parse_dds_uri(uri_text);
        if (!parsed) {
            std::cerr << "wake-view: " << parsed.error().message << '\n';
            return 2;
        }
        dds_uri = std::move(parsed).value();
    }
    std::optional<wake::stream::StreamUri> stream_uri;
    if (!recording && !dds_uri) {
        auto parsed = wake::stream::parse_stream_uri(uri_text);
        if (!parsed) {
            std::cerr << "wake-view: " << parsed.error().message << '\n';
            return 2;
        }
        stream_uri = std::move(parsed).value();
    }

    wake::render::ViewerOptions options;
    options.source_label = recording || dds_uri ? uri_text : stream_uri->to_string();
    options.width = width;
    options.height = height;
    options.camera = *camera;
    options.screenshot = screenshot;
    options.after_frames = after_frames;
    options.timeout_s = timeout_s;
    options.no_hud = no_hud;
    options.plain = plain;
    options.max_particles = max_particles;
    wake::common::install_stop_handlers();
    if (recording)
        return wake::render::run_viewer(options, *recording, &wake::common::stop_requested());
    if (dds_uri) {
        wake::view::DdsReader reader{*dds_uri, 600};
        return wake::render::run_viewer(options, reader, &wake::common::stop_requested());
    }
    wake::view::StreamReader reader{*stream_uri, {resolution_m, 600}};
    return wake::render::run_viewer(options, reader, &wake::common::stop_requested());
}
