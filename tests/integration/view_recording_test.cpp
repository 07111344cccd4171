// wake-view refusing a recording it cannot play (file:PATH, what `wake-tap --births --record`
// writes): the real binary, with no display, says which file and which message and exits 2
// before it opens a window, for each way a file stops being a recording of size-prefixed
// ServerMessages (docs/daemon.md, the stream's framing: a varint size, then the body).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(ViewRecording, ARecordingThatCannotBePlayedIsRefusedSayingWhere) {
    const fs::path dir =
        fs::temp_directory_path() / ("wake-view-recording-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    struct Case {
        const char* legend;
        const char* file;  ///< under dir; nullptr: a file that does not exist
        std::string bytes;
        std::string message;  ///< after "wake-view: " and the file's path
    };
    using namespace std::string_literals;
    const Case cases[] = {
        {"no such file", nullptr, "", ""},
        // Six bytes with the continuation bit: a size's varint has 5 at most (stream/wire.hpp).
        {"a size that is no varint", "varint.wake", std::string(6, '\xFF'),
         ": message 1: a size that is not a varint or too large"},
        // 2^28 + 1: one byte past the largest message (stream/wire.hpp, 256 MiB).
        {"a size past the largest message", "oversize.wake", "\x81\x80\x80\x80\x01"s,
         ": message 1: a size that is not a varint or too large"},
        // An empty message is a ServerMessage; a body whose tag is field 0 is none.
        {"a body that is no ServerMessage, second", "body.wake", "\x00\x01\x07"s,
         ": message 2: not a ServerMessage"},
        {"cut inside a message", "cut.wake", "\x00\x05\x08\x01"s, ": ends inside message 2"},
    };
    // No display: the refusal comes before the window.
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string path = (dir / (c.file != nullptr ? c.file : "absent.wake")).string();
        if (c.file != nullptr) std::ofstream{path, std::ios::binary} << c.bytes;
        const std::string expected =
            c.file != nullptr ? "wake-view: " + path + c.message : "wake-view: cannot read " + path;
        wake::testing::Process p{
            {WAKE_VIEW_BIN, "file:" + path, "--screenshot", (dir / "never.png").string()},
            std::string{},
            wake::testing::Read::stderr_lines};
        std::vector<std::string> said;
        while (const auto line = p.read_line(10s)) said.push_back(*line);
        const auto status = p.wait_exit(10s);
        ASSERT_TRUE(status.has_value());
        ASSERT_TRUE(WIFEXITED(*status));
        EXPECT_EQ(WEXITSTATUS(*status), 2);
        EXPECT_EQ(said, std::vector<std::string>{expected});
        EXPECT_FALSE(fs::exists(dir / "never.png"));
    }
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
