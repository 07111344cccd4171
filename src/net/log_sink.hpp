// Where a component below the daemon writes its log lines (the servers, the sources, the
// outputs): the daemon plugs its logger in, a test a vector, so that none of them needs a
// logging library or a global logger of its own.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

namespace wake::net {

enum class LogLevel : std::uint8_t { debug, info, warn, error };
/// May be empty: then nothing is logged.
using LogSink = std::function<void(LogLevel, std::string_view)>;

}  // namespace wake::net
