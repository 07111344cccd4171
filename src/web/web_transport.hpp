// The web port's connections: HTTP requests and the WebSocket births stream on one socket, as a
// stream::ClientTransport, so that the stream server's connection (its subscription, queue,
// drops, live sets, deadlines and caps) serves a browser exactly as it serves a TCP client.
//
// The connection reads and writes the same delimited wake.v1 messages as on the stream port:
// each of its writes goes out as one binary WebSocket message of whole delimited messages (a
// tick's FleetState as soon as it is out, its BirthsFrame when the tick has made it, or both at
// once), and the payloads of the messages the browser sends
// are the bytes it reads. A request that is not a WebSocket handshake is answered by `Site` and
// the connection ends (the stream server counts it as closed by the peer); a handshake refused
// (a foreign Origin, another path) likewise. Until a Subscribe arrives the connection is an
// unsubscribed one, so a request never finished runs into the subscribe deadline and page
// loads take the unsubscribed slots, never a subscribed client's.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>

#include <asio/ip/tcp.hpp>

#include "stream/stream_server.hpp"
#include "web/ws_engine.hpp"

namespace wake::web {

/// What the web port answers besides the stream: plain requests, and whether a handshake is
/// let through (nothing) or refused (the response).
class Site {
public:
    virtual ~Site() = default;
    /// A response, or nothing to answer later through `respond` (the request waits for the
    /// tick). `respond` may be called once, from the executor, while the connection lives.
    using Respond = std::function<void(HttpResponse)>;
    [[nodiscard]] virtual std::optional<HttpResponse> http(const HttpRequest& request,
                                                           Respond respond) = 0;
    [[nodiscard]] virtual std::optional<HttpResponse> upgrade(const HttpRequest& request) = 0;
};

/// Incoming WebSocket messages larger than this close the connection: a Subscribe is a few
/// hundred bytes with a long vessel list.
inline constexpr std::size_t max_web_message_bytes = 64 * 1024;

[[nodiscard]] std::unique_ptr<stream::ClientTransport> web_transport(asio::ip::tcp::socket socket,
                                                                     std::shared_ptr<Site> site);

}  // namespace wake::web
