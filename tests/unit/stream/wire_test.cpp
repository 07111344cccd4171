// Wire framing (size varints, the incremental reader and its limits, error codes) and
// tcp://HOST:PORT parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "common/varint.hpp"
#include "stream/stream_uri.hpp"
#include "stream/wire.hpp"

namespace wake::stream {
namespace {

std::string bytes(std::initializer_list<unsigned> b) {
    std::string s;
    for (unsigned c : b) s.push_back(static_cast<char>(c));
    return s;
}

std::string delimited(std::string_view body) {
    std::string s;
    common::put_varint(s, body.size());
    s.append(body);
    return s;
}

// Feeds `data` in chunks of `chunk` bytes and collects the bodies.
std::vector<std::string> read_all(FrameReader& r, std::string_view data, std::size_t chunk,
                                  FrameReader::Status& last) {
    std::vector<std::string> out;
    last = FrameReader::Status::need_more;
    for (std::size_t at = 0; at < data.size(); at += chunk) {
        const std::string_view piece = data.substr(at, chunk);
        const std::span<std::uint8_t> space = r.prepare(piece.size());
        std::copy(piece.begin(), piece.end(), space.begin());
        r.commit(piece.size());
        for (;;) {
            const FrameReader::Next n = r.next();
            last = n.status;
            if (n.status != FrameReader::Status::message) break;
            out.emplace_back(n.body.begin(), n.body.end());
        }
        if (last != FrameReader::Status::need_more) break;
    }
    return out;
}

TEST(WireFraming, ReaderReassemblesMessagesSplitAnywhere) {
    const std::string big(70000, 'x');  // size varint of three bytes
    const std::string stream =
        delimited("first") + delimited("") + delimited(big) + delimited("last");
    for (const std::size_t chunk :
         {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{4096}, stream.size()}) {
        SCOPED_TRACE("chunks of " + std::to_string(chunk) + " bytes");
        FrameReader r{100000};
        FrameReader::Status last{};
        const std::vector<std::string> got = read_all(r, stream, chunk, last);
        EXPECT_EQ(last, FrameReader::Status::need_more);
        ASSERT_EQ(got.size(), 4U);
        EXPECT_EQ(got[0], "first");
        EXPECT_EQ(got[1], "");
        EXPECT_EQ(got[2], big);
        EXPECT_EQ(got[3], "last");
        EXPECT_EQ(r.buffered(), 0U);
    }
}

struct RejectCase {
    const char* legend;
    std::string data;
    FrameReader::Status expected;
    std::size_t messages_before;
};

TEST(WireFraming, ReaderRejectsGarbageAndStaysRejecting) {
    const RejectCase cases[] = {
        {"size varint of six bytes", bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}),
         FrameReader::Status::bad_varint, 0},
        {"five continuation bytes, even before the sixth arrives",
         bytes({0x80, 0x80, 0x80, 0x80, 0x80}), FrameReader::Status::bad_varint, 0},
        {"size one over the limit", bytes({0x81, 0x80, 0x04}), FrameReader::Status::oversize, 0},
        {"4 GiB announced", bytes({0x80, 0x80, 0x80, 0x80, 0x10}), FrameReader::Status::oversize,
         0},
        {"a good message, then garbage", delimited("ok") + bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF}),
         FrameReader::Status::bad_varint, 1},
    };
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        FrameReader r{max_client_message_bytes};
        FrameReader::Status last{};
        EXPECT_EQ(read_all(r, c.data, 1, last).size(), c.messages_before);
        EXPECT_EQ(last, c.expected);
        EXPECT_EQ(r.next().status, c.expected);  // an error ends the stream
    }
}

TEST(WireFraming, AMessageAtTheLimitIsAccepted) {
    FrameReader r{max_client_message_bytes};
    FrameReader::Status last{};
    const auto got = read_all(r, delimited(std::string(max_client_message_bytes, 'a')), 1000, last);
    ASSERT_EQ(got.size(), 1U);
    EXPECT_EQ(got[0].size(), max_client_message_bytes);
}

// wake-tap used to reserve the whole announced size (up to max_server_message_bytes, 256 MiB)
// as soon as the size varint arrived; memory must follow the bytes that came instead.
TEST(WireFraming, TheBufferGrowsWithTheBytesThatArriveNotWithTheAnnouncedSize) {
    struct Case {
        const char* legend;
        std::size_t announced_bytes;
        std::size_t sent_bytes;  // of the body, after the size varint
        std::size_t chunk_bytes;
    };
    const Case cases[] = {
        {"256 MiB announced, 3 bytes sent", max_server_message_bytes, 3, 3},
        {"256 MiB announced, 100 KB sent in 4 KiB reads", max_server_message_bytes, 100000, 4096},
        {"1 MiB announced and sent whole in 4 KiB reads", 1U << 20U, 1U << 20U, 4096},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        FrameReader r{max_server_message_bytes};
        std::string header;
        common::put_varint(header, c.announced_bytes);
        auto space = r.prepare();
        std::copy(header.begin(), header.end(), space.begin());
        r.commit(header.size());
        ASSERT_EQ(r.next().status, FrameReader::Status::need_more);
        std::size_t sent = 0;
        while (sent < c.sent_bytes) {
            const std::size_t n = std::min(c.chunk_bytes, c.sent_bytes - sent);
            space = r.prepare(n);
            ASSERT_GE(space.size(), n);
            std::fill_n(space.begin(), n, std::uint8_t{'x'});
            r.commit(n);
            sent += n;
            // Within a small factor of what has arrived, whatever was announced.
            ASSERT_LE(r.capacity(), 4 * (header.size() + sent + 4096)) << "after " << sent;
        }
        const FrameReader::Next n = r.next();
        if (c.sent_bytes == c.announced_bytes) {
            ASSERT_EQ(n.status, FrameReader::Status::message);
            EXPECT_EQ(n.body.size(), c.announced_bytes);
        } else {
            EXPECT_EQ(n.status, FrameReader::Status::need_more);
            EXPECT_EQ(r.missing(), c.announced_bytes - c.sent_bytes);
        }
    }
}

TEST(WireFraming, ErrorCodesNameTheirReason) {
    const std::pair<WireError, const char*> cases[] = {
        {WireError::bad_varint, "bad_varint"},
        {WireError::oversize, "oversize"},
        {WireError::unparseable, "unparseable"},
        {WireError::unknown_message, "unknown_message"},
        {WireError::bad_subscribe, "bad_subscribe"},
    };
    for (const auto& [e, name] : cases) {
        SCOPED_TRACE(name);
        const std::error_code ec = e;
        EXPECT_STREQ(ec.category().name(), "wake.wire");
        EXPECT_EQ(ec.message().rfind(name, 0), 0U) << ec.message();
    }
}

struct UriCase {
    const char* legend;
    std::string_view text;
    std::string host;
    std::uint16_t port;
    std::size_t addresses;
    std::string canonical;
};

TEST(WireUri, ParsesTheAcceptedForms) {
    const UriCase cases[] = {
        {"IPv4 literal", "tcp://127.0.0.1:7700", "127.0.0.1", 7700, 1, "tcp://127.0.0.1:7700"},
        {"IPv6 loopback in brackets", "tcp://[::1]:7700", "::1", 7700, 1, "tcp://[::1]:7700"},
        {"IPv6 full form", "tcp://[2001:db8::42]:1", "2001:db8::42", 1, 1,
         "tcp://[2001:db8::42]:1"},
        {"localhost tries both loopbacks", "tcp://localhost:65535", "localhost", 65535, 2,
         "tcp://localhost:65535"},
        {"any address", "tcp://0.0.0.0:80", "0.0.0.0", 80, 1, "tcp://0.0.0.0:80"},
    };
    for (const UriCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto p = parse_stream_uri(c.text);
        ASSERT_TRUE(p.has_value()) << p.error().message;
        EXPECT_EQ(p->host, c.host);
        EXPECT_EQ(p->port, c.port);
        EXPECT_EQ(p->addresses.size(), c.addresses);
        EXPECT_EQ(p->to_string(), c.canonical);
    }
    const auto listen = parse_stream_uri("tcp://127.0.0.1:0", UriRole::listen);
    ASSERT_TRUE(listen) << "a server may ask the kernel for a port";
    EXPECT_EQ(listen->port, 0U);
    EXPECT_EQ(parse_stream_uri("tcp://[::]:99999", UriRole::listen).error().message,
              "port '99999' out of 0..65535");
    const auto local = parse_stream_uri("tcp://localhost:1");
    ASSERT_TRUE(local);
    EXPECT_TRUE(local->addresses[0].is_v4());  // most servers listen on IPv4 loopback
    EXPECT_TRUE(local->addresses[1].is_v6());
}

struct UriRejectCase {
    const char* legend;
    std::string_view text;
    std::string error;
};

TEST(WireUri, RejectsWithAClearReason) {
    const UriRejectCase cases[] = {
        {"no scheme", "127.0.0.1:7700", "expected tcp://HOST:PORT, got '127.0.0.1:7700'"},
        {"empty", "", "expected tcp://HOST:PORT, got ''"},
        {"udp is not a stream", "udp://127.0.0.1:7700",
         "unsupported scheme 'udp' (only tcp://HOST:PORT)"},
        {"no port", "tcp://127.0.0.1", "missing :PORT after the host"},
        {"empty port", "tcp://127.0.0.1:", "missing port"},
        {"empty host", "tcp://:7700", "missing host"},
        {"port zero", "tcp://127.0.0.1:0", "port '0' out of 1..65535"},
        {"port too large", "tcp://127.0.0.1:65536", "port '65536' out of 1..65535"},
        {"port not a number", "tcp://127.0.0.1:http", "port 'http' is not a number 1..65535"},
        {"negative port", "tcp://127.0.0.1:-1", "port '-1' is not a number 1..65535"},
        {"trailing path", "tcp://127.0.0.1:7700/stream",
         "unexpected path '/stream' after the port"},
        {"IPv6 without brackets", "tcp://::1:7700",
         "IPv6 host '::1' must be in brackets: tcp://[::1]:PORT"},
        {"unclosed bracket", "tcp://[::1:7700", "missing ']' after IPv6 host"},
        {"bracketed, no port", "tcp://[::1]", "missing :PORT after the host"},
        {"a name other than localhost", "tcp://bridge.local:7700",
         "host 'bridge.local' is not an IPv4 address, a bracketed IPv6 address or localhost"},
        {"IPv4 with a missing octet", "tcp://10.0.1:7700",
         "host '10.0.1' is not an IPv4 address, a bracketed IPv6 address or localhost"},
        {"IPv4 in brackets", "tcp://[10.0.0.1]:7700",
         "host '10.0.0.1' in brackets is not an IPv6 address"},
    };
    for (const UriRejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto p = parse_stream_uri(c.text);
        ASSERT_FALSE(p.has_value());
        EXPECT_EQ(p.error().message, c.error);
    }
}

}  // namespace
}  // namespace wake::stream
