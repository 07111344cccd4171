// The service manager's notifications; see service_notify.hpp.
#include "daemon/service_notify.hpp"

#include <systemd/sd-daemon.h>

#include <ctime>
#include <string>

namespace wake::daemon {

namespace {

void notify(const std::string& state) {
    // 0 when NOTIFY_SOCKET is unset, negative when the socket is gone: neither is worth more
    // than the daemon's own log says already, and neither may stop it. The variable is kept
    // (unset_environment 0): each later notification needs it.
    (void)sd_notify(0, state.c_str());
}

}  // namespace

void notify_ready(std::string_view status) {
    std::string state = "READY=1\nSTATUS=";
    // STATUS= ends at its line: a status of several lines would be read as further
    // assignments.
    for (const char c : status) state += c == '\n' ? ' ' : c;
    notify(state);
}

void notify_reloading() {
    timespec now{};
    (void)clock_gettime(CLOCK_MONOTONIC, &now);
    const auto usec = static_cast<unsigned long long>(now.tv_sec) * 1000000ULL +
                      static_cast<unsigned long long>(now.tv_nsec) / 1000ULL;
    notify("RELOADING=1\nMONOTONIC_USEC=" + std::to_string(usec));
}

void notify_stopping() {
    notify("STOPPING=1");
}

}  // namespace wake::daemon
