// The stream server as an output (tcp://HOST:PORT): the tick's snapshots to every subscribed
// client of the protobuf stream (stream_server.hpp), its full frames built by the tick.
#pragma once

#include <memory>
#include <string>

#include "stream/output_kind.hpp"
#include "stream/stream_server.hpp"

namespace wake::stream {

struct TcpOutputOptions final : OutputOptions {
    StreamServerOptions server;
};

class TcpOutput final : public Output {
public:
    TcpOutput(std::string uri, const TcpOutputOptions& options, OutputContext context);
    [[nodiscard]] common::SetupResult<> start() override;
    void stop() noexcept override;
    [[nodiscard]] std::string bound_uri() const override;
    [[nodiscard]] bool active() const noexcept override { return server_->client_count() > 0; }
    [[nodiscard]] SnapshotContent publish_fleet(const Snapshot& snap) override {
        return server_->publish_fleet(snap);
    }
    void publish_particles(const Snapshot& snap) override { server_->publish_particles(snap); }
    [[nodiscard]] std::vector<FrameRequest> take_frame_requests() override {
        return server_->take_frame_requests();
    }
    void deliver_frames(const std::vector<FrameRequest>& requests,
                        const std::vector<SharedBytes>& frames) override {
        server_->deliver_frames(requests, frames);
    }
    void add_metrics(metrics::Registry& registry) const override;

private:
    std::string uri_;
    std::unique_ptr<StreamServer> server_;
};

/// A stream server's metric families, `prefix` + "_clients" and so on ("wake_stream" for the
/// stream port), `port` naming it in their help ("Stream"); `server` outlives the registry's
/// scrapes.
void add_stream_server_metrics(metrics::Registry& registry, const StreamServer& server,
                               const std::string& prefix, const std::string& port);

/// tcp://HOST:PORT, a listening address (a port of 0: the kernel's choice).
[[nodiscard]] const OutputKind& tcp_output_kind();

}  // namespace wake::stream
