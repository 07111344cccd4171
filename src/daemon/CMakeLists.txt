# wake::daemon: waked's parts: configuration, tick loop, metrics; and waked. The fleet tracker
# it drives is wake::track (src/track).
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# sd_notify (readiness, reloads, stopping) and sd-daemon.h's journal priorities, for
# packaging/systemd/waked.service; Debian's libsystemd-dev. Only service_notify.cpp and
# journal_log.cpp include its headers.
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(wake_daemon http_request.cpp)
add_library(wake::daemon ALIAS wake_daemon)
wake_module_include_root(wake_daemon daemon)
wake_target_defaults(wake_daemon)

add_library(wake_daemon_core daemon.cpp daemon_config.cpp journal_log.cpp metrics_server.cpp
            pipeline.cpp protobuf_log.cpp service_notify.cpp worker_pool.cpp)
target_link_libraries(wake_daemon_core PUBLIC wake::daemon wake::track wake::ingest wake::stream
                      wake::net wake::config wake::metrics spdlog::spdlog Threads::Threads)
target_link_libraries(wake_daemon_core PRIVATE PkgConfig::SYSTEMD)
wake_target_defaults(wake_daemon_core)

add_executable(waked waked_main.cpp)
target_link_libraries(waked PRIVATE wake_daemon_core wake::dds wake::web wake::version CLI11::CLI11)
wake_target_defaults(waked)
