// wake-decode's JSON writer prints what nlohmann::ordered_json::dump() printed before (the
// goldens and the conformance tests were written against that), and valid JSON where nlohmann
// threw: bytes that are not UTF-8.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "json_writer.hpp"

namespace wake::decode::json {
namespace {

template <class T>
std::string printed(const T& v) {
    return to_json(v);
}

struct StringCase {
    const char* legend;
    std::string_view text;
    std::string_view expected;
};
constexpr StringCase string_cases[] = {
    {"plain ASCII", "Under way using engine", R"("Under way using engine")"},
    {"empty", "", R"("")"},
    {"quote and backslash (AIS's 6-bit alphabet has both)", R"(A"B\C)", R"("A\"B\\C")"},
    {"the short escapes", "\b\t\n\f\r", R"("\b\t\n\f\r")"},
    {"other control characters as \\u00xx, lower case", std::string_view{"\x00\x01\x1f", 3},
     R"("\u0000\u0001\u001f")"},
    {"DEL and slash as they are", "\x7f/", "\"\x7f/\""},
    {"UTF-8 of two, three and four bytes as it is", "\xc3\xa9\xe2\x82\xac\xf0\x9f\x9a\xa2",
     "\"\xc3\xa9\xe2\x82\xac\xf0\x9f\x9a\xa2\""},
    {"a lone continuation byte", "a\x80z", "\"a\xef\xbf\xbdz\""},
    {"0xFF and 0xFE", "\xff\xfe", "\"\xef\xbf\xbd\xef\xbf\xbd\""},
    {"an overlong form: each byte", "\xc0\xaf", "\"\xef\xbf\xbd\xef\xbf\xbd\""},
    {"a surrogate: each byte", "\xed\xa0\x80", "\"\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd\""},
    {"above U+10FFFF", "\xf4\x90\x80\x80", "\"\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd\""},
    {"a sequence cut by the end", "\xe2\x82", "\"\xef\xbf\xbd\xef\xbf\xbd\""},
    {"a sequence cut by ASCII", "\xe2\x82z", "\"\xef\xbf\xbd\xef\xbf\xbdz\""},
};

TEST(DecodeJsonWriter, EscapesStrings) {
    for (const StringCase& c : string_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(printed(c.text), c.expected);
    }
}

TEST(DecodeJsonWriter, EscapesValidUtf8AsNlohmannDoes) {
    for (const StringCase& c : string_cases) {
        SCOPED_TRACE(c.legend);
        // nlohmann throws on what is not UTF-8; where it does not, the two agree.
        std::string theirs;
        try {
            theirs = nlohmann::json(std::string{c.text}).dump();
        } catch (const nlohmann::json::type_error&) {
            continue;
        }
        EXPECT_EQ(printed(c.text), theirs);
    }
}

struct DoubleCase {
    const char* legend;
    double v;
    std::string_view expected;
};
const DoubleCase double_cases[] = {
    {"zero", 0.0, "0.0"},
    {"negative zero", -0.0, "-0.0"},
    {"whole numbers keep .0", 37800.0, "37800.0"},
    {"a tenth", 12.3, "12.3"},
    {"a negative degree", -1.3076, "-1.3076"},
    {"fixed down to 1e-4", 0.0001, "0.0001"},
    {"exponent below it, two digits at least", 0.00001, "1e-05"},
    {"fixed below 1e15", 999999999999999.0, "999999999999999.0"},
    {"exponent from 1e15", 1e15, "1e+15"},
    {"a three-digit exponent", 1.5e300, "1.5e+300"},
    {"a candump stamp", 1502984866.421964, "1502984866.421964"},
    // Grisu2's digits, not the shortest (0.001806625, -3.33226): what the goldens hold.
    {"PGN 127251 Rate of candumpSample3", 57812 * 3.125e-08, "0.0018066249999999999"},
    {"an AIS longitude", -3.33226, "-3.3322600000000002"},
    {"not a number", std::nan(""), "null"},
    {"infinity", std::numeric_limits<double>::infinity(), "null"},
    {"minus infinity", -std::numeric_limits<double>::infinity(), "null"},
};

TEST(DecodeJsonWriter, PrintsDoublesAsNlohmannDoes) {
    for (const DoubleCase& c : double_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(printed(c.v), c.expected);
        EXPECT_EQ(printed(c.v), nlohmann::json(c.v).dump());
    }
}

TEST(DecodeJsonWriter, PrintsEveryKindOfDecodedNumberAsNlohmannDoes) {
    // The scalings wake-decode prints: AIS degrees rounded to 6 places and tenths, NMEA 2000
    // resolutions (1e-4 rad, 1e-7 and 1e-16 degrees, 0.01 m/s, 3.125e-8 rad/s).
    const auto same = [](double v) { return printed(v) == nlohmann::json(v).dump(); };
    int differ = 0;
    for (std::int64_t i = -200000; i <= 200000; i += 7) {
        const auto x = static_cast<double>(i);
        differ += same(std::round(x * 97.0 / 600000.0 * 1e6) / 1e6) ? 0 : 1;
        differ += same(std::round(x / 10.0 * 10.0) / 10.0) ? 0 : 1;
        differ += same(x * 1e-4) && same(x * 1e-7) && same(x * 0.01) && same(x * 3.125e-8) &&
                          same(x * 123456789.0 * 1e-16)
                      ? 0
                      : 1;
    }
    EXPECT_EQ(differ, 0);
}

TEST(DecodeJsonWriter, TypesValuesAsNlohmannDoes) {
    std::string out;
    Writer w{out};
    ObjectWriter j{w};
    j.field("text", "fast")  // a literal is a string, not a bool
        .field("flag", true)
        .field("small", std::uint8_t{200})
        .field("signed", std::int8_t{-127})
        .field("wide", std::uint64_t{18446744073709551615U})
        .field("real", 9.8);
    ObjectWriter inner = j.object("fields");
    inner.close();
    j.close();
    w.flush();
    nlohmann::ordered_json theirs;
    theirs["text"] = "fast";
    theirs["flag"] = true;
    theirs["small"] = std::uint8_t{200};
    theirs["signed"] = std::int8_t{-127};
    theirs["wide"] = std::uint64_t{18446744073709551615U};
    theirs["real"] = 9.8;
    theirs["fields"] = nlohmann::ordered_json::object();
    EXPECT_EQ(out, theirs.dump());
}

TEST(DecodeJsonWriter, KeepsWhatIsLongerThanItsBuffer) {
    // A device name (a path) or a string of escapes longer than the writer's own buffer.
    const std::string long_text(3 * Writer::capacity + 7, 'x');
    EXPECT_EQ(printed(long_text), '"' + long_text + '"');
    const std::string controls(Writer::capacity, '\x01');
    std::string expected = "\"";
    for (std::size_t i = 0; i < controls.size(); ++i) expected += "\\u0001";
    EXPECT_EQ(printed(controls), expected + '"');
    std::string out = "kept ";
    {
        Writer w{out};
        for (int i = 0; i < 1000; ++i) write(w, i);
    }
    std::string digits = "kept ";
    for (int i = 0; i < 1000; ++i) digits += std::to_string(i);
    EXPECT_EQ(out, digits);
}

}  // namespace
}  // namespace wake::decode::json
