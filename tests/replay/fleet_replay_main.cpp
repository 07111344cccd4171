// wake-fleet-replay: the golden check of the fleet replay tier. Replays the log a reference
// names through the real waked and prints, compares or rewrites the fleet's golden .chk.
//
//   wake-fleet-replay --waked BIN --corpora DIR REF              print the .chk
//   wake-fleet-replay --waked BIN --corpora DIR REF --golden CHK compare; exit 1 if different
//   wake-fleet-replay --waked BIN --corpora DIR REF --regold CHK rewrite CHK
//
// The logs are peers' recordings kept outside the project (../shared/corpora); without the log
// it prints why and exits 77, which CTest counts as skipped (SKIP_RETURN_CODE).
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "fleet_replay.hpp"

namespace {

constexpr int exit_skipped = 77;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in{text};
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// The lines that differ, golden first, at most `limit` pairs: enough to see what changed
/// without a diff tool.
void print_differences(const std::string& expected, const std::string& actual) {
    const auto e = lines_of(expected);
    const auto a = lines_of(actual);
    constexpr std::size_t limit = 20;
    std::size_t shown = 0;
    for (std::size_t i = 0; i < std::max(e.size(), a.size()) && shown < limit; ++i) {
        const std::string* x = i < e.size() ? &e[i] : nullptr;
        const std::string* y = i < a.size() ? &a[i] : nullptr;
        if (x != nullptr && y != nullptr && *x == *y) continue;
        std::cerr << "line " << i + 1 << ":\n  golden: " << (x ? *x : "(none)")
                  << "\n  now:    " << (y ? *y : "(none)") << "\n";
        ++shown;
    }
}

int usage() {
    std::cerr << "usage: wake-fleet-replay --waked BIN --corpora DIR REF [--golden CHK | --regold "
                 "CHK]\n";
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string waked;
    std::string corpora;
    std::string ref_file;
    std::string golden;
    bool regold = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        if (arg == "--waked" && has_value) {
            waked = argv[++i];
        } else if (arg == "--corpora" && has_value) {
            corpora = argv[++i];
        } else if ((arg == "--golden" || arg == "--regold") && has_value) {
            regold = arg == "--regold";
            golden = argv[++i];
        } else if (!arg.empty() && arg[0] != '-' && ref_file.empty()) {
            ref_file = arg;
        } else {
            return usage();
        }
    }
    if (waked.empty() || corpora.empty() || ref_file.empty()) return usage();

    std::string error;
    const auto ref = wake::replay::read_reference(ref_file, corpora, error);
    if (!ref) {
        std::cerr << error << "\n";
        return 2;
    }
    if (!std::filesystem::exists(ref->log)) {
        std::cout << "skipped: " << ref->log.string() << " not found; the peer corpora live "
                  << "beside the project (../shared/corpora/README.md), never in it\n";
        return exit_skipped;
    }
    const wake::replay::ReplayResult result = wake::replay::replay_through_waked(waked, *ref);
    if (!result.error.empty()) {
        std::cerr << ref->log_name << ": " << result.error << "\n";
        return 1;
    }
    const std::string chk = wake::replay::fleet_chk(*ref, result);
    if (golden.empty()) {
        std::cout << chk;
        return 0;
    }
    if (regold) {
        std::ofstream{golden} << chk;
        std::cout << "rewrote " << golden << "\n";
        return 0;
    }
    std::ifstream in{golden};
    const std::string expected{std::istreambuf_iterator<char>{in}, {}};
    if (expected == chk) {
        std::cout << ref->log_name << ": the fleet matches " << golden << "\n";
        return 0;
    }
    std::ofstream{golden + ".actual"} << chk;
    std::cerr << ref->log_name << ": the fleet differs from " << golden << "; all of it is in "
              << golden << ".actual (if the change is intended, build the regold-replay target and "
              << "say why in the commit)\n";
    print_differences(expected, chk);
    return 1;
}
