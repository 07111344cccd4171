// wake-view's stream thread; see stream_reader.hpp.
#include "stream_reader.hpp"

#include <asio/io_context.hpp>

#include <algorithm>

#include "stream/stream_client.hpp"

namespace wake::view {

using namespace std::chrono_literals;

StreamReader::StreamReader(stream::StreamUri uri, ReaderOptions options)
    : uri_(std::move(uri)), options_(options), thread_([this] { run(); }) {}

StreamReader::~StreamReader() {
    stop_ = true;
    wake_.notify_all();
    thread_.join();
}

void StreamReader::take(std::vector<Incoming>& out) {
    const std::lock_guard lock{mutex_};
    for (Incoming& in : queue_) out.push_back(std::move(in));
    queue_.clear();
}

std::string StreamReader::state() const {
    const std::lock_guard lock{mutex_};
    return state_;
}

void StreamReader::set_state(std::string s) {
    const std::lock_guard lock{mutex_};
    state_ = std::move(s);
}

void StreamReader::run() {
    std::uint64_t connection = 0;
    auto backoff = 100ms;
    while (!stop_) {
        asio::io_context io;
        stream::StreamClientOptions client_options;
        client_options.receive_buffer_bytes = 4 << 20;
        stream::StreamClient client{io, client_options};
        if (const std::error_code ec = client.connect(uri_, 2s)) {
            set_state("connecting… (" + uri_.to_string() + ": " + ec.message() + ")");
            std::unique_lock lock{mutex_};
            wake_.wait_for(lock, backoff, [&] { return stop_.load(); });
            backoff = std::min(backoff * 2, std::chrono::milliseconds{2000});
            continue;
        }
        v1::Subscribe subscribe;
        subscribe.set_include_particles(true);
        subscribe.set_mode(v1::MODE_BIRTHS);
        subscribe.set_max_rate_hz(0.0);
        if (options_.resolution_m > 0.0F) {
            subscribe.set_encoding(v1::ENCODING_INT16);
            subscribe.set_resolution_m(options_.resolution_m);
        } else {
            subscribe.set_encoding(v1::ENCODING_FLOAT32);
        }
        if (const std::error_code ec = client.subscribe(subscribe, 2s)) {
            set_state("connecting… (subscribe: " + ec.message() + ")");
            continue;
        }
        ++connection;
        backoff = 100ms;
        connected_ = true;
        set_state("connected");
        std::uint64_t counted = 0;
        while (!stop_) {
            Incoming in;
            const std::error_code ec = client.read(in.message, 250ms);
            bytes_ += client.bytes_received() - counted;
            counted = client.bytes_received();
            if (ec == asio::error::timed_out) continue;
            if (ec) {
                set_state("connecting… (" + uri_.to_string() + " closed: " + ec.message() + ")");
                break;
            }
            in.connection = connection;
            in.arrived = std::chrono::steady_clock::now();
            const std::lock_guard lock{mutex_};
            if (queue_.size() >= options_.max_queued) {
                // The renderer is too far behind: start again from a live set.
                queue_.clear();
                ++overflows_;
                state_ = "connecting… (the viewer fell behind the stream)";
                break;
            }
            queue_.push_back(std::move(in));
        }
        connected_ = false;
        client.close();
    }
}

}  // namespace wake::view
