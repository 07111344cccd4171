// SIGINT and SIGTERM as a request to stop, for the tools' loops: the handler only sets a flag
// (lock-free, as a handler may touch nothing else), which the loop reads. Header-only.
#pragma once

#include <atomic>
#include <csignal>

namespace wake::common {

/// Set once SIGINT or SIGTERM arrived, after install_stop_handlers().
inline std::atomic<bool>& stop_requested() noexcept {
    static std::atomic<bool> flag{false};
    return flag;
}
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free");

namespace detail {
extern "C" inline void on_stop_signal(int /*signal*/) {
    stop_requested().store(true);
}
}  // namespace detail

/// SIGINT and SIGTERM set stop_requested() instead of ending the process.
inline void install_stop_handlers() {
    (void)stop_requested();  // the flag exists before a signal can reach the handler
    struct sigaction action {};
    action.sa_handler = detail::on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

}  // namespace wake::common
