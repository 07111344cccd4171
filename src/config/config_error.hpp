// A configuration problem, reported as `file:line: key: problem` (house style: configuration
// errors stop start-up before anything opens, with a message that points at the line), as the
// tree's one setup error, common::SetupError, in a SetupResult.
//
// The strict readers of this module (toml_reader.hpp) stop at the first problem by throwing
// ConfigFailure, which keeps their chained reads (`r.number(…).text(…).finish()`) readable;
// guarded() turns it back into a SetupError. Every public loader of the module, and each
// caller outside it that drives a TableReader (the daemon's configuration, a source kind's
// read_options), reads inside guarded(), so no exception leaves a function that returns a
// SetupResult.
#pragma once

#include <cstdint>
#include <exception>
#include <string>
#include <type_traits>
#include <utility>

#include "common/setup_error.hpp"

namespace wake::config {

using common::SetupError;
using common::SetupResult;

/// `file:line: key: problem`, of kind `kind`.
[[nodiscard]] inline SetupError config_error(const std::string& file, std::uint32_t line,
                                             const std::string& key, const std::string& problem,
                                             SetupError::Kind kind = SetupError::Kind::invalid) {
    return SetupError{file + ":" + std::to_string(line) + ": " + key + ": " + problem, kind};
}

/// The first problem a reader met, on its way to the guarded() around it. Never caught
/// anywhere else.
class ConfigFailure : public std::exception {
public:
    explicit ConfigFailure(SetupError e) : error(std::move(e)) {}
    [[nodiscard]] const char* what() const noexcept override { return error.message.c_str(); }
    SetupError error;
};

/// Stops the reading with `file:line: key: problem`; inside guarded() only.
[[noreturn]] inline void fail_at(const std::string& file, std::uint32_t line,
                                 const std::string& key, const std::string& problem) {
    throw ConfigFailure(config_error(file, line, key, problem));
}

/// The value of `r`, or its error on to the guarded() around; inside guarded() only.
template <class T>
T unwrap(SetupResult<T> r) {
    if (!r) throw ConfigFailure(std::move(r).error());
    if constexpr (!std::is_void_v<T>) return std::move(r).value();
}

/// What `read()` returns, or the problem at which it stopped.
template <class F>
[[nodiscard]] SetupResult<std::invoke_result_t<F&>> guarded(F&& read) {
    try {
        if constexpr (std::is_void_v<std::invoke_result_t<F&>>) {
            read();
            return {};
        } else {
            return read();
        }
    } catch (ConfigFailure& e) {
        return std::move(e.error);
    }
}

}  // namespace wake::config
