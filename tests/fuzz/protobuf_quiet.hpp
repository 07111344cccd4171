// Silences libprotobuf's log in the fuzz targets that parse protobuf: it writes a line per
// invalid UTF-8 string it parses, and at fuzzing rates that is most of the run's time. waked
// rate-limits these lines instead (daemon/protobuf_log.hpp). Including this header is enough.
#pragma once

#include <google/protobuf/stubs/logging.h>

namespace wake::fuzz {

inline const bool protobuf_log_silenced = [] {
    google::protobuf::SetLogHandler(nullptr);
    return true;
}();

}  // namespace wake::fuzz
