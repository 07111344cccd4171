// One connection's HTTP and WebSocket protocol, bytes in and bytes out, with no socket of its
// own: websocketpp (Debian's libwebsocketpp-dev, 0.8.2) with its iostream transport, which
// parses the request, answers the upgrade handshake, frames and unframes messages and answers
// pings and closes, while the caller moves the bytes on its own socket (web_transport.hpp).
//
// websocketpp 0.8.2 does not compile as C++20 (its constructors are written as template-ids),
// so ws_engine.cpp alone is compiled as C++17 and this header uses nothing later.
//
// Every callback runs inside feed() or send(), on the caller's thread; none may destroy the
// engine.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wake::web {

/// What the engine tells its owner of a request.
struct HttpRequest {
    std::string method;
    std::string resource;  ///< path and query, as sent ("/api/fleet?x=1")
    std::string host;      ///< the Host header, "" if none
    std::string origin;    ///< the Origin header, "" if none
    bool upgrade = false;  ///< a WebSocket handshake
};

struct HttpResponse {
    int status = 200;
    std::string content_type;
    std::string body;
    std::vector<std::pair<std::string, std::string>> headers;
};

struct WsCallbacks {
    /// Bytes for the socket, in order.
    std::function<void(const char* data, std::size_t size)> output;
    /// A plain request: its response (then the connection is over), or nothing to give it
    /// later with WsEngine::respond.
    std::function<std::optional<HttpResponse>(const HttpRequest&)> http;
    /// A WebSocket handshake: nothing to accept it, or the response that refuses it.
    std::function<std::optional<HttpResponse>(const HttpRequest&)> upgrade;
    /// A message's payload (text or binary).
    std::function<void(std::string payload)> message;
    /// The connection is over (after a plain request's response, a close, a protocol error):
    /// why, for a log line. Nothing more is written after it.
    std::function<void(const std::string& why)> closed;
};

class WsEngine {
public:
    /// `max_message_bytes`: a larger incoming message is a protocol error (closes it).
    WsEngine(WsCallbacks callbacks, std::size_t max_message_bytes);
    ~WsEngine();
    WsEngine(const WsEngine&) = delete;
    WsEngine& operator=(const WsEngine&) = delete;

    /// Starts the connection: it waits for a request.
    void start();
    /// Bytes from the socket; how many it took (fewer when it is not reading: while a response
    /// is being written, or after the end).
    std::size_t feed(const char* data, std::size_t size);
    /// The socket's end: the peer closed it.
    void eof();
    /// The response of a plain request whose `http` callback gave none.
    void respond(const HttpResponse& response);
    /// A binary message (false if the connection is not open for messages).
    bool send(const char* data, std::size_t size);
    /// The header of an unfragmented binary frame of `payload_bytes` from the server (websocketpp's
    /// frame::prepare_header), for a caller that writes the payload itself beside it, straight
    /// from its own buffers; empty if the connection is not open for messages.
    [[nodiscard]] std::string binary_frame_header(std::size_t payload_bytes) const;
    /// Whether the WebSocket is open (after the handshake, before a close).
    [[nodiscard]] bool open() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::web
