// Why setting up failed: a configuration key, a URI, an option, or opening what they name. One
// value type for every such path (configuration loaders, URI parsers, source kinds, tools'
// arguments), returned in a SetupResult and never thrown, so a caller reports it or counts it.
#pragma once

#include <cstdint>
#include <string>
#include <system_error>
#include <utility>

#include "common/result.hpp"

namespace wake::common {

struct SetupError {
    /// What kind of problem, for counting (wake_config_reload_failures_total{reason}); the
    /// order is the metric's, after its "no_file".
    enum class Kind : std::uint8_t {
        unreadable,  ///< what it names cannot be opened or read (a file, a device, a port)
        syntax,      ///< it is not TOML
        invalid,     ///< a key, value, URI or option is refused
    };

    // Implicit from the message, the common case: `return SetupError{"missing host"};`.
    SetupError(std::string text, Kind k = Kind::invalid) : kind(k), message(std::move(text)) {}

    Kind kind;
    std::string message;  ///< what the user reads, `file:line: key: problem` for configuration
};

/// A value, or nothing (T = void), or the SetupError why not.
template <class T = void>
using SetupResult = Result<T, SetupError>;

/// Only whether `r` succeeded, and why not: a check made of a parse.
template <class T>
[[nodiscard]] SetupResult<> checked(SetupResult<T> r) {
    if (!r) return std::move(r).error();
    return {};
}

/// An opening's std::error_code (the operating system's reason: a port in use, no such file or
/// device) as a setup result: success, or an `unreadable` error with the system's message, to
/// which the caller adds what it was opening.
[[nodiscard]] inline SetupResult<> opened(std::error_code ec) {
    if (ec) return SetupError{ec.message(), SetupError::Kind::unreadable};
    return {};
}

/// The kind as a snake_case word, for metric labels.
[[nodiscard]] constexpr const char* kind_name(SetupError::Kind k) noexcept {
    switch (k) {
        case SetupError::Kind::unreadable:
            return "unreadable";
        case SetupError::Kind::syntax:
            return "syntax";
        case SetupError::Kind::invalid:
            return "invalid";
    }
    return "invalid";
}

}  // namespace wake::common
