// Where a module below the daemon writes its log lines: the daemon's logger, handed down as a
// function, so that ingest and stream log through spdlog without linking it. Header-only.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

namespace wake::common {

enum class LogLevel : std::uint8_t { debug, info, warn, error };
/// May be empty: nothing is logged.
using LogSink = std::function<void(LogLevel, std::string_view)>;

}  // namespace wake::common
