// Fuzz target: the scenario loader (wake::config::load_scenario) on any bytes, with the
// built-in vessel classes. config::ConfigError is the defined rejection; any other exception
// escapes and is reported as a crash: a finding.
#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "config_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::vector<wake::model::VesselClass> classes =
        wake::model::builtin_vessel_classes();
    const std::string file = wake::fuzz::write_input_file(data, size, ".toml");
    try {
        const wake::model::Scenario s = wake::config::load_scenario(file, classes);
        wake::fuzz::consume(s);
    } catch (const wake::config::ConfigError& e) {
        wake::fuzz::consume(e.line());
    }
    return 0;
}
