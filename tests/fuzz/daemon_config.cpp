// Fuzz target: waked's configuration loader (wake::daemon::load_daemon_config) on any bytes.
// A SetupError is the defined rejection (`file:line: key: problem`); an exception, which the
// loader never lets out, escapes, and libFuzzer reports it as a crash: a finding.
#include "daemon/daemon_config.hpp"
#include "config_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string file = wake::fuzz::write_input_file(data, size, ".toml");
    const auto c = wake::daemon::load_daemon_config(file);
    if (c) {
        wake::fuzz::consume(c->tick_hz);
        wake::fuzz::consume(c->sources.size());
    } else {
        wake::fuzz::consume(c.error().message.size());
    }
    return 0;
}
