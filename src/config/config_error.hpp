// A configuration problem, reported as `file:line: key: problem` (house style: configuration
// errors stop start-up before anything opens, with a message that points at the line).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace wake::config {

class ConfigError : public std::runtime_error {
public:
    /// What kind of problem, for counting failed reloads by reason.
    enum class Kind : std::uint8_t {
        unreadable,  ///< the file cannot be opened or read
        syntax,      ///< it is not TOML
        invalid,     ///< TOML, but a key, value or table is refused
    };

    ConfigError(const std::string& file, std::uint32_t line, const std::string& key,
                const std::string& problem, Kind kind = Kind::invalid)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " + key + ": " + problem),
          line_(line),
          kind_(kind) {}
    [[nodiscard]] std::uint32_t line() const noexcept { return line_; }
    [[nodiscard]] Kind kind() const noexcept { return kind_; }

private:
    std::uint32_t line_;
    Kind kind_;
};

/// The kind as a snake_case word, for metric labels.
[[nodiscard]] constexpr const char* kind_name(ConfigError::Kind k) noexcept {
    switch (k) {
        case ConfigError::Kind::unreadable:
            return "unreadable";
        case ConfigError::Kind::syntax:
            return "syntax";
        case ConfigError::Kind::invalid:
            return "invalid";
    }
    return "invalid";
}

}  // namespace wake::config
