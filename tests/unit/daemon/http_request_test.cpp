// The metrics endpoint's request head parser: what a scraper sends is accepted, every kind of
// malformed or overlong head is rejected with its reason, and partial heads wait for more.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "daemon/http_request.hpp"

namespace wake::daemon {
namespace {

struct HeadCase {
    const char* legend;
    std::string_view bytes;
    HttpHeadStatus expected;
    std::string_view method = {};
    std::string_view path = {};
};

TEST(HttpRequestHead, ParsesWhatScrapersSendAndRejectsTheRestWithAReason) {
    const HeadCase cases[] = {
        {"Prometheus' scrape",
         "GET /metrics HTTP/1.1\r\nHost: 127.0.0.1:9187\r\nUser-Agent: Prometheus/2.42.0\r\n"
         "Accept: text/plain;version=0.0.4;q=1,*/*;q=0.1\r\nX-Prometheus-Scrape-Timeout-Seconds: "
         "10\r\n\r\n",
         HttpHeadStatus::complete, "GET", "/metrics"},
        {"HTTP/1.0 without headers", "GET /metrics HTTP/1.0\r\n\r\n", HttpHeadStatus::complete,
         "GET", "/metrics"},
        {"a query string is not part of the path", "GET /metrics?x=1 HTTP/1.0\r\n\r\n",
         HttpHeadStatus::complete, "GET", "/metrics"},
        {"bare LF line ends (RFC 9112 §2.2)", "GET /metrics HTTP/1.1\nHost: x\n\n",
         HttpHeadStatus::complete, "GET", "/metrics"},
        {"another method is parsed; the server answers 405", "POST /metrics HTTP/1.1\r\n\r\n",
         HttpHeadStatus::complete, "POST", "/metrics"},
        {"nothing yet", "", HttpHeadStatus::incomplete},
        {"half a request line", "GET /metr", HttpHeadStatus::incomplete},
        {"no empty line yet", "GET /metrics HTTP/1.1\r\nHost: x\r\n", HttpHeadStatus::incomplete},
        {"one word", "GET\r\n\r\n", HttpHeadStatus::bad_request_line},
        {"HTTP/0.9: no version", "GET /metrics\r\n\r\n", HttpHeadStatus::bad_request_line},
        {"absolute-form target", "GET http://x/metrics HTTP/1.1\r\n\r\n",
         HttpHeadStatus::bad_request_line},
        {"two spaces", "GET  /metrics HTTP/1.1\r\n\r\n", HttpHeadStatus::bad_request_line},
        {"a control character in the target", "GET /met\x01rics HTTP/1.1\r\n\r\n",
         HttpHeadStatus::bad_request_line},
        {"a method that is no token", "G(T /metrics HTTP/1.1\r\n\r\n",
         HttpHeadStatus::bad_request_line},
        {"TLS' ClientHello on the plain port", "\x16\x03\x01\x02\x01\x01\xfc\x03\x03\n",
         HttpHeadStatus::bad_request_line},
        {"HTTP/2", "GET /metrics HTTP/2\r\n\r\n", HttpHeadStatus::bad_version},
        {"lower-case version", "GET /metrics http/1.1\r\n\r\n", HttpHeadStatus::bad_version},
        {"a header without a colon", "GET /metrics HTTP/1.1\r\nHost\r\n\r\n",
         HttpHeadStatus::bad_header},
        {"space before the colon", "GET /metrics HTTP/1.1\r\nHost : x\r\n\r\n",
         HttpHeadStatus::bad_header},
        {"a NUL in a value", std::string_view{"GET /metrics HTTP/1.1\r\nHost: a\0b\r\n\r\n", 36},
         HttpHeadStatus::bad_header},
        {"a rejection as soon as the bad line ends, before the head does",
         "GET /metrics HTTP/1.1\r\nno colon here\r\n", HttpHeadStatus::bad_header},
    };
    for (const HeadCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const HttpRequestHead h = parse_http_request_head(c.bytes);
        EXPECT_STREQ(http_head_status_name(h.status), http_head_status_name(c.expected));
        EXPECT_EQ(h.method, c.method);
        EXPECT_EQ(h.path, c.path);
        if (h.status == HttpHeadStatus::complete) {
            EXPECT_EQ(h.head_bytes, c.bytes.size());
        }
    }
}

TEST(HttpRequestHead, AHeadIsBoundedInBytes) {
    struct Case {
        const char* legend;
        std::size_t header_bytes;  // of one header's value
        HttpHeadStatus expected;
    };
    const Case cases[] = {
        {"a head just under the limit", 100, HttpHeadStatus::complete},
        {"a header longer than the limit", 200, HttpHeadStatus::too_long},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string head =
            "GET /metrics HTTP/1.1\r\nX: " + std::string(c.header_bytes, 'a') + "\r\n\r\n";
        EXPECT_STREQ(http_head_status_name(parse_http_request_head(head, 160).status),
                     http_head_status_name(c.expected));
        // Without its end it waits until the limit, then is too long.
        const std::string open = head.substr(0, head.size() - 2);
        EXPECT_EQ(parse_http_request_head(open, 160).status,
                  open.size() >= 160 ? HttpHeadStatus::too_long : HttpHeadStatus::incomplete);
    }
}

TEST(HttpRequestHead, BytesAfterTheHeadAreLeftAlone) {
    const std::string_view bytes = "GET /metrics HTTP/1.1\r\n\r\nGET /other HTTP/1.1\r\n\r\n";
    const HttpRequestHead h = parse_http_request_head(bytes);
    ASSERT_EQ(h.status, HttpHeadStatus::complete);
    EXPECT_EQ(h.path, "/metrics");
    EXPECT_EQ(h.head_bytes, bytes.find("GET /other"));
}

}  // namespace
}  // namespace wake::daemon
