// Log lines about what peers do, bounded whatever they do.
//
// A line per garbage message or refused connection lets any peer write the daemon's log at
// the rate it can send (libprotobuf's one ERROR per invalid UTF-8 string made 2.1 MB of log in
// 0.5 s). A LogLimiter admits at most `lines` lines per `interval`; the rest are only counted,
// and the first line admitted after a suppression says how many were left out, so the log
// stays an honest summary. Header-only; the caller gives the time, so tests need no clock.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace wake::stream {

class LogLimiter {
public:
    using Clock = std::chrono::steady_clock;

    LogLimiter(std::size_t lines, Clock::duration interval) noexcept
        : lines_(lines), interval_(interval) {}

    /// True if a line may be written at `now`; false counts it as suppressed.
    [[nodiscard]] bool admit(Clock::time_point now = Clock::now()) noexcept {
        if (!started_ || now - window_start_ >= interval_) {
            started_ = true;
            window_start_ = now;
            admitted_ = 0;
        }
        if (admitted_ < lines_) {
            ++admitted_;
            return true;
        }
        ++suppressed_;
        ++suppressed_total_;
        return false;
    }

    /// Lines suppressed since the last call, then reset: say so in the next line written.
    [[nodiscard]] std::uint64_t take_suppressed() noexcept {
        const std::uint64_t n = suppressed_;
        suppressed_ = 0;
        return n;
    }

    /// " (12 similar lines suppressed)" or "" — to append to an admitted line.
    [[nodiscard]] std::string suppressed_note() {
        const std::uint64_t n = take_suppressed();
        return n == 0 ? std::string{}
                      : " (" + std::to_string(n) + " similar line(s) suppressed before this)";
    }

    [[nodiscard]] std::uint64_t suppressed_total() const noexcept { return suppressed_total_; }

private:
    std::size_t lines_;
    Clock::duration interval_;
    Clock::time_point window_start_{};
    bool started_ = false;
    std::size_t admitted_ = 0;
    std::uint64_t suppressed_ = 0;
    std::uint64_t suppressed_total_ = 0;
};

}  // namespace wake::stream
