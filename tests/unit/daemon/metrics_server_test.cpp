// The metrics endpoint over loopback on an ephemeral port, server and clients on one
// in-process io_context: answers per request, the start-up error for a port in use (and
// nothing listening after it), the read deadline, the connection cap and the accept back-off.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/read.hpp>
#include <asio/write.hpp>

#include "daemon/metrics_server.hpp"
#include "run_until.hpp"

namespace wake::daemon {
namespace {

using namespace std::chrono_literals;

using wake::testing::run_until;

struct Fixture {
    explicit Fixture(MetricsServerOptions options = {})
        : server(
              io.get_executor(), {asio::ip::address_v4::loopback(), 0},
              [] { return std::string{"wake_up 1\n"}; }, options,
              [this](stream::LogLevel, std::string_view line) { log.emplace_back(line); }) {
        const std::error_code ec = server.start();
        EXPECT_FALSE(ec) << ec.message();
    }
    asio::ip::tcp::endpoint endpoint() const { return server.local_endpoint(); }

    asio::io_context io;
    std::vector<std::string> log;
    MetricsServer server;
};

// A client socket on the fixture's context: sends bytes, then reads until the server closes.
struct Peer {
    Peer(Fixture& f) : io(f.io), socket(f.io) { socket.connect(f.endpoint()); }
    void send(const std::string& bytes) { asio::write(socket, asio::buffer(bytes)); }
    /// Everything the server wrote before closing, or nothing if it did not close in time.
    std::optional<std::string> response() {
        std::string out;
        bool closed = false;
        std::vector<char> buf(4096);
        std::function<void()> read = [&] {
            socket.async_read_some(asio::buffer(buf), [&](std::error_code ec, std::size_t n) {
                out.append(buf.data(), n);
                if (ec) {
                    closed = true;
                    return;
                }
                read();
            });
        };
        read();
        if (!run_until(io, [&] { return closed; })) {
            socket.cancel();
            run_until(io, [&] { return closed; });
            return std::nullopt;
        }
        return out;
    }
    asio::io_context& io;
    asio::ip::tcp::socket socket;
};

struct RequestCase {
    const char* legend;
    std::string request;
    std::string status_line;
    std::optional<MetricsReject> counted;
};

TEST(MetricsServer, AnswersEachRequestAndCountsWhatIsNotAScrape) {
    const RequestCase cases[] = {
        {"a scrape", "GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n", "HTTP/1.0 200 OK", std::nullopt},
        {"another path", "GET / HTTP/1.0\r\n\r\n", "HTTP/1.0 404 Not Found",
         MetricsReject::not_found},
        {"a prefix of the path is not the path", "GET /metricsx HTTP/1.0\r\n\r\n",
         "HTTP/1.0 404 Not Found", MetricsReject::not_found},
        {"POST", "POST /metrics HTTP/1.0\r\n\r\n", "HTTP/1.0 405 Method Not Allowed",
         MetricsReject::bad_method},
        {"garbage", "\x16\x03\x01 hello\r\n\r\n", "HTTP/1.0 400 Bad Request",
         MetricsReject::bad_request},
        {"a 9 KiB head", "GET /metrics HTTP/1.1\r\nX: " + std::string(9000, 'a') + "\r\n\r\n",
         "HTTP/1.0 431 Request Header Fields Too Large", MetricsReject::too_long},
    };
    Fixture f;
    for (const RequestCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const MetricsServerStats before = f.server.stats();
        Peer p{f};
        p.send(c.request);
        const std::optional<std::string> response = p.response();
        ASSERT_TRUE(response.has_value());
        EXPECT_EQ(response->substr(0, response->find("\r\n")), c.status_line);
        const MetricsServerStats after = f.server.stats();
        if (c.counted) {
            EXPECT_EQ(after.rejects_for(*c.counted), before.rejects_for(*c.counted) + 1);
            EXPECT_EQ(after.scrapes, before.scrapes);
        } else {
            EXPECT_EQ(after.scrapes, before.scrapes + 1);
            EXPECT_NE(response->find("\r\n\r\nwake_up 1\n"), std::string::npos) << *response;
        }
    }
    EXPECT_EQ(f.server.stats().connections_open, 0U);
}

// Was: the constructor's bind failed silently and listen() bound the socket to 0.0.0.0 on a
// port of the kernel's choice (`metrics=http://0.0.0.0:45297`).
TEST(MetricsServer, APortInUseIsAStartErrorAndNothingListens) {
    Fixture first;
    MetricsServer second{first.io.get_executor(), first.endpoint(), [] { return std::string{}; }};
    const std::error_code ec = second.start();
    EXPECT_EQ(ec, asio::error::address_in_use) << ec.message();
    EXPECT_EQ(second.local_endpoint().port(), 0) << "not listening anywhere";
}

TEST(MetricsServer, AHeadThatDoesNotArriveInTimeIsCut) {
    MetricsServerOptions options;
    options.request_timeout = 100ms;
    Fixture f{options};
    struct Case {
        const char* legend;
        std::string sent;
    };
    const Case cases[] = {
        {"connects and sends nothing", ""},
        {"sends half a request line", "GET /metr"},
        {"sends a header line and stops", "GET /metrics HTTP/1.1\r\nHost: x\r\n"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::uint64_t before = f.server.stats().rejects_for(MetricsReject::timeout);
        Peer p{f};
        if (!c.sent.empty()) p.send(c.sent);
        const std::optional<std::string> response = p.response();
        ASSERT_TRUE(response.has_value()) << "closed by the server";
        EXPECT_EQ(*response, "");
        EXPECT_EQ(f.server.stats().rejects_for(MetricsReject::timeout), before + 1);
    }
}

TEST(MetricsServer, ConnectionsBeyondTheCapAreClosedAtAcceptAndScrapesWorkAgainAfter) {
    MetricsServerOptions options;
    options.max_connections = 2;
    options.request_timeout = 200ms;
    Fixture f{options};
    Peer idle1{f};
    Peer idle2{f};
    ASSERT_TRUE(run_until(f.io, [&] { return f.server.stats().connections_open == 2; }));
    Peer third{f};
    third.send("GET /metrics HTTP/1.0\r\n\r\n");
    const std::optional<std::string> refused = third.response();
    ASSERT_TRUE(refused.has_value());
    EXPECT_EQ(*refused, "");
    EXPECT_EQ(f.server.stats().rejects_for(MetricsReject::too_many), 1U);
    // The idle ones reach their deadline; then there is room.
    ASSERT_TRUE(run_until(f.io, [&] { return f.server.stats().connections_open == 0; }));
    Peer scraper{f};
    scraper.send("GET /metrics HTTP/1.0\r\n\r\n");
    const std::optional<std::string> ok = scraper.response();
    ASSERT_TRUE(ok.has_value());
    EXPECT_EQ(ok->substr(0, 15), "HTTP/1.0 200 OK");
}

// With descriptors exhausted the pending connection stays in the backlog and every accept
// fails at once (EMFILE): the loop took 58-98 % of a core. Counted, not timed: a spinning
// loop fails thousands of times in the time the back-off allows a few.
TEST(MetricsServer, AcceptErrorsBackOffInsteadOfSpinning) {
    MetricsServerOptions options;
    options.accept_retry_delay = 50ms;
    Fixture f{options};
    // One scrape first, with descriptors to spare: UBSan (dev preset) checks each virtual
    // call's dynamic type once, and that first check opens a pipe, which would fail below and
    // be reported as an invalid vptr. Its cache then serves the same calls without a pipe.
    {
        Peer scraper{f};
        scraper.send("GET /metrics HTTP/1.0\r\n\r\n");
        ASSERT_TRUE(scraper.response().has_value());
    }
    asio::ip::tcp::socket waiting{f.io};
    waiting.connect(f.endpoint());
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &saved), 0);
    // The lowest descriptor free now is the next the accept would get: forbid it and above.
    const int probe = ::dup(0);
    ASSERT_GE(probe, 0);
    ::close(probe);
    rlimit low = saved;
    low.rlim_cur = static_cast<rlim_t>(probe);
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &low), 0);
    const auto t0 = std::chrono::steady_clock::now();
    const bool failed = run_until(f.io, [&] { return f.server.stats().accept_errors >= 4; });
    const auto elapsed = std::chrono::steady_clock::now() - t0;
    const std::uint64_t errors = f.server.stats().accept_errors;
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &saved), 0);
    ASSERT_TRUE(failed) << "accepts did not fail with descriptors exhausted";
    EXPECT_LE(errors, static_cast<std::uint64_t>(elapsed / options.accept_retry_delay) + 2)
        << "one accept per back-off period at most";
    // Descriptors back: the waiting connection is served.
    asio::write(waiting, asio::buffer(std::string{"GET /metrics HTTP/1.0\r\n\r\n"}));
    std::string out;
    std::error_code ec;
    bool closed = false;
    std::vector<char> buf(4096);
    std::function<void()> read = [&] {
        waiting.async_read_some(asio::buffer(buf), [&](std::error_code e, std::size_t n) {
            out.append(buf.data(), n);
            if (e) {
                closed = true;
                return;
            }
            read();
        });
    };
    read();
    ASSERT_TRUE(run_until(f.io, [&] { return closed; }));
    EXPECT_EQ(out.substr(0, 15), "HTTP/1.0 200 OK");
    // One line when accepts started failing, one when they recovered: never one per error.
    ASSERT_EQ(f.log.size(), 2U);
    EXPECT_NE(f.log[0].find("metrics accept failed: "), std::string::npos) << f.log[0];
    EXPECT_NE(f.log[1].find("metrics accepting again after "), std::string::npos) << f.log[1];
}

}  // namespace
}  // namespace wake::daemon
