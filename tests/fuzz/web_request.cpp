// Fuzz target: the web port's protocol (wake::web::WsEngine, websocketpp over the iostream
// transport): whatever a peer sends, request heads, handshakes, frames of every opcode, in any
// split. Besides not crashing: a plain request is answered once at most, nothing is written
// after the end, and a message is delivered only while the WebSocket is open.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "web/ws_engine.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // The first byte: how the bytes are split into reads (1 to 256 bytes each), and whether
    // requests are answered at once or later (as /api/fleet is, at the next tick).
    const std::size_t split = 1U + (data[0] & 0x7FU) * 2U;
    const bool deferred = (data[0] & 0x80U) != 0;
    const std::string_view bytes = wake::fuzz::as_text(data + 1, size - 1);
    bool over = false;
    bool waiting = false;
    int answers = 0;
    std::string out;
    wake::web::WsEngine* engine = nullptr;
    wake::web::WsCallbacks cb;
    cb.output = [&](const char* d, std::size_t n) {
        if (over) __builtin_trap();
        out.append(d, n);
    };
    cb.http = [&](const wake::web::HttpRequest& r) -> std::optional<wake::web::HttpResponse> {
        if (++answers > 1) __builtin_trap();
        wake::web::HttpResponse response;
        response.body = r.resource;
        if (!deferred) return response;
        waiting = true;
        return std::nullopt;
    };
    cb.upgrade = [&](const wake::web::HttpRequest& r) -> std::optional<wake::web::HttpResponse> {
        if (r.resource == "/stream") return std::nullopt;
        wake::web::HttpResponse refusal;
        refusal.status = 404;
        return refusal;
    };
    cb.message = [&](std::string payload) {
        if (over || engine == nullptr || !engine->open()) __builtin_trap();
        (void)engine->send(payload.data(), payload.size());
    };
    cb.closed = [&](const std::string&) { over = true; };
    wake::web::WsEngine e{cb, 64 * 1024};
    engine = &e;
    e.start();
    std::string unfed;
    for (std::size_t at = 0; at < bytes.size(); at += split) {
        unfed.append(bytes.substr(at, split));
        std::size_t took = 0;
        while (took < unfed.size()) {
            const std::size_t n = e.feed(unfed.data() + took, unfed.size() - took);
            if (n == 0) break;
            took += n;
        }
        unfed.erase(0, took);
        if (waiting) {
            waiting = false;
            wake::web::HttpResponse later;
            later.body = "later";
            e.respond(later);
        }
        if (e.open()) {
            const std::string header = e.binary_frame_header(at);
            if (header.empty()) __builtin_trap();
        }
    }
    e.eof();
    return 0;
}
