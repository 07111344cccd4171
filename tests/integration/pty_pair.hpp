// A pseudo-terminal pair made by socat, for Modbus RTU over a "serial line" without hardware:
// what one end is written, the other reads.
#pragma once

#include <csignal>
#include <memory>
#include <regex>
#include <string>

#include "process.hpp"

namespace wake::testing {

/// A socat pty pair (`socat -d -d pty,raw,echo=0 pty,raw,echo=0`): the two ends' names, read
/// from socat's notices once it is relaying between them (empty if it did not start).
struct PtyPair {
    std::unique_ptr<Process> socat;
    std::string a, b;

    explicit PtyPair(const std::string& socat_bin) {
        using namespace std::chrono_literals;
        socat = std::make_unique<Process>(
            std::vector<std::string>{socat_bin, "-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"},
            std::string{}, Read::stderr_lines);
        const std::regex pty{R"( PTY is (\S+))"};
        while (const auto line = socat->read_line(10s)) {
            std::smatch m;
            if (std::regex_search(*line, m, pty)) (a.empty() ? a : b) = m[1];
            if (line->find("starting data transfer loop") != std::string::npos) break;
        }
    }
    ~PtyPair() {
        using namespace std::chrono_literals;
        socat->signal(SIGTERM);
        socat->wait_exit(5s);
    }
    PtyPair(const PtyPair&) = delete;
    PtyPair& operator=(const PtyPair&) = delete;
};

}  // namespace wake::testing
