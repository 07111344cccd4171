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
    /// Over: refused (the HTTP status), closed by either side, or a protocol error, such as a
    /// message over the limit (`too_big`). Nothing more is written after it.
    std::function<void(const std::string& why, int http_status, bool too_big)> closed;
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
    /// Starts the closing handshake (going away).
    void close();
    [[nodiscard]] bool open() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::web
