// wake-view reading a DDS domain (dds://DOMAIN[?partition=NAME]) instead of a daemon's stream:
// the client library's DdsFeed, on a thread of its own, turns the domain's samples into the
// births stream's messages, which the render thread takes as it takes a stream's. Whichever
// waked publishes there (one, a standby pair, shards), the view draws one fleet.
//
// The queue is bounded as the stream reader's is: a render thread that falls behind by more
// than `max_queued` messages gets nothing it could not use; the reader drops what is queued and
// opens the feed again, which starts from the domain's live sets.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds_uri.hpp"
#include "render/viewer.hpp"

namespace wake::view {

class DdsReader : public render::MessageSource {
public:
    DdsReader(dds::DdsUri uri, std::size_t max_queued);
    ~DdsReader() override;
    DdsReader(const DdsReader&) = delete;
    DdsReader& operator=(const DdsReader&) = delete;

    void take(std::vector<render::Incoming>& out) override;
    /// A publisher is matched.
    [[nodiscard]] bool connected() const override { return connected_.load(); }
    [[nodiscard]] std::string state() const override;
    /// What the samples taken held (DdsFeed::Stats::payload_bytes).
    [[nodiscard]] std::uint64_t bytes_received() const override { return bytes_.load(); }
    [[nodiscard]] std::uint64_t overflows() const override { return overflows_.load(); }

private:
    void run();
    void set_state(std::string s);

    dds::DdsUri uri_;
    std::size_t max_queued_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> connected_{false};
    std::atomic<std::uint64_t> overflows_{0};
    std::atomic<std::uint64_t> bytes_{0};
    std::uint64_t bytes_before_ = 0;  // earlier feeds' (the thread's own)
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<render::Incoming> queue_;
    std::string state_ = "joining…";
    std::thread thread_;
};

}  // namespace wake::view
