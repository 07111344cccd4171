// A recorded stream as wake-view's source: the messages `wake-tap --births --record FILE` wrote,
// framed as on the socket, played back.
//
// Headless (a screenshot), every message is handed over at once, so the picture is that of the
// recording's last tick, whatever the machine's speed: the deterministic scene of the render
// tests' golden image. In a window, the messages come at the pace of their ticks' simulation
// time, from the first, and the last picture stays.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/setup_error.hpp"
#include "render/viewer.hpp"

namespace wake::view {

class FileSource : public render::MessageSource {
public:
    /// Reads the whole recording, or says why it cannot be played: a file that cannot be read
    /// (kind unreadable), or the message where it stops being a recording (invalid).
    [[nodiscard]] static common::SetupResult<std::unique_ptr<FileSource>> open(
        const std::string& path, bool all_at_once);
    [[nodiscard]] std::size_t messages() const noexcept { return messages_.size(); }

    void take(std::vector<render::Incoming>& out) override;
    [[nodiscard]] bool connected() const override { return true; }
    [[nodiscard]] std::string state() const override;
    [[nodiscard]] std::uint64_t bytes_received() const override { return bytes_; }
    [[nodiscard]] std::uint64_t overflows() const override { return 0; }

private:
    FileSource(std::string path, bool all_at_once)
        : path_(std::move(path)), all_at_once_(all_at_once) {}

    std::string path_;
    bool all_at_once_;
    std::vector<v1::ServerMessage> messages_;
    std::size_t next_ = 0;
    std::uint64_t bytes_ = 0;
    std::chrono::steady_clock::time_point started_{};
    double first_time_s_ = 0.0;
};

}  // namespace wake::view
