// A main() for the fuzz targets without a fuzzing engine, as OSS-Fuzz projects build them for
// their regression tests: every file named, or found under a directory named, is handed once
// to LLVMFuzzerTestOneInput. CTest runs it over each target's seed corpus and every crash
// ever found (tests/fuzz/regressions/<target>/), in every build, gcc and release included; a
// crash or a sanitizer report there fails the test like any other.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_support.hpp"

namespace fs = std::filesystem;

namespace {

bool run_file(const fs::path& file) {
    std::ifstream in{file, std::ios::binary};
    if (!in) {
        std::fprintf(stderr, "replay: cannot read %s\n", file.c_str());
        return false;
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>{in}, {}};
    // A copy of exactly the file's size, as libFuzzer gives: reads past it are ASan's.
    std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
    LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t inputs = 0;
    bool ok = true;
    for (int i = 1; i < argc; ++i) {
        const fs::path arg{argv[i]};
        std::error_code ec;
        if (fs::is_directory(arg, ec)) {
            std::vector<fs::path> files;
            for (const auto& e : fs::recursive_directory_iterator{arg, ec}) {
                if (e.is_regular_file()) files.push_back(e.path());
            }
            std::sort(files.begin(), files.end());  // the same order in every run
            for (const fs::path& f : files) {
                ok = run_file(f) && ok;
                ++inputs;
            }
        } else if (fs::is_regular_file(arg, ec)) {
            ok = run_file(arg) && ok;
            ++inputs;
        } else {
            // A peer corpus outside the tree may be absent (../shared/corpora); say so.
            std::printf("replay: %s: no such file or directory (no inputs there)\n", arg.c_str());
        }
    }
    std::printf("replay: %zu input(s) ran without a crash\n", inputs);
    return ok && inputs > 0 ? 0 : 1;
}
