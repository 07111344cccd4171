// A configuration problem, reported as `file:line: key: problem` (house style: configuration
// errors stop start-up before anything opens, with a message that points at the line), as the
// tree's one setup error, common::SetupError, in a SetupResult.
//
// The strict readers of this module (toml_reader.hpp) record their first problem and return it
// from finish(); a reader's caller returns that SetupError, or a config_error() of its own for a
// place no reader holds (an array's element), up to the public loader. Nothing on these paths
// throws.
#pragma once

#include <cstdint>
#include <string>

#include "common/setup_error.hpp"

namespace wake::config {

using common::SetupError;
using common::SetupResult;

/// `file:line: key: problem`, of kind `kind`; what a reader records, and what a caller returns
/// for a place no TableReader holds (an element of an array, an entry of a table of tables).
[[nodiscard]] inline SetupError config_error(const std::string& file, std::uint32_t line,
                                             const std::string& key, const std::string& problem,
                                             SetupError::Kind kind = SetupError::Kind::invalid) {
    return SetupError{file + ":" + std::to_string(line) + ": " + key + ": " + problem, kind};
}

}  // namespace wake::config
