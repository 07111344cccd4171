// A thread of its own for a source's I/O: an io_context that only receives and decodes.
//
// The tick's thread runs the model, the tracker, the stream and the metrics; a source on it
// waits whenever a tick is long. Here the source's sockets are served by their own
// io_context, run by one thread, and what they decode goes to an ObservationQueue for the tick
// to take. Signals are blocked on this thread, so SIGINT, SIGTERM and SIGHUP reach the daemon's
// own (asio's signal_set) and never interrupt a receive.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

#include <asio/any_io_executor.hpp>
#include <asio/executor_work_guard.hpp>
#include <asio/io_context.hpp>

namespace wake::ingest {

class ReceiveThread {
public:
    /// `name` names the thread for ps and top (at most 15 characters are kept).
    explicit ReceiveThread(std::string name);
    /// Stops and joins it.
    ~ReceiveThread();
    ReceiveThread(const ReceiveThread&) = delete;
    ReceiveThread& operator=(const ReceiveThread&) = delete;

    /// Where the sources it serves open their sockets and wait (before start() or after).
    [[nodiscard]] asio::any_io_executor executor() noexcept { return io_.get_executor(); }
    /// Starts the thread; the io_context runs until stop(), idle or not.
    void start();
    /// Ends the run (a handler under way finishes first) and joins the thread. Afterwards the
    /// sources' sockets may be closed from the calling thread. Idempotent.
    void stop() noexcept;

    /// The thread, once started, to set its scheduling.
    [[nodiscard]] std::thread::native_handle_type native_handle() {
        return thread_.native_handle();
    }

    /// Exceptions a handler let out (each is caught here and the loop resumed): bugs and
    /// allocation failures only, as sources count their faults themselves.
    [[nodiscard]] std::uint64_t handler_exceptions() const noexcept {
        return handler_exceptions_.load(std::memory_order_relaxed);
    }

private:
    void run() noexcept;

    std::string name_;
    asio::io_context io_{1};
    std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work_;
    std::thread thread_;
    std::atomic<std::uint64_t> handler_exceptions_{0};
};

}  // namespace wake::ingest
