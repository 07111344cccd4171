// common::Result and SetupResult (common/result.hpp, common/setup_error.hpp): a value, an error
// with a message, nothing (void) and a move-only value, each read back the ways callers do.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/result.hpp"
#include "common/setup_error.hpp"

namespace wake::common {
namespace {

enum class Why : std::uint8_t { short_read, bad_byte };

Result<int, Why> parse_digit(char c) {
    if (c == '\0') return Why::short_read;
    if (c < '0' || c > '9') return Why::bad_byte;
    return c - '0';
}

SetupResult<std::string> host_of(std::string_view uri) {
    if (uri.empty()) return SetupError{"missing host"};
    if (uri == "unreadable") return SetupError{"cannot be read", SetupError::Kind::unreadable};
    return std::string{uri};
}

SetupResult<> check_port(int port) {
    if (port < 1 || port > 65535) return SetupError{"port out of 1..65535"};
    return {};
}

SetupResult<std::unique_ptr<int>> boxed(int v) {
    if (v < 0) return SetupError{"negative"};
    return std::make_unique<int>(v);
}

struct DigitCase {
    const char* legend;
    char input;
    bool ok;
    int value;
    Why why;
};
const std::vector<DigitCase> digit_cases = {
    {"a digit is its value", '7', true, 7, {}},
    {"zero is a value, not an error", '0', true, 0, {}},
    {"nothing to read", '\0', false, 0, Why::short_read},
    {"a letter", 'x', false, 0, Why::bad_byte},
};

TEST(CommonResult, HoldsAValueOrAnEnumError) {
    for (const DigitCase& c : digit_cases) {
        SCOPED_TRACE(c.legend);
        const Result<int, Why> r = parse_digit(c.input);
        ASSERT_EQ(r.has_value(), c.ok);
        EXPECT_EQ(static_cast<bool>(r), c.ok);
        if (c.ok) {
            EXPECT_EQ(r.value(), c.value);
            EXPECT_EQ(*r, c.value);
        } else {
            EXPECT_EQ(r.error(), c.why);
        }
        EXPECT_EQ(r.value_or(-1), c.ok ? c.value : -1);
    }
}

struct SetupCase {
    const char* legend;
    std::string_view uri;
    bool ok;
    std::string message;
    SetupError::Kind kind;
};
const std::vector<SetupCase> setup_cases = {
    {"a host", "127.0.0.1", true, "", SetupError::Kind::invalid},
    {"empty: invalid by default", "", false, "missing host", SetupError::Kind::invalid},
    {"an unreadable kind kept", "unreadable", false, "cannot be read",
     SetupError::Kind::unreadable},
};

TEST(CommonResult, SetupErrorsCarryMessageAndKind) {
    for (const SetupCase& c : setup_cases) {
        SCOPED_TRACE(c.legend);
        SetupResult<std::string> r = host_of(c.uri);
        ASSERT_EQ(r.has_value(), c.ok);
        if (c.ok) {
            EXPECT_EQ(r->size(), c.uri.size());
            EXPECT_EQ(std::move(r).value_or("fallback"), c.uri);
            continue;
        }
        EXPECT_EQ(r.error().message, c.message);
        EXPECT_EQ(r.error().kind, c.kind);
        EXPECT_EQ(r.value_or("fallback"), "fallback");
        // An rvalue hands its error on without a copy: the message moves out.
        const SetupError moved = std::move(r).error();
        EXPECT_EQ(moved.message, c.message);
    }
}

TEST(CommonResult, VoidIsSuccessOrError) {
    EXPECT_TRUE(check_port(1).has_value());
    EXPECT_TRUE(check_port(65535).has_value());
    const SetupResult<> low = check_port(0);
    ASSERT_FALSE(low.has_value());
    EXPECT_EQ(low.error().message, "port out of 1..65535");
    EXPECT_EQ(low.error().kind, SetupError::Kind::invalid);
    const Result<void, Why> e{Why::bad_byte};
    ASSERT_FALSE(e);
    EXPECT_EQ(e.error(), Why::bad_byte);
}

TEST(CommonResult, MoveOnlyValueMovesOut) {
    SetupResult<std::unique_ptr<int>> r = boxed(42);
    ASSERT_TRUE(r);
    ASSERT_NE(r.value(), nullptr);
    EXPECT_EQ(**r, 42);
    const std::unique_ptr<int> taken = std::move(r).value();
    ASSERT_NE(taken, nullptr);
    EXPECT_EQ(*taken, 42);
    const SetupResult<std::unique_ptr<int>> bad = boxed(-1);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message, "negative");
}

TEST(CommonResult, KindNamesAreTheMetricLabels) {
    EXPECT_STREQ(kind_name(SetupError::Kind::unreadable), "unreadable");
    EXPECT_STREQ(kind_name(SetupError::Kind::syntax), "syntax");
    EXPECT_STREQ(kind_name(SetupError::Kind::invalid), "invalid");
}

}  // namespace
}  // namespace wake::common
