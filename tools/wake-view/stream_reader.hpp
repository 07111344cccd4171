// wake-view's connection to the daemon, on a thread of its own: connects (and connects again,
// with backoff, whenever the daemon goes away), subscribes in births mode and queues every
// message for the render thread, which takes them once a frame.
//
// The queue is bounded: a render thread that falls behind by more than `max_queued` messages
// (a window minimised, a slow software renderer) gets nothing it could not use; the reader
// drops what is queued and subscribes again on a fresh connection, and the daemon starts it
// from a live set.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/viewer.hpp"
#include "stream/stream_uri.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::view {

using render::Incoming;

struct ReaderOptions {
    /// BIRTH_ENCODING_QUANTIZED at this resolution; 0: FLOAT32.
    float resolution_m = 0.02F;
    std::size_t max_queued = 600;
};

class StreamReader : public render::MessageSource {
public:
    StreamReader(stream::StreamUri uri, ReaderOptions options);
    ~StreamReader() override;
    StreamReader(const StreamReader&) = delete;
    StreamReader& operator=(const StreamReader&) = delete;

    /// Moves what arrived since the last call onto the end of `out`.
    void take(std::vector<Incoming>& out) override;
    [[nodiscard]] bool connected() const override { return connected_.load(); }
    /// "connecting…", "connected", or why the last attempt failed.
    [[nodiscard]] std::string state() const override;
    [[nodiscard]] std::uint64_t bytes_received() const override { return bytes_.load(); }
    [[nodiscard]] std::uint64_t overflows() const override { return overflows_.load(); }

private:
    void run();
    void set_state(std::string s);

    stream::StreamUri uri_;
    ReaderOptions options_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> connected_{false};
    std::atomic<std::uint64_t> bytes_{0};
    std::atomic<std::uint64_t> overflows_{0};
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Incoming> queue_;
    std::string state_ = "connecting…";
    std::thread thread_;
};

}  // namespace wake::view
