// The one place a kind of output plugs in: URI schemes → output kinds, as ingest/source_kind.hpp
// is for sources.
//
// An output is named by a URI (`tcp://HOST:PORT`, the stream server; `view:`, the daemon's own
// window). Each kind checks its URIs, reads its keys of `[output."URI"]` and makes its Output.
// The kinds built into the stream module are in output_kinds() (output_kind.cpp); a kind that
// lives above it (the view, in render) or in a test registers itself with
// register_output_kind() before the configuration is read. The daemon knows outputs only as
// `Output`.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <asio/any_io_executor.hpp>

#include "common/setup_error.hpp"
#include "net/log_sink.hpp"
#include "stream/output.hpp"
#include "stream/stream_server.hpp"

namespace wake::config {
class TableReader;
}  // namespace wake::config

namespace wake::stream {

/// A kind's own options (what it read from `[output."URI"]`, or its defaults).
struct OutputOptions {
    virtual ~OutputOptions() = default;
};

/// What an output is made with: the tick's executor (every call of Output comes from there,
/// and its handlers must run there too) and the daemon's logger.
struct OutputContext {
    asio::any_io_executor executor;
    net::LogSink log;
    /// The stream port's limits (the configuration's stream_* keys), for any output that
    /// serves clients the same way (the web port).
    StreamServerOptions stream_limits{};
};

class OutputKind {
public:
    virtual ~OutputKind() = default;
    /// The URI scheme it serves ("tcp") and the form of its URIs, for messages
    /// ("tcp://HOST:PORT").
    [[nodiscard]] virtual std::string_view scheme() const noexcept = 0;
    [[nodiscard]] virtual std::string_view form() const noexcept = 0;
    /// Success if `uri` (of this scheme) is one this kind can open, else the problem.
    [[nodiscard]] virtual common::SetupResult<> check_uri(std::string_view uri) const = 0;
    /// Its keys of `[output."URI"]` through `table` (null: none; its defaults); the error is
    /// `file:line: key: problem`.
    [[nodiscard]] virtual common::SetupResult<std::shared_ptr<const OutputOptions>> read_options(
        config::TableReader* table) const = 0;
    /// A stopped output for `uri`, with options this kind's read_options made.
    [[nodiscard]] virtual std::unique_ptr<Output> make(const std::string& uri,
                                                       const OutputOptions& options,
                                                       OutputContext context) const = 0;
};

/// Every kind there is: the stream module's, then those registered, in that order.
[[nodiscard]] std::vector<const OutputKind*> output_kinds();
/// Adds a kind (which outlives every use); one of a scheme already taken replaces nothing and
/// is refused (false).
bool register_output_kind(const OutputKind* kind);
/// The kind of `uri`, by its scheme, with the URI checked; the problem ("unsupported scheme
/// 'dds' (outputs are tcp://HOST:PORT, …)" or the kind's own) if none takes it.
[[nodiscard]] common::SetupResult<const OutputKind*> find_output_kind(std::string_view uri);

}  // namespace wake::stream
