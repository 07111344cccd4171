// The client's side of one WebSocket, bytes in and bytes out, with no socket of its own:
// websocketpp's client (the same library and iostream transport as ws_engine.hpp's server) makes
// the opening handshake and checks its answer, masks what it sends, unframes what comes, and
// answers pings and closes, while the caller moves the bytes on its own socket (plain or TLS).
// For the sources that read a peer's WebSocket (signalk://). C++17 inside, as ws_engine.hpp.
//
// Every callback runs inside start(), feed(), eof(), send_text() or close(), on the caller's
// thread; none may destroy the engine.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace wake::web {

struct WsClientCallbacks {
    /// Bytes for the socket, in order.
    std::function<void(const char* data, std::size_t size)> output;
    /// The handshake was answered with 101 and checked.
    std::function<void()> opened;
    /// A message's payload (text or binary).
    std::function<void(std::string payload)> message;
    /// Over: refused (`http_status`, 0 if no answer came), closed by either side, or a protocol
    /// error of the peer's, which closes it from this side with an RFC 6455 §7.4.1 code
    /// (`local_close_code`: 1009 a message over the limit, 1007 a text message that is not
    /// UTF-8, 1002 frames that break the protocol; 0 when it was not this side that closed).
    /// Nothing more is written after it.
    std::function<void(const std::string& why, int http_status, int local_close_code)> closed;
};

class WsClientEngine {
public:
    /// `max_message_bytes`: a larger incoming message closes the connection (too_big).
    WsClientEngine(WsClientCallbacks callbacks, std::size_t max_message_bytes);
    ~WsClientEngine();
    WsClientEngine(const WsClientEngine&) = delete;
    WsClientEngine& operator=(const WsClientEngine&) = delete;

    /// Writes the handshake for `uri` (ws://HOST[:PORT]/PATH?QUERY; wss:// the same, the TLS
    /// being the caller's) with `headers` added; false if the URI does not parse.
    bool start(const std::string& uri,
               const std::vector<std::pair<std::string, std::string>>& headers);
    /// Bytes from the socket; how many it took.
    std::size_t feed(const char* data, std::size_t size);
    /// The socket's end.
    void eof();
    /// A text message (false if the connection is not open).
    bool send_text(const std::string& text);
    /// A ping (its pong, or anything else the peer sends, shows it is there).
    void ping();
    /// Starts the closing handshake (going away).
    void close();
    [[nodiscard]] bool open() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::web
