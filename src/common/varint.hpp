// Protobuf's base-128 varints (protobuf encoding guide: 7 bits per byte, least significant
// group first, the high bit set on all but the last) and its zigzag, written once for every
// module that frames or packs bytes: the stream's size prefixes and packed particle fields, the
// ShipState datagram records, the bridge simulator that writes them and the tests.
//
// Header-only and pure (the standard library alone, tests/unit/common/purity_test), so that a
// user gains no link dependency: the codec and the render client's library include it alike.
// Every reader takes bytes a peer chose: it checks the end before every byte and refuses a
// varint longer than the limit its caller gives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace wake::common {

/// A 64-bit varint takes at most 10 bytes.
inline constexpr std::size_t max_varint64_bytes = 10;

/// Zigzag, as protobuf's sint64: small magnitudes of either sign get short varints.
[[nodiscard]] constexpr std::uint64_t zigzag(std::int64_t v) noexcept {
    return (static_cast<std::uint64_t>(v) << 1U) ^ static_cast<std::uint64_t>(v >> 63);
}
[[nodiscard]] constexpr std::int64_t unzigzag(std::uint64_t z) noexcept {
    return static_cast<std::int64_t>(z >> 1U) ^ -static_cast<std::int64_t>(z & 1U);
}

/// Appends `n` as a base-128 varint.
inline void put_varint(std::string& out, std::uint64_t n) {
    while (n >= 0x80U) {
        out.push_back(static_cast<char>((n & 0x7FU) | 0x80U));
        n >>= 7U;
    }
    out.push_back(static_cast<char>(n));
}

/// put_varint into a buffer with room for it (max_varint64_bytes); returns the byte after.
inline char* put_varint(char* w, std::uint64_t n) noexcept {
    while (n >= 0x80U) {
        *w++ = static_cast<char>((n & 0x7FU) | 0x80U);
        n >>= 7U;
    }
    *w++ = static_cast<char>(n);
    return w;
}

namespace detail {

template <typename Byte>
[[nodiscard]] constexpr std::size_t read_varint(const Byte* data, std::size_t size,
                                                std::uint64_t& value,
                                                std::size_t max_bytes) noexcept {
    value = 0;
    const std::size_t n = size < max_bytes ? size : max_bytes;
    for (std::size_t i = 0; i < n; ++i) {
        const auto byte = static_cast<std::uint8_t>(data[i]);
        value |= static_cast<std::uint64_t>(byte & 0x7FU) << (7U * i);
        if ((byte & 0x80U) == 0U) return i + 1;
    }
    return size >= max_bytes ? max_bytes + 1 : 0;
}

}  // namespace detail

/// Decodes the varint at the front of `data`, of at most `max_bytes` bytes (at most
/// max_varint64_bytes; 5 for a 32-bit size as protobuf's ReadVarint32). Returns its byte
/// count, 0 when `data` ends before it does, or max_bytes + 1 when it runs longer: garbage
/// even where the value would be small. `value` holds the varint only when the count is valid.
[[nodiscard]] constexpr std::size_t read_varint(
    std::span<const std::uint8_t> data, std::uint64_t& value,
    std::size_t max_bytes = max_varint64_bytes) noexcept {
    return detail::read_varint(data.data(), data.size(), value, max_bytes);
}
[[nodiscard]] constexpr std::size_t read_varint(
    std::string_view data, std::uint64_t& value,
    std::size_t max_bytes = max_varint64_bytes) noexcept {
    return detail::read_varint(data.data(), data.size(), value, max_bytes);
}

/// Reads a varint at `at` of `bytes`, advancing `at` past it; false if it runs past the end or
/// past max_varint64_bytes (then `at` is left as it was).
[[nodiscard]] constexpr bool get_varint(std::string_view bytes, std::size_t& at,
                                        std::uint64_t& out) noexcept {
    if (at > bytes.size()) return false;
    const std::size_t n = read_varint(bytes.substr(at), out);
    if (n == 0 || n > max_varint64_bytes) return false;
    at += n;
    return true;
}

}  // namespace wake::common
