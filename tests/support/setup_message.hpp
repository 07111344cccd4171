// The message of a failed setup step, or "" when it succeeded: what the table-driven tests of
// URIs, options and configuration compare with the text a user reads (common/setup_error.hpp).
#pragma once

#include <string>

#include "common/setup_error.hpp"

namespace wake::testing {

template <class T>
[[nodiscard]] std::string setup_message(const common::SetupResult<T>& r) {
    return r.has_value() ? std::string{} : r.error().message;
}

}  // namespace wake::testing
