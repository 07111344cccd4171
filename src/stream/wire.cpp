// Length-delimited framing and wire errors; see wire.hpp.
#include "stream/wire.hpp"

#include <algorithm>
#include <cassert>

#include <google/protobuf/message_lite.h>

#include "common/varint.hpp"

namespace wake::stream {

namespace {

class WireCategory final : public std::error_category {
public:
    [[nodiscard]] const char* name() const noexcept override { return "wake.wire"; }
    [[nodiscard]] std::string message(int e) const override {
        switch (static_cast<WireError>(e)) {
            case WireError::bad_varint:
                return "bad_varint: size varint longer than 5 bytes";
            case WireError::oversize:
                return "oversize: message larger than the limit";
            case WireError::unparseable:
                return "unparseable: not a valid protobuf message";
            case WireError::unknown_message:
                return "unknown_message: no known message in the envelope";
            case WireError::bad_subscribe:
                return "bad_subscribe: value out of range";
        }
        return "unknown wire error";
    }
};

}  // namespace

const std::error_category& wire_category() noexcept {
    static const WireCategory category;
    return category;
}

std::error_code make_error_code(WireError e) noexcept {
    return {static_cast<int>(e), wire_category()};
}

void append_delimited(std::string& out, const google::protobuf::MessageLite& msg) {
    const std::size_t size = msg.ByteSizeLong();
    common::put_varint(out, size);
    const std::size_t at = out.size();
    out.resize(at + size);
    // ByteSizeLong() above cached the sizes this relies on.
    msg.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(out.data() + at));
}

std::string serialize_delimited(const google::protobuf::MessageLite& msg) {
    std::string out;
    append_delimited(out, msg);
    return out;
}

std::span<std::uint8_t> FrameReader::prepare(std::size_t min_bytes) {
    // Move the unconsumed tail to the front so the buffer only ever holds one message or so.
    if (begin_ > 0) {
        std::copy(buf_.begin() + static_cast<std::ptrdiff_t>(begin_),
                  buf_.begin() + static_cast<std::ptrdiff_t>(end_), buf_.begin());
        end_ -= begin_;
        begin_ = 0;
    }
    // The announced size is the peer's word, not bytes in hand: a client library reserving
    // a 256 MiB announcement up front lets any server (or anything on the path) cost it that
    // much memory for 5 bytes. The space offered grows with what has arrived instead (at most
    // doubling the buffer per read), so memory follows the bytes actually received, and a
    // message of n bytes costs about log2(n / min_bytes) reallocations.
    const std::size_t space = std::clamp(missing(), min_bytes, std::max(min_bytes, end_));
    if (buf_.size() - end_ < space) buf_.resize(end_ + space);
    return {buf_.data() + end_, buf_.size() - end_};
}

void FrameReader::commit(std::size_t n) noexcept {
    assert(end_ + n <= buf_.size());
    end_ += n;
}

FrameReader::Next FrameReader::next() noexcept {
    if (error_ != Status::need_more) return {error_, {}};
    const std::span<const std::uint8_t> data{buf_.data() + begin_, end_ - begin_};
    std::uint64_t size = 0;
    const std::size_t header = common::read_varint(data, size, max_size_varint_bytes);
    if (header == 0) return {Status::need_more, {}};
    if (header > max_size_varint_bytes) {
        error_ = Status::bad_varint;
        return {error_, {}};
    }
    if (size > max_body_) {
        error_ = Status::oversize;
        return {error_, {}};
    }
    if (data.size() - header < size) return {Status::need_more, {}};
    begin_ += header + static_cast<std::size_t>(size);
    return {Status::message, data.subspan(header, static_cast<std::size_t>(size))};
}

std::size_t FrameReader::missing() const noexcept {
    const std::span<const std::uint8_t> data{buf_.data() + begin_, end_ - begin_};
    std::uint64_t size = 0;
    const std::size_t header = common::read_varint(data, size, max_size_varint_bytes);
    if (header == 0 || header > max_size_varint_bytes || size > max_body_) return 1;
    const std::size_t have = data.size() - header;
    return size > have ? static_cast<std::size_t>(size) - have : 1;
}

}  // namespace wake::stream
