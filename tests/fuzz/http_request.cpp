// Fuzz target: the metrics endpoint's request head parser (wake::daemon::
// parse_http_request_head), which reads whatever anyone who reaches the port sends. Checks
// the parser's promises besides not crashing: views stay inside the input, a complete head
// ends where it says, the limit is honoured, and a prefix of a complete head is never
// rejected (the server parses again after every read).
#include "daemon/http_request.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // The first byte picks the limit (16 to 8,176 bytes), so the limit's edge is reached.
    const std::size_t limit = 16U + 32U * data[0];
    const std::string_view bytes = wake::fuzz::as_text(data + 1, size - 1);
    using wake::daemon::HttpHeadStatus;
    const wake::daemon::HttpRequestHead h = wake::daemon::parse_http_request_head(bytes, limit);
    const auto inside = [&](std::string_view v) {
        return v.empty() ||
               (v.data() >= bytes.data() && v.data() + v.size() <= bytes.data() + bytes.size());
    };
    if (!inside(h.method) || !inside(h.target) || !inside(h.path)) __builtin_trap();
    if (h.status == HttpHeadStatus::complete) {
        if (h.head_bytes == 0 || h.head_bytes > bytes.size() || h.head_bytes > limit) {
            __builtin_trap();
        }
        if (h.method.empty() || h.path.empty() || h.path.front() != '/') __builtin_trap();
        // Every strict prefix of a complete head is incomplete, never a rejection.
        const HttpHeadStatus s =
            wake::daemon::parse_http_request_head(bytes.substr(0, h.head_bytes - 1), limit).status;
        if (s != HttpHeadStatus::incomplete) __builtin_trap();
    } else if (!h.method.empty() || h.head_bytes != 0) {
        __builtin_trap();
    }
    wake::fuzz::consume(wake::daemon::http_head_status_name(h.status));
    return 0;
}
