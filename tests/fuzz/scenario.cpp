// Fuzz target: the scenario loader (wake::config::load_scenario) on any bytes, with the
// built-in vessel classes. A SetupError is the defined rejection; an exception, which the
// loader never lets out, escapes and is reported as a crash: a finding.
#include "config/loaders.hpp"
#include "config_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::vector<wake::model::VesselClass> classes =
        wake::model::builtin_vessel_classes();
    const std::string file = wake::fuzz::write_input_file(data, size, ".toml");
    const auto s = wake::config::load_scenario(file, classes);
    if (s) {
        wake::fuzz::consume(*s);
    } else {
        wake::fuzz::consume(s.error().message.size());
    }
    return 0;
}
