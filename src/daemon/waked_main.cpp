// waked: the wake daemon. Reads its configuration, opens its sources, stream and metrics
// endpoints, prints one readiness line (and tells systemd it is ready, where systemd started
// it) and runs until SIGINT or SIGTERM.
#include <CLI/CLI.hpp>

#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string_view>

#include <spdlog/spdlog.h>
#include <asio/io_context.hpp>

#include "config/config_error.hpp"
#include "daemon/daemon.hpp"
#include "daemon/journal_log.hpp"
#include "daemon/protobuf_log.hpp"
#include "daemon/service_notify.hpp"
#include "dds/dds_output.hpp"
#include "dds/dds_source.hpp"
#include "version/version.hpp"
#include "web/web_output.hpp"
#ifdef WAKE_HAVE_VIEW
#include <asio/post.hpp>

#include <atomic>
#include <thread>

#include "common/picture_size.hpp"
#include "render/camera.hpp"
#include "render/view_output.hpp"
#include "render/viewer.hpp"
#endif

int main(int argc, char** argv) {
    // A tick's frames are buffers of hundreds of kilobytes to tens of megabytes, made and
    // freed tick after tick. glibc maps blocks that large afresh and gives freed heap back to
    // the kernel, so each new one would fault in its pages again (thousands of page faults for
    // a full frame, tens of milliseconds of one tick in a virtual machine). Kept in the heap
    // instead, freed memory is reused as it is; RSS stays at the peak the budgets bound.
    (void)mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
    (void)mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    CLI::App app{"waked: live ship state in, ship wakes out"};
    app.set_version_flag("--version", wake::version::line("waked"));
    std::string config_file = "config/waked.toml";
    std::vector<std::string> sources;
    std::string stream;
    std::string metrics;
    std::string log_level = "info";
    app.add_option("-c,--config", config_file, "configuration file (TOML)");
    app.add_option("--source", sources, "source URI, repeatable; replaces the file's list");
    app.add_option("--stream", stream, "stream endpoint, tcp://HOST:PORT");
    std::vector<std::string> outputs;
    app.add_option("--output", outputs,
                   "output URI, repeatable (dds://DOMAIN[?partition=NAME]); replaces the file's "
                   "list");
    std::vector<std::string> webs;
    app.add_option("--web", webs,
                   "web port, http://HOST:PORT, repeatable: the viewer page, the stream over "
                   "WebSocket and the JSON API (docs/viewer.md); added to the file's outputs");
    app.add_option("--metrics", metrics, "metrics endpoint, http://HOST:PORT, or \"\" for none");
    app.add_option("--log-level", log_level, "debug, info, warn or error");
    std::string clock;
    std::uint64_t report_every_ticks = 0;
    app.add_option("--clock", clock,
                   "wall (default), or log: the simulation follows the logs it reads, as fast as "
                   "it computes, and stops at their end")
        ->check(CLI::IsMember({"wall", "log"}));
    app.add_option("--report-every-ticks", report_every_ticks,
                   "with --clock log: each vessel's live particles per emitter, one JSON line on "
                   "stdout every N ticks and at the end");
    // The daemon's own view: the renderer of wake-view on the daemon's ticks, in-process.
    bool view = false;
    std::string view_screenshot;
    int view_after_frames = 30;
    std::string view_camera = "top";
    std::string view_size = "1280x720";
    app.add_flag("--view", view, "open a window drawing the fleet and its wakes (as wake-view)");
    app.add_option("--view-screenshot", view_screenshot,
                   "with --view: draw headless, write this PNG once, and go on without a window");
    app.add_option("--view-after-frames", view_after_frames,
                   "with --view-screenshot: frames drawn once the fleet's particles arrived")
        ->check(CLI::Range(1, 100000));
    app.add_option("--view-camera", view_camera, "with --view: top, orbit, follow or follow:KEY");
    app.add_option("--view-size", view_size, "with --view: window or picture size, WxH");
    bool view_no_hud = false;
    app.add_flag("--view-no-hud", view_no_hud, "with --view: no labels or panels");
    CLI11_PARSE(app, argc, argv);
    // Under systemd, stderr is the journal: the lines written here without the logger carry
    // its error priority too (journal_log.hpp).
    const bool journal = wake::daemon::stderr_is_journal();
    const std::string_view error_prefix =
        journal ? wake::daemon::journal_priority(spdlog::level::err) : std::string_view{};
    if (!view_screenshot.empty()) view = true;
#ifndef WAKE_HAVE_VIEW
    if (view) {
        std::cerr << error_prefix
                  << "--view: this waked was built without the viewer (WAKE_BUILD_RENDER=OFF)\n";
        return 2;
    }
#else
    wake::render::ViewerOptions view_options;
    if (view) {
        const auto camera = wake::render::parse_camera(view_camera);
        if (!camera) {
            std::cerr << error_prefix
                      << "--view-camera: expected top, orbit, follow or follow:KEY, got '"
                      << view_camera << "'\n";
            return 2;
        }
        const auto size = wake::common::parse_picture_size(view_size, 8192);
        if (!size) {
            std::cerr << error_prefix
                      << "--view-size: expected WxH between 16x16 and 8192x8192, got '" << view_size
                      << "'\n";
            return 2;
        }
        view_options.width = size->width;
        view_options.height = size->height;
        view_options.name = "waked view";
        view_options.source_label = "in-process";
        view_options.camera = *camera;
        view_options.screenshot = view_screenshot;
        view_options.after_frames = view_after_frames;
        view_options.no_hud = view_no_hud;
    }
#endif

    // Logs go to stderr; stdout carries only the readiness line (and the log clock's reports).
    auto logger = wake::daemon::make_stderr_logger("waked", journal);
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::from_str(log_level));
    // Before anything parses: libprotobuf would otherwise write a line per bad string.
    wake::daemon::install_protobuf_log_handler();

    // DDS (docs/daemon.md, "Distribution"): an output and a source, both dds://.
    (void)wake::stream::register_output_kind(&wake::dds::dds_output_kind());
    (void)wake::ingest::register_source_kind(&wake::dds::dds_source_kind());
    // The web port (docs/viewer.md, "In a browser"): an output, http://.
    (void)wake::stream::register_output_kind(&wake::web::web_output_kind());
#ifdef WAKE_HAVE_VIEW
    // The view is an output of the daemon's like any other (view:), its kind known to waked
    // alone: the window lives on this thread, the ticks on the daemon's.
    wake::render::MessageQueue view_queue;
    std::atomic<bool> view_closed{false};
    const wake::render::ViewOutputKind view_kind{view_queue, view_closed};
    if (view) (void)wake::stream::register_output_kind(&view_kind);
#endif
    wake::daemon::SetupResult<wake::daemon::DaemonConfig> loaded =
        wake::daemon::load_daemon_config(config_file);
    if (!loaded) {
        std::cerr << error_prefix << loaded.error().message << '\n';
        return 2;
    }
    wake::daemon::DaemonConfig config = std::move(loaded).value();
    if (!sources.empty()) {
        if (const auto overridden = wake::daemon::override_sources(config, sources); !overridden) {
            std::cerr << error_prefix << "--source: " << overridden.error().message << '\n';
            return 2;
        }
    }
    if (!outputs.empty()) {
        if (const auto overridden = wake::daemon::override_outputs(config, outputs); !overridden) {
            std::cerr << error_prefix << "--output: " << overridden.error().message << '\n';
            return 2;
        }
    }
    for (const std::string& w : webs) {
        if (w.rfind("http://", 0) != 0) {
            std::cerr << error_prefix << "--web: expected http://HOST:PORT, got " << w << '\n';
            return 2;
        }
        if (const auto added = wake::daemon::add_output(config, w); !added) {
            std::cerr << error_prefix << "--web: " << added.error().message << '\n';
            return 2;
        }
    }
    if (!stream.empty()) config.stream = stream;
    if (!clock.empty()) config.log_clock = clock == "log";
    if (app.count("--report-every-ticks") > 0) config.report_every_ticks = report_every_ticks;
    if (app.count("--metrics") > 0) config.metrics = metrics;

#ifdef WAKE_HAVE_VIEW
    if (view) {
        config.outputs.push_back({"view:", &view_kind, *view_kind.read_options(nullptr)});
    }
#endif

    asio::io_context io{1};
    wake::daemon::Daemon daemon{io, std::move(config)};
    // A listener that cannot be had (port in use, address not local) is a start-up error
    // like a configuration error: status 2, naming the URI and why, and nothing left open.
    if (const wake::daemon::SetupResult<> started = daemon.start(); !started) {
        spdlog::error("cannot start: {}", started.error().message);
        return 2;
    }
    // The line first, then READY=1: whoever waits on either finds every socket open.
    std::cout << daemon.ready_line() << std::endl;
    wake::daemon::notify_ready(daemon.ready_line());
#ifdef WAKE_HAVE_VIEW
    if (view) {
        // The view needs the main thread (GLFW's windows and events live there): the daemon
        // runs on another. Closing the window stops the daemon; the daemon stopping (SIGTERM)
        // closes the window. A screenshot's view ends once written, and the daemon goes on.
        std::atomic<bool> stopped{false};
        std::thread daemon_thread{[&] {
            io.run();
            stopped = true;
        }};
        const int status = wake::render::run_viewer(view_options, view_queue, &stopped);
        // The view is gone: its output takes no more ticks.
        view_closed = true;
        if (view_options.screenshot.empty() || status != 0) {
            asio::post(io, [&daemon] { daemon.stop(); });
        }
        daemon_thread.join();
        spdlog::info("stopped");
        return status;
    }
#endif
    io.run();
    spdlog::info("stopped");
    return 0;
}
