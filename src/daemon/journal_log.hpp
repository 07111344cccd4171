// waked's log lines as the journal wants them when systemd connects stderr to it.
//
// Under systemd a service's stderr is a stream socket into journald, which stamps every line
// with its own time and reads a syslog priority from a `<N>` at its start (sd-daemon(3)).
// spdlog's default format would give every line priority 6 (info), errors included, and a
// second timestamp. So when stderr is that stream, each line goes out as `<N>message`, N from
// its level (error 3, warning 4, info 6, debug 7), and otherwise in spdlog's own format as
// before. systemd says which stream is the journal in JOURNAL_STREAM, `DEVICE:INODE` of the
// socket it gave; comparing it with fstat(2) of fd 2 tells the journal from a file or terminal
// that the service's stderr was redirected to (`waked 2>log` inside a unit, or a test).
//
// spdlog ships a systemd sink (spdlog/sinks/systemd_sink.h), but it writes through
// sd_journal_send(), beside stderr rather than on it: lines written to stderr without spdlog
// (waked's configuration errors, libraries') would then reach the journal by another path and
// out of order with the rest, and a journal-less systemd (or a test) would see nothing. One
// stream with prefixes keeps a single ordered stream and works wherever stderr goes.
#pragma once

#include "net/log_sink.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <spdlog/common.h>

namespace spdlog {
class logger;
}  // namespace spdlog

namespace wake::daemon {

/// Whether `journal_stream` (JOURNAL_STREAM's value) names the file of `device` and `inode`:
/// two decimal numbers and a colon, nothing else.
[[nodiscard]] bool journal_stream_names(std::string_view journal_stream, std::uint64_t device,
                                        std::uint64_t inode) noexcept;
/// Whether fd 2 is the journal stream JOURNAL_STREAM names (false where it is unset).
[[nodiscard]] bool stderr_is_journal() noexcept;
/// The priority prefix the journal reads at a line's start for `level`: "<3>" for error and
/// so on (critical "<2>", trace like debug "<7>").
[[nodiscard]] std::string_view journal_priority(spdlog::level::level_enum level) noexcept;
/// A logger to stderr named `name`: `<N>message` lines where `journal`, spdlog's format (in
/// colour on a terminal) otherwise.
[[nodiscard]] std::shared_ptr<spdlog::logger> make_stderr_logger(const std::string& name,
                                                                 bool journal);

/// A module's log sink (net/log_sink.hpp) into the default logger, at the line's level.
void log_to_spdlog(net::LogLevel level, std::string_view line);

}  // namespace wake::daemon
