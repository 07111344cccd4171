// A blocking WebSocket client for the web port's tests: websocketpp's client (the same
// library as the server's, an independent side of the protocol: it masks what it sends and
// checks the handshake's accept key) over a plain loopback socket. Compiled as C++17, as
// websocketpp 0.8.2 must be (src/web/ws_engine.hpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace wake::testing {

class WsClient {
public:
    struct Options {
        std::string path = "/stream";
        std::string host;    ///< Host header's name; empty: 127.0.0.1
        std::string origin;  ///< Origin header; empty: none
    };
    /// Connects to 127.0.0.1:`port` and completes the handshake within `timeout`: null if it
    /// was refused or failed, with the HTTP status (0: no response) in `status`.
    static std::unique_ptr<WsClient> connect(std::uint16_t port, const Options& options,
                                             std::chrono::milliseconds timeout, int& status);
    ~WsClient();
    WsClient(const WsClient&) = delete;
    WsClient& operator=(const WsClient&) = delete;

    /// One binary message.
    bool send(const std::string& payload);
    /// Raw bytes on the socket, past the protocol (garbage for the server).
    bool send_raw(const std::string& bytes);
    /// The same, giving up (false) when the socket takes nothing for `timeout` (the peer
    /// stopped reading).
    bool send_raw_for(const std::string& bytes, std::chrono::milliseconds timeout);
    /// The next message's payload within `timeout`; none on timeout or once closed.
    std::optional<std::string> receive(std::chrono::milliseconds timeout);
    /// Whether the server closed the connection (seen by a receive).
    [[nodiscard]] bool closed() const noexcept;

private:
    struct Impl;
    explicit WsClient(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::testing
