// Strict reading of one TOML table into typed fields: every key must be known, every value of
// the right type and range, or an error names the file, line and key. Shared by the
// vessel-class, scenario and Modbus map loaders, the daemon's configuration and the source kinds.
//
// A TableReader records the first problem it meets and from then on reads nothing more, so a
// chain of reads (`r.number(…).text(…)`) stays one expression without a check after each link;
// finish() hands that first problem back (or the first unknown key) as a SetupResult, and
// fail() records a problem of the caller's own and returns it for the caller to return. Nothing
// here throws: a configuration problem is a common::SetupError like every other setup path's.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_error.hpp"

namespace wake::config {

class TableReader {
public:
    /// `path` names the table in messages ("class.tug.bow"); `file` the source file.
    TableReader(const toml::table& table, std::string file, std::string path);

    // Every read below does nothing once a problem is recorded: the first problem wins, and
    // an output is written only by a read that succeeded.

    /// A number; the stored value is the file's value times `scale` (deg → rad, say).
    /// `min`/`max` bound the file's value.
    TableReader& number(std::string_view key, double& out, double min, double max,
                        double scale = 1.0);
    TableReader& count(std::string_view key, std::uint32_t& out, std::uint32_t min,
                       std::uint32_t max);
    TableReader& text(std::string_view key, std::string& out);
    /// An array of strings.
    TableReader& texts(std::string_view key, std::vector<std::string>& out);
    /// true or false.
    TableReader& flag(std::string_view key, bool& out);
    TableReader& choice(std::string_view key, const std::vector<std::string_view>& allowed,
                        std::function<void(std::size_t)> set);
    /// A sub-table, handled by `read` (with the sub-table's path for messages); absent is fine.
    /// A problem `read` returns becomes this reader's first problem.
    TableReader& table(
        std::string_view key,
        const std::function<SetupResult<>(const toml::table&, const std::string&)>& read);
    /// Marks a key as handled elsewhere (arrays of tables, say).
    TableReader& known(std::string_view key);
    /// The first problem recorded, else the first key nobody asked for. Call last.
    [[nodiscard]] SetupResult<> finish();

    /// Records `key: problem` at the key's line and returns it, for `return r.fail(…);`. Where
    /// a problem is recorded already, that first one stays and is what is returned.
    [[nodiscard]] SetupError fail(std::string_view key, const std::string& problem);
    /// Records a problem found elsewhere (a sub-reader's, a source kind's) as fail() does.
    [[nodiscard]] SetupError fail(SetupError problem);
    /// The first problem so far, or success; unlike finish(), no check of unknown keys.
    [[nodiscard]] SetupResult<> status() const;
    [[nodiscard]] bool failed() const noexcept { return problem_.has_value(); }

    [[nodiscard]] std::uint32_t line_of(std::string_view key) const;
    [[nodiscard]] bool has(std::string_view key) const { return table_.contains(key); }
    [[nodiscard]] const std::string& file() const noexcept { return file_; }
    [[nodiscard]] std::string key_path(std::string_view key) const;

private:
    const toml::table& table_;
    std::string file_;
    std::string path_;
    std::vector<std::string> seen_;
    std::optional<SetupError> problem_;
};

/// Parses a TOML file: the document, or why not (Kind::unreadable, Kind::syntax).
[[nodiscard]] SetupResult<toml::table> parse_file(const std::string& file);

}  // namespace wake::config
