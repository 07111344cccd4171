// The head of an HTTP/1.x request, as the metrics endpoint reads it from whoever connects.
//
// The metrics port takes bytes from anyone who can reach it, so the head is parsed by a pure
// function over the bytes received so far: no socket, no allocation, one verdict with a reason
// per rejection (counted by the server, and reached by tests/fuzz/http_request). It reads what
// a scraper sends (RFC 9112 §2-§5): a request line `METHOD SP TARGET SP HTTP/1.x`, header
// lines, an empty line. Only what a scrape needs is kept; header values are checked for
// framing, not meaning.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace wake::daemon {

/// Largest request head accepted. A scraper's head is a few hundred bytes (Prometheus sends
/// about 250); 8 KiB is the common server default (nginx' large_client_header_buffers).
inline constexpr std::size_t max_http_head_bytes = 8192;

enum class HttpHeadStatus : std::uint8_t {
    complete,          ///< a whole, well-formed head
    incomplete,        ///< well-formed so far, the empty line not yet received
    too_long,          ///< no end of head within the byte limit
    bad_request_line,  ///< not `METHOD SP /TARGET SP HTTP/1.x`
    bad_version,       ///< a version other than HTTP/1.0 or HTTP/1.1
    bad_header,        ///< a header line without a `name:` or with control characters
};
inline constexpr std::size_t http_head_status_count = 6;
[[nodiscard]] const char* http_head_status_name(HttpHeadStatus s) noexcept;

struct HttpRequestHead {
    HttpHeadStatus status = HttpHeadStatus::incomplete;
    std::string_view method;     ///< "GET"; views into the bytes, set only when complete
    std::string_view target;     ///< "/metrics?x=1"
    std::string_view path;       ///< the target before any `?`: "/metrics"
    std::size_t head_bytes = 0;  ///< bytes up to and including the empty line (complete only)
};

/// Parses the request head at the front of `bytes` (everything received so far). Bytes after
/// the empty line (a body, a pipelined request) are left alone. A head without its empty line
/// is incomplete while shorter than `max_head_bytes`, too_long once as long; a malformed
/// request line or header line is rejected as soon as its line ends.
[[nodiscard]] HttpRequestHead parse_http_request_head(
    std::string_view bytes, std::size_t max_head_bytes = max_http_head_bytes) noexcept;

}  // namespace wake::daemon
