// A small JSON writer for wake-decode's lines: values appended to a std::string, so printing a
// decoded message costs a few appends into a buffer that is written out in big chunks, instead
// of a tree of nlohmann::json nodes and an iostream per line (85-90 % of wake-decode's time
// when it printed that way; docs/performance.md).
//
// The output is byte for byte what nlohmann::ordered_json::dump() printed before, which the
// goldens and the tools that compare with gpsdecode and analyzerjs were written against:
//   - integers in decimal, booleans as true/false;
//   - doubles as nlohmann prints them (its Grisu2 digits: round-trip exact, not always the
//     shortest, -3.3322600000000002 for -3.33226; fixed notation from 1e-4 up to 1e15, with
//     ".0" on whole numbers, and 1e-05 / 1e+15 outside), non-finite ones as null;
//   - strings with `"`, `\` and the control characters below 0x20 escaped (\b \t \n \f \r,
//     the others as \u00xx), everything else as it is. Where nlohmann threw on bytes that are
//     not UTF-8 (and wake-decode died on them: a tag block's `s:` is any byte but `,*\`), each
//     byte that does not begin a well-formed UTF-8 sequence becomes U+FFFD, so a line is always
//     valid JSON.
#pragma once

#include <cassert>
#include <charconv>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>

namespace wake::decode::json {

/// `text` as a quoted JSON string.
void append(std::string& out, std::string_view text);
/// Whether `text` holds a byte that a JSON string cannot hold as it is.
[[nodiscard]] bool needs_escape(std::string_view text) noexcept;
inline void append(std::string& out, const char* text) {
    append(out, std::string_view{text});
}
inline void append(std::string& out, const std::string& text) {
    append(out, std::string_view{text});
}
/// A number as nlohmann::json prints a double (see above).
void append(std::string& out, double v);
inline void append(std::string& out, bool v) {
    out += v ? std::string_view{"true"} : std::string_view{"false"};
}
template <std::integral T>
requires(!std::same_as<T, bool>) void append(std::string& out, T v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

/// One object being written into `out`: fields in the order they are given, then close().
/// Values are typed as nlohmann types them: a bool is true/false, any other integer a number.
class ObjectWriter {
public:
    explicit ObjectWriter(std::string& out) : out_(out) { out_.push_back('{'); }

    template <class T>
    ObjectWriter& field(std::string_view key, const T& value) {
        put_key(key);
        json::append(out_, value);
        return *this;
    }
    /// Begins an object under `key`: write its fields through the returned writer, close it,
    /// then go on with this one.
    [[nodiscard]] ObjectWriter object(std::string_view key) {
        put_key(key);
        return ObjectWriter{out_};
    }
    void close() { out_.push_back('}'); }

private:
    /// Keys are names this code chooses (gpsd's, canboat's, the codec's): ASCII that needs
    /// no escaping, so they are copied as they are, with the comma and quotes in one append.
    void put_key(std::string_view key) {
        assert(!needs_escape(key));
        char buf[max_short_key + 4];
        if (key.size() > max_short_key) {
            out_.append(first_ ? "\"" : ",\"").append(key).append("\":");
        } else {
            std::size_t n = 0;
            if (!first_) buf[n++] = ',';
            buf[n++] = '"';
            std::memcpy(buf + n, key.data(), key.size());
            n += key.size();
            buf[n++] = '"';
            buf[n++] = ':';
            out_.append(buf, n);
        }
        first_ = false;
    }

    static constexpr std::size_t max_short_key = 44;
    std::string& out_;
    bool first_ = true;
};

}  // namespace wake::decode::json
