// The byte level of proto/wake/v1: length-delimited framing on TCP, its limits, and the
// errors a peer's bytes can have.
//
// TCP delivers a byte stream, not messages, so each message is preceded by its size as a
// protobuf varint (protobuf's delimited format). A reader must not trust that size: a client
// announcing 4 GiB would otherwise make the server reserve it. FrameReader accumulates bytes as
// they arrive, in any split, and hands out whole message bodies or a reason to hang up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <system_error>
#include <vector>

namespace google::protobuf {
class MessageLite;
}

namespace wake::stream {

/// Largest ClientMessage accepted (proto/wake/v1/stream.proto): a Subscribe naming a thousand
/// vessels is a few tens of kilobytes; anything larger is garbage.
inline constexpr std::size_t max_client_message_bytes = 64 * 1024;
/// Largest ServerMessage the client accepts: about 40 million particles in INT16.
inline constexpr std::size_t max_server_message_bytes = 256 * 1024 * 1024;
/// A size varint holds 7 bits per byte; 5 bytes cover 32 bits, as protobuf's own delimited
/// reader (ReadVarint32) allows. Longer is garbage even when the value would be small.
inline constexpr std::size_t max_size_varint_bytes = 5;

/// What can be wrong with a peer's bytes. A std::error_code enum (category "wake.wire").
enum class WireError {
    bad_varint = 1,   ///< size varint longer than max_size_varint_bytes
    oversize,         ///< announced size above the reader's limit
    unparseable,      ///< body is not a valid protobuf message of the expected type
    unknown_message,  ///< parses, but no oneof member this side knows is set
    bad_subscribe,    ///< a Subscribe with an out-of-range value
};
[[nodiscard]] const std::error_category& wire_category() noexcept;
[[nodiscard]] std::error_code make_error_code(WireError e) noexcept;

/// Serializes `msg` preceded by its size varint: what goes on the socket.
[[nodiscard]] std::string serialize_delimited(const google::protobuf::MessageLite& msg);
/// The same, appended to `out`.
void append_delimited(std::string& out, const google::protobuf::MessageLite& msg);

/// Incremental reader of a delimited stream with a size limit.
class FrameReader {
public:
    explicit FrameReader(std::size_t max_body_bytes) noexcept : max_body_(max_body_bytes) {}

    /// Writable space of at least `min_bytes` for the next socket read; then commit() the bytes
    /// read. Grows towards the current message's size as its bytes arrive (never more than
    /// about twice what is buffered, nor beyond what the message still needs), never to the
    /// announced size at once.
    [[nodiscard]] std::span<std::uint8_t> prepare(std::size_t min_bytes = 4096);
    void commit(std::size_t n) noexcept;

    enum class Status : std::uint8_t { message, need_more, bad_varint, oversize };
    struct Next {
        Status status = Status::need_more;
        std::span<const std::uint8_t> body;  ///< valid until the next prepare()
    };
    /// The next complete message body, or need_more, or the error that ends the stream.
    /// After an error the reader stays in it.
    [[nodiscard]] Next next() noexcept;

    /// Bytes still needed to finish the message under way (at least 1 when unknown).
    [[nodiscard]] std::size_t missing() const noexcept;
    [[nodiscard]] std::size_t buffered() const noexcept { return end_ - begin_; }
    /// Bytes of memory the buffer holds (for tests of the growth rule).
    [[nodiscard]] std::size_t capacity() const noexcept { return buf_.capacity(); }

private:
    std::size_t max_body_;
    std::vector<std::uint8_t> buf_;
    std::size_t begin_ = 0;             // first unconsumed byte
    std::size_t end_ = 0;               // one past the last received byte
    Status error_ = Status::need_more;  // need_more: no error
};

}  // namespace wake::stream

template <>
struct std::is_error_code_enum<wake::stream::WireError> : std::true_type {};
