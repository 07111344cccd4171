// waked's libprotobuf log handler: a flood of invalid UTF-8 strings writes a bounded number of
// lines, says how many it left out, and counts every one.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "daemon/protobuf_log.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::daemon {
namespace {

std::size_t count_lines(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(ProtobufLog, TenThousandInvalidUtf8SubscribesWriteAFewLinesAndAreAllCounted) {
    std::ostringstream out;
    auto logger = std::make_shared<spdlog::logger>(
        "protobuf-log-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
    const auto previous = spdlog::default_logger();
    spdlog::set_default_logger(logger);
    install_protobuf_log_handler({3, std::chrono::hours{1}});
    const ProtobufLogStats before = protobuf_log_stats();

    // What the server reads from such a client: a ClientMessage{Subscribe} whose vessel key is
    // not UTF-8. Built by hand so that serializing does not log as well.
    const std::string key = "\xFF\xFEkey";
    std::string subscribe;
    subscribe += '\x0A';  // Subscribe.vessel_keys: field 1, length-delimited
    subscribe += static_cast<char>(key.size());
    subscribe += key;
    std::string body;
    body += '\x0A';  // ClientMessage.subscribe: field 1, length-delimited
    body += static_cast<char>(subscribe.size());
    body += subscribe;
    constexpr int messages = 10000;
    int rejected = 0;
    for (int i = 0; i < messages; ++i) {
        v1::ClientMessage m;
        if (!m.ParseFromArray(body.data(), static_cast<int>(body.size()))) ++rejected;
    }
    spdlog::set_default_logger(previous);

    EXPECT_EQ(rejected, messages) << "invalid UTF-8 is unparseable, i.e. garbage";
    const ProtobufLogStats after = protobuf_log_stats();
    EXPECT_EQ(after.messages - before.messages, static_cast<std::uint64_t>(messages));
    EXPECT_EQ(after.suppressed - before.suppressed, static_cast<std::uint64_t>(messages - 3));
    const std::string text = out.str();
    EXPECT_EQ(count_lines(text), 3U) << text;
    EXPECT_NE(text.find("invalid UTF-8"), std::string::npos) << text;
}

}  // namespace
}  // namespace wake::daemon
