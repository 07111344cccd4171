// The web port as an output (http://HOST:PORT, config `outputs` or waked --web): the viewer
// page and its assets (assets.hpp), the births stream over a WebSocket at /stream (the stream
// server's connections over web_transport.hpp: the same wake.v1 messages, subscription, drops,
// live sets, caps and deadlines as the stream port), and a small JSON API for scripts:
//   /api/fleet    the tick's FleetState, protobuf's JSON mapping, answered at the next tick;
//   /api/sources  each source's state and counts, from the metrics;
//   /api/metrics  every metric family, as JSON.
// Only GET (and HEAD) of those paths and the assets are served; anything else is 404 or 405.
// A request whose Host is not an address, localhost or a name in `allowed_hosts` is refused
// (421), which keeps a page of another site from reaching the port by DNS rebinding; a
// request or handshake with an Origin other than the page's own (http:// or https:// and its Host,
// or one of `allowed_origins`)
// is refused (403). docs/viewer.md, "In a browser", has the user's view.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stream/output_kind.hpp"
#include "stream/stream_server.hpp"

namespace wake::web {

struct WebOutputOptions final : stream::OutputOptions {
    /// Origins besides the page's own that may open the stream or read the API
    /// ("http://instructor.local:8080").
    std::vector<std::string> allowed_origins;
    /// Host names besides addresses and localhost that requests may name (the name the
    /// users type in their browser).
    std::vector<std::string> allowed_hosts;
};

class WebSite;

class WebOutput final : public stream::Output {
public:
    WebOutput(std::string uri, const WebOutputOptions& options, stream::OutputContext context);
    ~WebOutput() override;
    [[nodiscard]] common::SetupResult<> start() override;
    void stop() noexcept override;
    [[nodiscard]] std::string bound_uri() const override;
    [[nodiscard]] bool active() const noexcept override;
    [[nodiscard]] stream::SnapshotContent publish_fleet(const stream::Snapshot& snap) override;
    void publish_particles(const stream::Snapshot& snap) override;
    [[nodiscard]] std::vector<stream::FrameRequest> take_frame_requests() override;
    void deliver_frames(const std::vector<stream::FrameRequest>& requests,
                        const std::vector<stream::SharedBytes>& frames) override;
    void add_metrics(metrics::Registry& registry) const override;

private:
    std::string uri_;
    std::shared_ptr<WebSite> site_;
    std::unique_ptr<stream::StreamServer> server_;
};

/// http://HOST:PORT, a listening address (a port of 0: the kernel's choice); keys of
/// `[output."http://…"]`: allowed_origins, allowed_hosts (arrays of strings).
[[nodiscard]] const stream::OutputKind& web_output_kind();

}  // namespace wake::web
