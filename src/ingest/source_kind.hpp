// The one place a kind of feed plugs in: URI schemes → source kinds.
//
// A feed is named by a URI (`udp://HOST:PORT` today; `can://IFNAME`, `candump:PATH`,
// `file:PATH`, `modbus-tcp://…` beside it). Each kind checks its own URIs, reads its own keys of
// the configuration's `[source."URI"]` table (the keys every source has, such as priority and
// own_key, are the daemon's: daemon/daemon_config.cpp) and makes its Source. The daemon knows
// sources only as `Source`; adding a kind means adding it to source_kinds() in
// source_kind.cpp, not editing the daemon.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>
#include <asio/any_io_executor.hpp>

#include "common/setup_error.hpp"
#include "ingest/source.hpp"

namespace wake::config {
class TableReader;
}  // namespace wake::config

namespace wake::ingest {

/// A kind's own options (what it read from `[source."URI"]`, or its defaults).
struct SourceOptions {
    virtual ~SourceOptions() = default;
};

/// The whole configuration a source is read from, for what a kind keeps outside its sources'
/// tables (the Modbus register maps, `[modbus.map.NAME]`); `document` is null when there is no
/// configuration file.
struct ConfigDocument {
    std::shared_ptr<const toml::table> document;
    std::string file;
};

/// What a kind reads a source's options from: its URI, its `[source."URI"]` table (null when it
/// has none) and the configuration around it.
struct SourceSetting {
    std::string_view uri;
    config::TableReader* table = nullptr;
    const ConfigDocument* config = nullptr;
};

/// What a source is made with: the executor of its receive thread (its callbacks run there),
/// where its observations go, and the daemon's simulation clock.
struct SourceContext {
    asio::any_io_executor executor;
    ObservationSink sink;
    Clock clock;
    /// Played by the daemon's log clock (Source::advance_to), where the kind can be.
    bool stepped = false;
};

class SourceKind {
public:
    virtual ~SourceKind() = default;
    /// The URI scheme it serves ("udp") and the form of its URIs, for messages
    /// ("udp://HOST:PORT").
    [[nodiscard]] virtual std::string_view scheme() const noexcept = 0;
    [[nodiscard]] virtual std::string_view form() const noexcept = 0;
    /// Success if `uri` (of this scheme) is one this kind can open, else the problem.
    [[nodiscard]] virtual common::SetupResult<> check_uri(std::string_view uri) const = 0;
    /// Its keys of `[source."URI"]`, read through `setting.table` (which rejects, with
    /// file:line: key: problem, keys that nobody reads once the daemon has read its own), or its
    /// defaults when that is null (a source given on the command line, or without a table);
    /// what the URI refers to elsewhere in the configuration (a register map) is looked up in
    /// `setting.config`. The error is `file:line: key: problem` for a problem in the table, the
    /// bare problem for a URI that refers to what is not there ("no register map \"bridge\"").
    [[nodiscard]] virtual common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const = 0;
    /// Top-level keys of the configuration this kind owns ("modbus"), and their check: every
    /// problem in them is a start-up error whether a source uses them or not.
    [[nodiscard]] virtual std::span<const std::string_view> sections() const noexcept { return {}; }
    [[nodiscard]] virtual common::SetupResult<> check_sections(
        const ConfigDocument& /*config*/) const {
        return {};
    }
    /// A stopped source for `uri`, with options this kind's read_options made.
    [[nodiscard]] virtual std::unique_ptr<Source> make(const std::string& uri,
                                                       const SourceOptions& options,
                                                       SourceContext context) const = 0;
};

/// Every kind there is: the module's own (source_kind.cpp), then those registered.
[[nodiscard]] std::vector<const SourceKind*> source_kinds();
/// Adds a kind that lives outside this module (a test's), before the configuration is read;
/// false if its scheme is taken.
bool register_source_kind(const SourceKind* kind);

/// The kind of `uri`, by its scheme, with the URI checked; the problem ("unsupported scheme
/// 'tcp' (sources are udp://HOST:PORT, …)" or the kind's own) if none takes it.
[[nodiscard]] common::SetupResult<const SourceKind*> find_source_kind(std::string_view uri);

}  // namespace wake::ingest
