// The TCP listener alone, over loopback on ephemeral ports with listener and clients on one
// in-process io_context: accepting, the start-up errors that leave nothing listening, the
// owner's connection cap, stop and destruction with handlers queued, and the accept back-off
// with descriptors exhausted (RLIMIT_NOFILE lowered in the test's own process).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/post.hpp>

#include "net/tcp_listener.hpp"
#include "run_until.hpp"

namespace wake::net {
namespace {

using namespace std::chrono_literals;
using wake::testing::run_until;

const asio::ip::tcp::endpoint loopback_any_port{asio::ip::address_v4::loopback(), 0};

struct LogLine {
    LogLevel level;
    std::string text;
};

// An owner that keeps every connection it is handed, as the servers do until they close one.
struct Owner {
    explicit Owner(TcpListenerOptions options = {.name = "test"},
                   asio::ip::tcp::endpoint where = loopback_any_port)
        : listener(std::make_unique<TcpListener>(
              io.get_executor(), where, std::move(options),
              TcpListenerHandlers{
                  .on_accept = [this](asio::ip::tcp::socket s) { held.push_back(std::move(s)); },
                  .open_connections = [this] { return held.size(); },
                  .on_refused = [this] { ++refused; }},
              [this](LogLevel level, std::string_view line) {
                  log.push_back({level, std::string{line}});
              })) {}
    asio::ip::tcp::endpoint endpoint() const { return listener->local_endpoint(); }

    asio::io_context io;
    std::vector<asio::ip::tcp::socket> held;
    std::size_t refused = 0;
    std::vector<LogLine> log;
    std::unique_ptr<TcpListener> listener;
};

// True once the server closed `client` (end of stream or reset), false if it stayed open
// for `wait`.
bool closed_by_server(asio::io_context& io, asio::ip::tcp::socket& client,
                      std::chrono::milliseconds wait = 5s) {
    bool closed = false;
    char byte = 0;
    client.async_read_some(asio::buffer(&byte, 1),
                           [&](std::error_code ec, std::size_t) { closed = bool(ec); });
    const bool ended = run_until(
        io, [&] { return closed; }, wait);
    if (!ended) {
        client.cancel();
        run_until(io, [&] { return closed; });
    }
    return ended;
}

TEST(TcpListener, AcceptsOnTheEphemeralPortItListensOnAndKeepsAccepting) {
    Owner o;
    ASSERT_FALSE(o.listener->start());
    EXPECT_TRUE(o.listener->is_open());
    EXPECT_EQ(o.endpoint().address(), asio::ip::address_v4::loopback());
    EXPECT_NE(o.endpoint().port(), 0) << "the kernel's port, not 0";
    std::vector<asio::ip::tcp::socket> clients;
    for (std::size_t i = 1; i <= 3; ++i) {
        clients.emplace_back(o.io).connect(o.endpoint());
        ASSERT_TRUE(run_until(o.io, [&] { return o.held.size() == i; }));
        EXPECT_EQ(o.held.back().remote_endpoint(), clients.back().local_endpoint());
    }
    EXPECT_EQ(o.refused, 0U);
    EXPECT_EQ(o.listener->accept_errors(), 0U);
    EXPECT_TRUE(o.log.empty()) << o.log.front().text;
}

TEST(TcpListener, AFailedStartIsAnErrorAndLeavesNothingListening) {
    Owner first;
    ASSERT_FALSE(first.listener->start());
    struct Case {
        const char* legend;
        asio::ip::tcp::endpoint where;
        int expected_errno;  // in Asio's system category, as its calls report them
    };
    const Case cases[] = {
        {"a port another listener holds", first.endpoint(), EADDRINUSE},
        // 192.0.2.0/24 is TEST-NET-1 (RFC 5737): no interface here has it. Was, in both
        // servers before: a bind error ignored and listen() binding 0.0.0.0 on a random port.
        {"an address of no interface here",
         {asio::ip::make_address_v4("192.0.2.1"), 0},
         EADDRNOTAVAIL},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        TcpListener l{first.io.get_executor(), c.where, {.name = "test"}, {}};
        EXPECT_EQ(l.start(), std::error_code(c.expected_errno, asio::system_category()));
        EXPECT_FALSE(l.is_open());
        EXPECT_EQ(l.local_endpoint(), asio::ip::tcp::endpoint{}) << "not listening anywhere";
    }
    // The first listener still takes connections on its port.
    asio::ip::tcp::socket client{first.io};
    client.connect(first.endpoint());
    EXPECT_TRUE(run_until(first.io, [&] { return first.held.size() == 1; }));
}

TEST(TcpListener, AConnectionBeyondTheOwnersCapIsClosedAtAcceptAndReported) {
    Owner o{{.name = "test", .max_connections = 2}};
    ASSERT_FALSE(o.listener->start());
    asio::ip::tcp::socket one{o.io}, two{o.io}, three{o.io}, four{o.io};
    one.connect(o.endpoint());
    two.connect(o.endpoint());
    ASSERT_TRUE(run_until(o.io, [&] { return o.held.size() == 2; }));
    three.connect(o.endpoint());
    EXPECT_TRUE(closed_by_server(o.io, three)) << "the third is closed at accept";
    EXPECT_EQ(o.refused, 1U);
    EXPECT_EQ(o.held.size(), 2U) << "never handed to the owner";
    // The owner closes one of its own: there is room again.
    o.held.erase(o.held.begin());
    four.connect(o.endpoint());
    ASSERT_TRUE(run_until(o.io, [&] { return o.held.size() == 2; }));
    EXPECT_EQ(o.held.back().remote_endpoint(), four.local_endpoint());
    EXPECT_EQ(o.refused, 1U);
    EXPECT_FALSE(closed_by_server(o.io, two, 200ms)) << "those held stay open";
}

TEST(TcpListener, WithoutAConnectionCountEveryConnectionGoesToTheOwner) {
    asio::io_context io;
    std::vector<asio::ip::tcp::socket> held;
    // max_connections 0 would refuse everything; it takes open_connections to apply at all.
    TcpListener l{io.get_executor(),
                  loopback_any_port,
                  {.name = "test", .max_connections = 0},
                  {.on_accept = [&](asio::ip::tcp::socket s) { held.push_back(std::move(s)); }}};
    ASSERT_FALSE(l.start());
    asio::ip::tcp::socket one{io}, two{io};
    one.connect(l.local_endpoint());
    two.connect(l.local_endpoint());
    EXPECT_TRUE(run_until(io, [&] { return held.size() == 2; }));
}

TEST(TcpListener, StopClosesTheAcceptorAndAConnectionWaitingIsNeverHandedOver) {
    Owner o;
    ASSERT_FALSE(o.listener->start());
    const asio::ip::tcp::endpoint where = o.endpoint();
    // In the backlog, not yet taken by an accept handler when stop() comes.
    asio::ip::tcp::socket waiting{o.io};
    waiting.connect(where);
    o.listener->stop();
    EXPECT_FALSE(o.listener->is_open());
    EXPECT_EQ(o.listener->local_endpoint(), asio::ip::tcp::endpoint{});
    o.io.run_for(50ms);  // the aborted accept runs here
    EXPECT_TRUE(o.held.empty());
    EXPECT_TRUE(closed_by_server(o.io, waiting)) << "the backlog goes with the acceptor";
    asio::ip::tcp::socket late{o.io};
    std::error_code ec;
    late.connect(where, ec);
    EXPECT_EQ(ec, asio::error::connection_refused) << ec.message();
}

// The accept handlers capture the listener. One whose accept had already succeeded when the
// listener was destroyed is queued with a connection that nothing can cancel any more: it must
// see the listener gone and return (the dev preset's ASan fails this on a use after free).
TEST(TcpListener, AHandlerQueuedWhenItIsDestroyedFindsNothingToDo) {
    asio::io_context io;
    std::size_t handed = 0;
    std::unique_ptr<TcpListener> l;
    l = std::make_unique<TcpListener>(io.get_executor(), loopback_any_port,
                                      TcpListenerOptions{.name = "test"},
                                      TcpListenerHandlers{.on_accept = [&](asio::ip::tcp::socket) {
                                          ++handed;
                                          // Runs before the second connection's handler, which the
                                          // next accept, started once this returns, queues at once:
                                          // that connection is already in the backlog.
                                          asio::post(io, [&] { l.reset(); });
                                      }});
    ASSERT_FALSE(l->start());
    asio::ip::tcp::socket one{io}, two{io};
    one.connect(l->local_endpoint());
    two.connect(l->local_endpoint());
    ASSERT_TRUE(run_until(io, [&] { return l == nullptr; }));
    io.run_for(50ms);
    EXPECT_EQ(handed, 1U);
    EXPECT_TRUE(closed_by_server(io, two)) << "its socket closed with the handler";
}

// Lowers RLIMIT_NOFILE so that the next descriptor, the one an accept would get, is over it;
// restores it when it goes.
class DescriptorsExhausted {
public:
    DescriptorsExhausted() {
        EXPECT_EQ(::getrlimit(RLIMIT_NOFILE, &saved_), 0);
        const int probe = ::dup(0);  // the lowest descriptor free now
        EXPECT_GE(probe, 0);
        ::close(probe);
        rlimit low = saved_;
        low.rlim_cur = static_cast<rlim_t>(probe);
        EXPECT_EQ(::setrlimit(RLIMIT_NOFILE, &low), 0);
    }
    ~DescriptorsExhausted() { restore(); }
    DescriptorsExhausted(const DescriptorsExhausted&) = delete;
    DescriptorsExhausted& operator=(const DescriptorsExhausted&) = delete;
    void restore() { EXPECT_EQ(::setrlimit(RLIMIT_NOFILE, &saved_), 0); }

private:
    rlimit saved_{};
};

// With descriptors exhausted the pending connection stays in the backlog and every accept
// fails at once (EMFILE): both servers' loops once took 58-98 % of a core. Counted, not timed:
// a spinning loop fails thousands of times in the time the back-off allows a few. Two
// episodes, each with its own pair of lines and its own count.
TEST(TcpListener, AcceptErrorsPauseAndAreLoggedOncePerEpisode) {
    Owner o{{.name = "test", .accept_retry_delay = 50ms}};
    ASSERT_FALSE(o.listener->start());
    // One accept first with descriptors to spare (as the metrics server's test does: UBSan's
    // first check of a virtual call opens a pipe, which would fail below).
    asio::ip::tcp::socket first{o.io};
    first.connect(o.endpoint());
    ASSERT_TRUE(run_until(o.io, [&] { return o.held.size() == 1; }));
    const std::string emfile = std::make_error_code(std::errc::too_many_files_open).message();
    std::vector<asio::ip::tcp::socket> waiting;
    for (std::size_t episode = 1; episode <= 2; ++episode) {
        SCOPED_TRACE("episode " + std::to_string(episode));
        const std::uint64_t before = o.listener->accept_errors();
        waiting.emplace_back(o.io).connect(o.endpoint());
        std::uint64_t errors = 0;
        std::chrono::steady_clock::duration elapsed{};
        {
            DescriptorsExhausted exhausted;
            const auto t0 = std::chrono::steady_clock::now();
            const bool failed =
                run_until(o.io, [&] { return o.listener->accept_errors() >= before + 4; });
            elapsed = std::chrono::steady_clock::now() - t0;
            errors = o.listener->accept_errors() - before;
            exhausted.restore();
            ASSERT_TRUE(failed) << "accepts did not fail with descriptors exhausted";
        }
        EXPECT_LE(errors, static_cast<std::uint64_t>(elapsed / 50ms) + 2)
            << "one accept per back-off period at most";
        // Descriptors back: the waiting connection is handed over at the next retry.
        ASSERT_TRUE(run_until(o.io, [&] { return o.held.size() == 1 + episode; }));
        const std::uint64_t episode_errors = o.listener->accept_errors() - before;
        ASSERT_EQ(o.log.size(), 2 * episode) << "one line as it starts, one as it ends";
        const LogLine& failing = o.log[2 * episode - 2];
        const LogLine& recovered = o.log[2 * episode - 1];
        EXPECT_EQ(failing.level, LogLevel::warn);
        EXPECT_EQ(failing.text, "test accept failed: " + emfile + "; retrying every 50 ms");
        EXPECT_EQ(recovered.level, LogLevel::info);
        EXPECT_EQ(recovered.text, "test accepting again after " + std::to_string(episode_errors) +
                                      " failed accept(s)");
    }
    EXPECT_EQ(o.refused, 0U);
}

}  // namespace
}  // namespace wake::net
