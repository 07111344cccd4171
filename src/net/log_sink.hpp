// Where a network component's log lines go: the daemon plugs its logger in, a test a vector,
// so that no server needs a logging library or a global logger of its own.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

namespace wake::net {

enum class LogLevel : std::uint8_t { debug, info, warn };
/// May be empty: then nothing is logged.
using LogSink = std::function<void(LogLevel, std::string_view)>;

}  // namespace wake::net
