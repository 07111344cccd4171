// Fuzz target: waked's configuration loader (wake::daemon::load_daemon_config) on any bytes.
// config::ConfigError is the defined rejection (`file:line: key: problem`); any other
// exception escapes, and libFuzzer reports it as a crash: a finding.
#include "daemon/daemon_config.hpp"
#include "config/config_error.hpp"
#include "config_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string file = wake::fuzz::write_input_file(data, size, ".toml");
    try {
        const wake::daemon::DaemonConfig c = wake::daemon::load_daemon_config(file);
        wake::fuzz::consume(c.tick_hz);
        wake::fuzz::consume(c.sources.size());
    } catch (const wake::config::ConfigError& e) {
        wake::fuzz::consume(e.line());
    }
    return 0;
}
