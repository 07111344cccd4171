// wake-view's DDS thread; see dds_reader.hpp.
#include "dds_reader.hpp"

#include <chrono>

#include "dds/dds_feed.hpp"

namespace wake::view {

using namespace std::chrono_literals;

DdsReader::DdsReader(dds::DdsUri uri, std::size_t max_queued)
    : uri_(std::move(uri)), max_queued_(max_queued), thread_([this] { run(); }) {}

DdsReader::~DdsReader() {
    stop_ = true;
    wake_.notify_all();
    thread_.join();
}

void DdsReader::take(std::vector<render::Incoming>& out) {
    const std::lock_guard lock{mutex_};
    for (render::Incoming& in : queue_) out.push_back(std::move(in));
    queue_.clear();
}

std::string DdsReader::state() const {
    const std::lock_guard lock{mutex_};
    return state_;
}

void DdsReader::set_state(std::string s) {
    const std::lock_guard lock{mutex_};
    state_ = std::move(s);
}

void DdsReader::run() {
    std::uint64_t connection = 0;
    while (!stop_) {
        auto opened = dds::DdsFeed::open(uri_);
        if (!opened) {
            set_state("cannot join " + uri_.text + ": " + opened.error().message);
            std::unique_lock lock{mutex_};
            wake_.wait_for(lock, 2s, [&] { return stop_.load(); });
            continue;
        }
        const std::unique_ptr<dds::DdsFeed> feed = std::move(*opened);
        ++connection;
        set_state("waiting for a publisher in " + uri_.text);
        while (!stop_) {
            render::Incoming in;
            const std::error_code ec = feed->read(in.message, 250ms);
            bytes_ = bytes_before_ + feed->stats().payload_bytes;
            const bool matched = feed->matched_publishers() > 0;
            if (matched != connected_.load()) {
                connected_ = matched;
                set_state(matched ? "receiving " + uri_.text
                                  : "waiting for a publisher in " + uri_.text);
            }
            if (ec) continue;  // nothing this while
            in.connection = connection;
            in.arrived = std::chrono::steady_clock::now();
            const std::lock_guard lock{mutex_};
            if (queue_.size() >= max_queued_) {
                // The renderer is too far behind: start again from the live sets.
                queue_.clear();
                ++overflows_;
                state_ = "joining again (the viewer fell behind the domain)";
                break;
            }
            queue_.push_back(std::move(in));
        }
        connected_ = false;
        bytes_before_ += feed->stats().payload_bytes;
    }
}

}  // namespace wake::view
