// Every executable's --version and --help, run as a user runs them: `NAME VERSION` on stdout
// and status 0, the version the project's own (CMakeLists.txt's project()) and the one this
// build's wake::version gives; help that lists --version. With no display in the environment,
// so that wake-view shows it needs none for either.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "process.hpp"
#include "version/version.hpp"

namespace {

using namespace std::chrono_literals;

struct Executable {
    const char* name;
    const char* path;
};

const std::vector<Executable>& executables() {
    static const std::vector<Executable> all{
        {"waked", WAKED_BIN},
        {"wake-tap", WAKE_TAP_BIN},
        {"wake-decode", WAKE_DECODE_BIN},
        {"wake-replay", WAKE_REPLAY_BIN},
        {"wake-bridge-sim", WAKE_BRIDGE_SIM_BIN},
        {"wake-snapshot", WAKE_SNAPSHOT_BIN},
#ifdef WAKE_VIEW_BIN
        {"wake-view", WAKE_VIEW_BIN},
#endif
    };
    return all;
}

struct Outcome {
    std::vector<std::string> lines;
    int status = -1;  // the exit status, -1 when it did not exit by itself
};

Outcome run(const Executable& e, const char* option) {
    // No display for anyone: GLFW must not be asked for one before the options are read.
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    wake::testing::Process p{{e.path, option}};
    Outcome r;
    while (const auto line = p.read_line(10s)) r.lines.push_back(*line);
    if (const auto st = p.wait_exit(10s); st && WIFEXITED(*st)) r.status = WEXITSTATUS(*st);
    return r;
}

TEST(VersionOption, EveryExecutablePrintsItsNameAndTheProjectsVersion) {
    for (const Executable& e : executables()) {
        SCOPED_TRACE(e.name);
        const Outcome r = run(e, "--version");
        EXPECT_EQ(r.status, 0);
        ASSERT_EQ(r.lines.size(), 1u);
        const std::string& line = r.lines[0];
        const std::string prefix = std::string{e.name} + " " + WAKE_PROJECT_VERSION;
        EXPECT_EQ(line.substr(0, prefix.size()), prefix) << line;
        // The project's version alone, or it and the describe: "0.1.0 (git v0.1.0-2-gabc)".
        const std::string rest = line.substr(std::min(prefix.size(), line.size()));
        EXPECT_TRUE(rest.empty() || (rest.starts_with(" (git ") && rest.ends_with(")"))) << line;
        EXPECT_EQ(line, wake::version::line(e.name));
    }
}

TEST(VersionOption, EveryExecutablesHelpListsVersion) {
    for (const Executable& e : executables()) {
        SCOPED_TRACE(e.name);
        const Outcome r = run(e, "--help");
        EXPECT_EQ(r.status, 0);
        bool usage = false;
        bool version = false;
        for (const std::string& line : r.lines) {
            usage = usage || line.starts_with("Usage: ");
            version = version || line.find("--version") != std::string::npos;
        }
        EXPECT_TRUE(usage) << "no Usage: line";
        EXPECT_TRUE(version) << "--version not listed";
    }
}

}  // namespace
