// waked: the wake daemon. Reads its configuration, opens its sources, stream and metrics
// endpoints, prints one readiness line and runs until SIGINT or SIGTERM.
#include <CLI/CLI.hpp>

#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <asio/io_context.hpp>

#include "config/config_error.hpp"
#include "daemon/daemon.hpp"
#include "daemon/protobuf_log.hpp"

int main(int argc, char** argv) {
    // A tick's frames are buffers of hundreds of kilobytes to tens of megabytes, made and
    // freed tick after tick. glibc maps blocks that large afresh and gives freed heap back to
    // the kernel, so each new one would fault in its pages again (thousands of page faults for
    // a full frame, tens of milliseconds of one tick in a virtual machine). Kept in the heap
    // instead, freed memory is reused as it is; RSS stays at the peak the budgets bound.
    (void)mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
    (void)mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    CLI::App app{"waked: live ship state in, ship wakes out"};
    std::string config_file = "config/waked.toml";
    std::vector<std::string> sources;
    std::string stream;
    std::string metrics;
    std::string log_level = "info";
    app.add_option("-c,--config", config_file, "configuration file (TOML)");
    app.add_option("--source", sources, "source URI, repeatable; replaces the file's list");
    app.add_option("--stream", stream, "stream endpoint, tcp://HOST:PORT");
    app.add_option("--metrics", metrics, "metrics endpoint, http://HOST:PORT, or \"\" for none");
    app.add_option("--log-level", log_level, "debug, info, warn or error");
    CLI11_PARSE(app, argc, argv);

    // Logs go to stderr; stdout carries only the readiness line.
    auto logger = spdlog::stderr_color_mt("waked");
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::from_str(log_level));
    // Before anything parses: libprotobuf would otherwise write a line per bad string.
    wake::daemon::install_protobuf_log_handler();

    wake::daemon::DaemonConfig config;
    try {
        config = wake::daemon::load_daemon_config(config_file);
    } catch (const wake::config::ConfigError& e) {
        std::cerr << e.what() << '\n';
        return 2;
    }
    if (!sources.empty()) wake::daemon::override_sources(config, sources);
    if (!stream.empty()) config.stream = stream;
    if (app.count("--metrics") > 0) config.metrics = metrics;
    for (const auto& s : config.sources) {
        std::string why;
        if (!wake::ingest::parse_udp_uri(s.uri, &why)) {
            std::cerr << "--source: " << s.uri << ": " << why << '\n';
            return 2;
        }
    }

    asio::io_context io{1};
    wake::daemon::Daemon daemon{io, std::move(config)};
    std::string error;
    // A listener that cannot be had (port in use, address not local) is a start-up error
    // like a configuration error: status 2, naming the URI and why, and nothing left open.
    if (!daemon.start(error)) {
        spdlog::error("cannot start: {}", error);
        return 2;
    }
    std::cout << daemon.ready_line() << std::endl;
    io.run();
    spdlog::info("stopped");
    return 0;
}
