// Varints and zigzag (common/varint.hpp): the encodings at the group boundaries, the largest
// value, and the readers' answers on truncated and overlong input.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/varint.hpp"

namespace wake::common {
namespace {

std::string bytes(std::initializer_list<unsigned> b) {
    std::string s;
    for (const unsigned v : b) s.push_back(static_cast<char>(v));
    return s;
}

struct EncodeCase {
    const char* legend;
    std::uint64_t value;
    std::string encoded;
};
const std::vector<EncodeCase> encode_cases = {
    {"0 is one zero byte", 0, bytes({0x00})},
    {"1", 1, bytes({0x01})},
    {"127 is the largest one-byte value", 127, bytes({0x7F})},
    {"128 needs a continuation byte", 128, bytes({0x80, 0x01})},
    {"300, protobuf's own example", 300, bytes({0xAC, 0x02})},
    {"16383 is the largest two-byte value", 16383, bytes({0xFF, 0x7F})},
    {"16384 takes three", 16384, bytes({0x80, 0x80, 0x01})},
    {"2^32 - 1 takes five", 0xFFFF'FFFFU, bytes({0xFF, 0xFF, 0xFF, 0xFF, 0x0F})},
    {"max uint64 takes ten", std::numeric_limits<std::uint64_t>::max(),
     bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01})},
};

TEST(Varint, EncodesAndDecodesEveryBoundary) {
    for (const EncodeCase& c : encode_cases) {
        SCOPED_TRACE(c.legend);
        std::string out = "x";  // appended, never overwritten
        put_varint(out, c.value);
        EXPECT_EQ(out, "x" + c.encoded);

        char buffer[max_varint64_bytes] = {};
        char* end = put_varint(buffer, c.value);
        EXPECT_EQ(std::string(buffer, static_cast<std::size_t>(end - buffer)), c.encoded);

        std::uint64_t value = 0;
        EXPECT_EQ(read_varint(c.encoded, value), c.encoded.size());
        EXPECT_EQ(value, c.value);

        std::size_t at = 0;
        const std::string twice = c.encoded + c.encoded;
        ASSERT_TRUE(get_varint(twice, at, value));
        EXPECT_EQ(value, c.value);
        EXPECT_EQ(at, c.encoded.size());
        ASSERT_TRUE(get_varint(twice, at, value));
        EXPECT_EQ(at, twice.size());
        EXPECT_FALSE(get_varint(twice, at, value)) << "at the end";
    }
}

struct ReadCase {
    const char* legend;
    std::string data;
    std::size_t max_bytes;
    std::size_t expected;  // byte count, 0 incomplete, max_bytes + 1 overlong
};
const std::vector<ReadCase> read_cases = {
    {"empty input is incomplete", "", 5, 0},
    {"a lone continuation byte is incomplete", bytes({0x80}), 5, 0},
    {"four continuation bytes of five allowed are incomplete", bytes({0xFF, 0xFF, 0xFF, 0xFF}), 5,
     0},
    {"five continuation bytes of five allowed are overlong", bytes({0x80, 0x80, 0x80, 0x80, 0x80}),
     5, 6},
    {"six bytes ending well are still overlong at five",
     bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}), 5, 6},
    {"a zero padded to five bytes is five bytes", bytes({0x80, 0x80, 0x80, 0x80, 0x00}), 5, 5},
    {"eleven bytes are overlong for a uint64",
     bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}), 10, 11},
    {"bytes after the varint are not read", bytes({0x05, 0xFF, 0xFF}), 5, 1},
};

TEST(Varint, ReadsTruncatedAndOverlongInputAsSuch) {
    for (const ReadCase& c : read_cases) {
        SCOPED_TRACE(c.legend);
        std::uint64_t value = 0;
        EXPECT_EQ(read_varint(c.data, value, c.max_bytes), c.expected);
        const std::span<const std::uint8_t> span{
            reinterpret_cast<const std::uint8_t*>(c.data.data()), c.data.size()};
        EXPECT_EQ(read_varint(span, value, c.max_bytes), c.expected);
    }
}

TEST(Varint, GetVarintRefusesTruncatedAndOverlongAndLeavesItsPlace) {
    std::uint64_t value = 0;
    std::size_t at = 1;
    EXPECT_FALSE(get_varint(bytes({0x01, 0x80}), at, value)) << "truncated";
    EXPECT_EQ(at, 1U);
    at = 0;
    EXPECT_FALSE(get_varint(std::string(11, '\x80') + bytes({0x01}), at, value)) << "overlong";
    EXPECT_EQ(at, 0U);
    at = 3;
    EXPECT_FALSE(get_varint(bytes({0x01}), at, value)) << "past the end";
}

TEST(Zigzag, MapsSmallMagnitudesOfEitherSignToSmallNumbers) {
    EXPECT_EQ(zigzag(0), 0U);
    EXPECT_EQ(zigzag(-1), 1U);
    EXPECT_EQ(zigzag(1), 2U);
    EXPECT_EQ(zigzag(-2), 3U);
    EXPECT_EQ(zigzag(std::numeric_limits<std::int64_t>::max()), 0xFFFF'FFFF'FFFF'FFFEU);
    EXPECT_EQ(zigzag(std::numeric_limits<std::int64_t>::min()), 0xFFFF'FFFF'FFFF'FFFFU);
    for (const std::int64_t v :
         {std::int64_t{0}, std::int64_t{-1}, std::int64_t{65534}, std::int64_t{-65534},
          std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()}) {
        EXPECT_EQ(unzigzag(zigzag(v)), v);
    }
}

}  // namespace
}  // namespace wake::common
