// The tools' `--size WxH` (common/picture_size.hpp): two integers in [16, max], nothing else.
#include <gtest/gtest.h>

#include <optional>
#include <string_view>

#include "common/picture_size.hpp"

namespace wake::common {
namespace {

struct Case {
    const char* legend;
    std::string_view text;
    std::optional<PictureSize> expected;
};

TEST(PictureSize, TakesWxHWithinItsBoundsAndNothingElse) {
    const Case cases[] = {
        {"the usual", "1280x720", PictureSize{1280, 720}},
        {"the smallest", "16x16", PictureSize{16, 16}},
        {"the largest", "8192x8192", PictureSize{8192, 8192}},
        {"one side too small", "15x100", std::nullopt},
        {"one side too large", "100x8193", std::nullopt},
        {"no x", "1280", std::nullopt},
        {"upper-case X", "1280X720", std::nullopt},
        {"something after", "1280x720px", std::nullopt},
        {"a space", "1280 x720", std::nullopt},
        {"negative", "-16x16", std::nullopt},
        {"a sign", "+16x16", std::nullopt},
        {"empty sides", "x", std::nullopt},
        {"a fraction", "16.5x16", std::nullopt},
        {"beyond int", "99999999999x16", std::nullopt},
        {"empty", "", std::nullopt},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto got = parse_picture_size(c.text, 8192);
        ASSERT_EQ(got.has_value(), c.expected.has_value());
        if (got) {
            EXPECT_EQ(got->width, c.expected->width);
            EXPECT_EQ(got->height, c.expected->height);
        }
    }
    EXPECT_EQ(picture_size_problem("1280x720", 8192), "");
    EXPECT_EQ(picture_size_problem("20000x20", 16384), "expected WxH, each 16..16384");
}

}  // namespace
}  // namespace wake::common
