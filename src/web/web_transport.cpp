// HTTP and WebSocket connections of the web port; see web_transport.hpp.
#include "web/web_transport.hpp"

#include <algorithm>
#include <cstring>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include <asio/post.hpp>
#include <asio/write.hpp>

namespace wake::web {

namespace {

using Handler = stream::ClientTransport::Handler;

// Bytes read from the socket at once.
constexpr std::size_t read_chunk_bytes = 16 * 1024;
// Message payloads waiting for the connection to read them; beyond this the socket is not
// read until it has (the connection reads all the time, so this is only a bound).
constexpr std::size_t max_inbound_bytes = 256 * 1024;
// What the engine wrote (pongs, a close) waiting for the socket; beyond this the socket is not
// read until it has gone out, so that a peer sending pings and reading nothing holds no more.
constexpr std::size_t max_engine_bytes_queued = 256 * 1024;

// One connection's state, shared by the transport and its handlers in flight, so that a
// handler completing after the transport is gone finds it closed.
struct State : std::enable_shared_from_this<State> {
    State(asio::ip::tcp::socket s, std::shared_ptr<Site> st)
        : socket(std::move(s)), site(std::move(st)) {}

    struct Chunk {
        std::string bytes;  // the engine's (a handshake, a pong, a close), or a frame's header
        stream::ClientTransport::Buffers payload{};  // a data frame's: the connection's buffers
        Handler done;                                // null: the engine's own
        std::size_t stream_bytes = 0;
    };

    asio::ip::tcp::socket socket;
    std::shared_ptr<Site> site;
    std::unique_ptr<WsEngine> engine;
    bool closed = false;
    bool over = false;  // the engine has finished: no more messages
    bool reading = false;
    std::vector<char> read_buffer = std::vector<char>(read_chunk_bytes);
    std::string unfed;  // read, not yet taken by the engine
    std::string inbound;
    std::size_t inbound_at = 0;
    asio::mutable_buffer pending_into{};
    Handler pending_read;
    std::string collected;  // the engine's output since the last chunk
    std::deque<Chunk> out;
    std::size_t engine_bytes_queued = 0;  // the engine's own chunks' bytes in `out`
    bool writing = false;

    void start() {
        WsCallbacks cb;
        const std::weak_ptr<State> weak = weak_from_this();
        cb.output = [this](const char* data, std::size_t size) { collected.append(data, size); };
        cb.http = [this, weak](const HttpRequest& r) -> std::optional<HttpResponse> {
            return site->http(r, [weak](HttpResponse response) {
                const auto s = weak.lock();
                if (!s || s->closed || !s->engine) return;
                s->engine->respond(response);
                s->flush_collected();
            });
        };
        cb.upgrade = [this](const HttpRequest& r) { return site->upgrade(r); };
        cb.message = [this](std::string payload) {
            if (inbound_at == inbound.size()) {
                inbound = std::move(payload);
                inbound_at = 0;
            } else {
                inbound.append(payload);
            }
            complete_read();
        };
        cb.closed = [this](const std::string& /*why*/) {
            over = true;
            complete_read();
        };
        engine = std::make_unique<WsEngine>(std::move(cb), max_web_message_bytes);
        engine->start();
        read_socket();
    }

    /// What the engine wrote since the last call (a handshake, a response, a pong, a close), as
    /// a chunk for the socket, and the writing started.
    void flush_collected() {
        if (collected.empty()) return;
        engine_bytes_queued += collected.size();
        out.push_back({std::move(collected), {}, nullptr, 0});
        collected.clear();
        write_next();
    }

    /// A data frame: the library's header, then the connection's own buffers as they are (no
    /// copy: a tick's births go to every client from the one encoding, as on the stream port).
    void write_frame(std::string header, const stream::ClientTransport::Buffers& buffers,
                     Handler done, std::size_t stream_bytes) {
        flush_collected();  // what the engine wrote before goes first
        out.push_back({std::move(header), buffers, std::move(done), stream_bytes});
        write_next();
    }

    void write_next() {
        if (writing || closed || out.empty()) {
            maybe_end();
            return;
        }
        writing = true;
        const Chunk& c = out.front();
        const std::array<asio::const_buffer, 3> buffers{asio::buffer(c.bytes), c.payload[0],
                                                        c.payload[1]};
        asio::async_write(
            socket, buffers,
            [self = shared_from_this()](std::error_code ec, std::size_t) { self->on_written(ec); });
    }

    void on_written(std::error_code ec) {
        writing = false;
        if (out.empty()) return;  // closed meanwhile: each chunk was completed there
        Chunk c = std::move(out.front());
        out.pop_front();
        if (!c.done) engine_bytes_queued -= c.bytes.size();
        if (c.done) c.done(ec, ec ? 0 : c.stream_bytes);
        if (ec) {
            close();
            return;
        }
        write_next();
        read_socket();  // if it had paused for what the engine wrote
    }

    void read_socket() {
        if (reading || closed || over) return;
        if (inbound.size() - inbound_at >= max_inbound_bytes) return;
        if (engine_bytes_queued >= max_engine_bytes_queued) return;
        reading = true;
        socket.async_read_some(asio::buffer(read_buffer),
                               [self = shared_from_this()](std::error_code ec, std::size_t n) {
                                   self->on_socket_read(ec, n);
                               });
    }

    void on_socket_read(std::error_code ec, std::size_t n) {
        reading = false;
        if (closed) return;
        if (ec) {
            engine->eof();
            over = true;
            flush_collected();
            complete_read();
            return;
        }
        unfed.append(read_buffer.data(), n);
        feed();
        read_socket();
    }

    /// Hands the engine what it will take of what was read; what it does not take now (a
    /// response being written) waits.
    void feed() {
        std::size_t at = 0;
        while (at < unfed.size() && !over) {
            const std::size_t took = engine->feed(unfed.data() + at, unfed.size() - at);
            if (took == 0) break;
            at += took;
        }
        unfed.erase(0, at);
        flush_collected();
    }

    /// Gives the connection's pending read what there is: message bytes, or the end.
    void complete_read() {
        if (!pending_read) return;
        const std::size_t available = inbound.size() - inbound_at;
        if (available == 0 && !over && !closed) return;
        Handler done = std::move(pending_read);
        pending_read = nullptr;
        if (available == 0) {
            // The end only once what the engine wrote last (a response) is out.
            end_handler_ = std::move(done);
            maybe_end();
            return;
        }
        const std::size_t n = std::min(available, pending_into.size());
        std::memcpy(pending_into.data(), inbound.data() + inbound_at, n);
        inbound_at += n;
        asio::post(socket.get_executor(), [done = std::move(done), n] { done({}, n); });
        read_socket();
    }

    void maybe_end() {
        if (!end_handler_ || writing || !out.empty() || !collected.empty()) return;
        Handler done = std::move(end_handler_);
        end_handler_ = nullptr;
        asio::post(socket.get_executor(), [done = std::move(done)] { done(asio::error::eof, 0); });
    }

    void close() noexcept {
        if (closed) return;
        closed = true;
        std::error_code ignored;
        socket.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
        socket.close(ignored);
        // The connection's writes not yet out complete now, as aborted.
        std::deque<Chunk> left = std::move(out);
        out.clear();
        for (Chunk& c : left) {
            if (c.done) {
                asio::post(socket.get_executor(),
                           [done = std::move(c.done)] { done(asio::error::operation_aborted, 0); });
            }
        }
        if (pending_read) {
            asio::post(socket.get_executor(), [done = std::move(pending_read)] {
                done(asio::error::operation_aborted, 0);
            });
            pending_read = nullptr;
        }
        end_handler_ = nullptr;
    }

    Handler end_handler_;
};

class WebTransport final : public stream::ClientTransport {
public:
    WebTransport(asio::ip::tcp::socket socket, std::shared_ptr<Site> site)
        : state_(std::make_shared<State>(std::move(socket), std::move(site))) {}
    ~WebTransport() override { state_->close(); }

    void start() override { state_->start(); }

    void async_read_some(asio::mutable_buffer into, Handler done) override {
        State& s = *state_;
        if (s.closed) {
            asio::post(s.socket.get_executor(),
                       [done = std::move(done)] { done(asio::error::operation_aborted, 0); });
            return;
        }
        s.pending_into = into;
        s.pending_read = std::move(done);
        s.complete_read();
    }

    void async_write(Buffers buffers, Handler done) override {
        State& s = *state_;
        // One WebSocket message per write: whole delimited messages, as the connection writes
        // them.
        std::size_t size = 0;
        for (const asio::const_buffer& b : buffers) size += b.size();
        std::string header =
            s.closed || !s.engine ? std::string{} : s.engine->binary_frame_header(size);
        if (header.empty()) {
            asio::post(s.socket.get_executor(),
                       [done = std::move(done)] { done(asio::error::broken_pipe, 0); });
            return;
        }
        s.write_frame(std::move(header), buffers, std::move(done), size);
    }

    void close() noexcept override { state_->close(); }

private:
    std::shared_ptr<State> state_;
};

}  // namespace

std::unique_ptr<stream::ClientTransport> web_transport(asio::ip::tcp::socket socket,
                                                       std::shared_ptr<Site> site) {
    return std::make_unique<WebTransport>(std::move(socket), std::move(site));
}

}  // namespace wake::web
