// Telling a service manager where waked stands: ready, reloading, stopping.
//
// Under systemd (Type=notify, packaging/systemd/waked.service) the manager counts the service
// as started only when told READY=1, so `systemctl start waked` and the units ordered after it
// wait for the sockets to be open, not merely for the process to exist; RELOADING=1 … READY=1
// brackets a SIGHUP, and STOPPING=1 tells it the exit under way is wanted. The manager passes
// its socket in NOTIFY_SOCKET; without it (started by hand, by a test, by another supervisor)
// every call here does nothing. Only this file's .cpp includes systemd's headers.
#pragma once

#include <string_view>

namespace wake::daemon {

/// READY=1 with a STATUS= line for `systemctl status` (at start, and after a reload).
void notify_ready(std::string_view status);
/// RELOADING=1, with the MONOTONIC_USEC= that systemd 253's Type=notify-reload wants beside it.
void notify_reloading();
/// STOPPING=1: the exit that follows is asked for (a signal, the log clock's end, the view).
void notify_stopping();

}  // namespace wake::daemon
