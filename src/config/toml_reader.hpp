// Strict reading of one TOML table into typed fields: every key must be known, every value of
// the right type and range, or an error names the file, line and key. Shared by the
// vessel-class, scenario and Modbus map loaders, the daemon's configuration and the source kinds.
//
// A TableReader stops at the first problem by throwing ConfigFailure (config_error.hpp): use it
// inside config::guarded(), which hands that problem back as a SetupError; no exception leaves
// the guarded() of a function that returns a SetupResult.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_error.hpp"

namespace wake::config {

class TableReader {
public:
    /// `path` names the table in messages ("class.tug.bow"); `file` the source file.
    TableReader(const toml::table& table, std::string file, std::string path);

    /// A number; the stored value is the file's value times `scale` (deg → rad, say).
    /// `min`/`max` bound the file's value.
    TableReader& number(std::string_view key, double& out, double min, double max,
                        double scale = 1.0);
    TableReader& count(std::string_view key, std::uint32_t& out, std::uint32_t min,
                       std::uint32_t max);
    TableReader& text(std::string_view key, std::string& out);
    /// true or false.
    TableReader& flag(std::string_view key, bool& out);
    TableReader& choice(std::string_view key, const std::vector<std::string_view>& allowed,
                        std::function<void(std::size_t)> set);
    /// A sub-table, handled by `read`; absent is fine.
    TableReader& table(std::string_view key,
                       const std::function<void(const toml::table&, const std::string&)>& read);
    /// Marks a key as handled elsewhere (arrays of tables, say).
    TableReader& known(std::string_view key);
    /// Rejects keys nobody asked for. Call last.
    void finish() const;

    [[noreturn]] void fail(std::string_view key, const std::string& problem) const;
    [[nodiscard]] std::uint32_t line_of(std::string_view key) const;
    [[nodiscard]] bool has(std::string_view key) const { return table_.contains(key); }
    [[nodiscard]] const std::string& file() const noexcept { return file_; }
    [[nodiscard]] std::string key_path(std::string_view key) const;

private:
    const toml::table& table_;
    std::string file_;
    std::string path_;
    std::vector<std::string> seen_;
};

/// Parses a TOML file: the document, or why not (Kind::unreadable, Kind::syntax).
[[nodiscard]] SetupResult<toml::table> parse_file(const std::string& file);

}  // namespace wake::config
