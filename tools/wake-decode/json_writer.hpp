// A small JSON writer for wake-decode's lines: values written through a buffer of the writer's
// own into a std::string, so printing a decoded message costs a few stores per field and one
// append into the caller's string, instead of a tree of nlohmann::json nodes and an iostream
// per line (85-90 % of wake-decode's time when it printed that way; docs/performance.md).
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

/// Text for a std::string, gathered in a buffer of its own: a value costs a few stores rather
/// than a call into std::string. The buffer goes into the string in one append when it is full
/// and at flush() (the destructor flushes too).
class Writer {
public:
    static constexpr std::size_t capacity = 2048;

    explicit Writer(std::string& out) noexcept : out_(out) {}
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;
    ~Writer() { flush(); }

    void put(char c) {
        if (used_ == capacity) flush();
        buf_[used_++] = c;
    }
    void put(std::string_view text) {
        if (text.size() > capacity - used_) {
            flush();
            if (text.size() > capacity) {
                out_.append(text);
                return;
            }
        }
        std::memcpy(buf_ + used_, text.data(), text.size());
        used_ += text.size();
    }
    /// Room for `n` (at most `capacity`) bytes: write up to `n` at the pointer, then commit()
    /// as many as were written.
    [[nodiscard]] char* room(std::size_t n) {
        assert(n <= capacity);
        if (n > capacity - used_) flush();
        return buf_ + used_;
    }
    void commit(std::size_t n) noexcept { used_ += n; }
    void flush() {
        out_.append(buf_, used_);
        used_ = 0;
    }

private:
    std::string& out_;
    std::size_t used_ = 0;
    char buf_[capacity];
};

/// Whether `text` holds a byte that a JSON string cannot hold as it is.
[[nodiscard]] bool needs_escape(std::string_view text) noexcept;

/// `text` as a quoted JSON string.
void write(Writer& w, std::string_view text);
inline void write(Writer& w, const char* text) {
    write(w, std::string_view{text});
}
inline void write(Writer& w, const std::string& text) {
    write(w, std::string_view{text});
}
/// A number as nlohmann::json prints a double (see above).
void write(Writer& w, double v);
inline void write(Writer& w, bool v) {
    w.put(v ? std::string_view{"true"} : std::string_view{"false"});
}
template <std::integral T>
requires(!std::same_as<T, bool>) void write(Writer& w, T v) {
    constexpr std::size_t digits = 24;  // 20 for 2^64, a sign
    char* p = w.room(digits);
    const auto r = std::to_chars(p, p + digits, v);
    w.commit(static_cast<std::size_t>(r.ptr - p));
}

/// One value alone, as a string (for tests and the odd caller).
template <class T>
[[nodiscard]] std::string to_json(const T& value) {
    std::string out;
    {
        Writer w{out};
        write(w, value);
    }
    return out;
}

/// One object being written: fields in the order they are given, then close(). Values are
/// typed as nlohmann types them: a bool is true/false, any other integer a number.
class ObjectWriter {
public:
    explicit ObjectWriter(Writer& w) : w_(w) { w_.put('{'); }

    template <class T>
    ObjectWriter& field(std::string_view key, const T& value) {
        put_key(key);
        json::write(w_, value);
        return *this;
    }
    /// Begins an object under `key`: write its fields through the returned writer, close it,
    /// then go on with this one.
    [[nodiscard]] ObjectWriter object(std::string_view key) {
        put_key(key);
        return ObjectWriter{w_};
    }
    void close() { w_.put('}'); }

private:
    /// Keys are names this code chooses (gpsd's, canboat's, the codec's): short ASCII that
    /// needs no escaping, copied as it is with its comma and quotes.
    void put_key(std::string_view key) {
        assert(!needs_escape(key) && key.size() <= max_key);
        char* p = w_.room(max_key + 4);
        std::size_t n = 0;
        if (!first_) p[n++] = ',';
        p[n++] = '"';
        std::memcpy(p + n, key.data(), key.size());
        n += key.size();
        p[n++] = '"';
        p[n++] = ':';
        w_.commit(n);
        first_ = false;
    }

    static constexpr std::size_t max_key = 128;
    Writer& w_;
    bool first_ = true;
};

}  // namespace wake::decode::json
