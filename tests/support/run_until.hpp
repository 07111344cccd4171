// Driving an in-process io_context until a condition holds or a deadline passes: the tests of
// the servers run servers and clients on one context and wait on what they count, not sleeps.
#pragma once

#include <chrono>

#include <asio/io_context.hpp>

namespace wake::testing {

/// Runs `io` until `done()` or `timeout`; returns done().
template <class Done>
bool run_until(asio::io_context& io, Done&& done,
               std::chrono::steady_clock::duration timeout = std::chrono::seconds{5}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done() && std::chrono::steady_clock::now() < deadline) {
        if (io.stopped()) io.restart();
        io.run_one_for(std::chrono::milliseconds{10});
    }
    return done();
}

}  // namespace wake::testing
