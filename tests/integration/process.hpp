// Starting the real binaries in tests: spawn with arguments, read stdout (or stderr) lines with
// a deadline (the readiness line, never a sleep), send signals and reap by PID.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace wake::testing {

/// Which output of a process read_line() reads: stdout (waked's readiness line), or stderr
/// (the tools print theirs there, as socat does its pty names).
enum class Read { stdout_lines, stderr_lines };

class Process {
public:
    /// Starts `argv[0]` with `argv`; its stdout (or with Read::stderr_lines its stderr) is
    /// readable with read_line(), its other output goes to `other_file` (or is inherited when
    /// empty). Its environment is this process's with `env` ("NAME=VALUE" each) set on top.
    explicit Process(const std::vector<std::string>& argv, const std::string& other_file = {},
                     Read read = Read::stdout_lines, const std::vector<std::string>& env = {}) {
        const int read_fd = read == Read::stdout_lines ? STDOUT_FILENO : STDERR_FILENO;
        const int other_fd = read == Read::stdout_lines ? STDERR_FILENO : STDOUT_FILENO;
        int out[2];
        if (::pipe(out) != 0) return;
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], read_fd);
        posix_spawn_file_actions_addclose(&actions, out[0]);
        if (!other_file.empty()) {
            posix_spawn_file_actions_addopen(&actions, other_fd, other_file.c_str(),
                                             O_WRONLY | O_CREAT | O_TRUNC, 0644);
        }
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        std::vector<char*> envp;
        for (char** e = environ; *e != nullptr; ++e) {
            const std::string_view inherited{*e};
            const std::string_view name = inherited.substr(0, inherited.find('='));
            bool replaced = false;
            for (const auto& v : env) replaced = replaced || v.substr(0, v.find('=')) == name;
            if (!replaced) envp.push_back(*e);
        }
        for (const auto& v : env) envp.push_back(const_cast<char*>(v.c_str()));
        envp.push_back(nullptr);
        if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), envp.data()) != 0) {
            pid_ = -1;
        }
        posix_spawn_file_actions_destroy(&actions);
        ::close(out[1]);
        fd_ = out[0];
    }
    ~Process() {
        if (running()) {
            signal(SIGKILL);
            wait_exit(std::chrono::seconds(5));
        }
        if (fd_ >= 0) ::close(fd_);
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    [[nodiscard]] pid_t pid() const noexcept { return pid_; }
    [[nodiscard]] bool running() const noexcept { return pid_ > 0 && !status_; }

    /// The next line read, or nothing by the deadline (or at end of output). A timeout of 0
    /// takes only what was written already.
    std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
                std::string line = buffer_.substr(0, nl);
                buffer_.erase(0, nl + 1);
                return line;
            }
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                deadline - std::chrono::steady_clock::now());
            if (fd_ < 0) return std::nullopt;
            pollfd p{fd_, POLLIN, 0};
            const auto wait_ms = std::max<std::chrono::milliseconds::rep>(0, left.count());
            if (::poll(&p, 1, static_cast<int>(wait_ms)) <= 0) {
                if (left.count() <= 0) return std::nullopt;
                continue;
            }
            char chunk[4096];
            const ssize_t n = ::read(fd_, chunk, sizeof chunk);
            if (n <= 0) return std::nullopt;
            buffer_.append(chunk, static_cast<std::size_t>(n));
        }
    }

    /// Signals the child unless it has been reaped: its PID may be another process's by then.
    void signal(int signo) const {
        if (running()) ::kill(pid_, signo);
    }

    /// Exit status (as waitpid gives it) if the process ended by the deadline.
    std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
        if (status_) return status_;
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < deadline) {
            int st = 0;
            const pid_t r = ::waitpid(pid_, &st, WNOHANG);
            if (r == pid_) {
                status_ = st;
                return status_;
            }
            ::usleep(2000);  // polling the child's state, not waiting for an event
        }
        return std::nullopt;
    }

private:
    pid_t pid_ = -1;
    int fd_ = -1;
    std::string buffer_;
    std::optional<int> status_;
};

}  // namespace wake::testing
