// Modbus read requests and the checks on their answers; see modbus_frame.hpp.
#include "codec/modbus_frame.hpp"

namespace wake::codec::modbus {

namespace {

std::uint16_t be16(std::uint8_t hi, std::uint8_t lo) noexcept {
    return static_cast<std::uint16_t>((hi << 8U) | lo);
}

std::uint8_t hi(std::uint16_t v) noexcept {
    return static_cast<std::uint8_t>(v >> 8U);
}
std::uint8_t lo(std::uint16_t v) noexcept {
    return static_cast<std::uint8_t>(v & 0xFFU);
}

// An exception answer carries the request's function with its high bit set (Modbus Application
// Protocol v1.1b3 §7).
constexpr std::uint8_t exception_bit = 0x80;

AnswerCheck wrong(Mismatch m, std::size_t size, bool framing_lost = false) noexcept {
    AnswerCheck c;
    c.step = AnswerCheck::Step::mismatch;
    c.mismatch = m;
    c.size = size;
    c.framing_lost = framing_lost;
    return c;
}

AnswerCheck more(std::size_t size) noexcept {
    AnswerCheck c;
    c.size = size;
    return c;
}

/// The PDU of a whole answer of `size` bytes: function, then an exception code (§7) or a byte
/// count and the data (§6.1, §6.3, §6.4).
AnswerCheck check_pdu(const Request& q, std::span<const std::uint8_t> pdu,
                      std::size_t size) noexcept {
    AnswerCheck c;
    c.size = size;
    if (pdu.empty()) return wrong(Mismatch::length, size);
    if (pdu[0] == (q.function | exception_bit)) {
        if (pdu.size() != 2) return wrong(Mismatch::length, size);
        c.step = AnswerCheck::Step::exception;
        c.exception_code = pdu[1];
        return c;
    }
    if (pdu[0] != q.function) return wrong(Mismatch::function, size);
    const std::size_t n = answer_data_bytes(q);
    if (pdu.size() != 2 + n || pdu[1] != n) return wrong(Mismatch::length, size);
    c.step = AnswerCheck::Step::data;
    c.data = pdu.subspan(2);
    return c;
}

}  // namespace

std::string_view mismatch_name(Mismatch m) noexcept {
    switch (m) {
        case Mismatch::protocol_id:
            return "protocol_id";
        case Mismatch::length:
            return "length";
        case Mismatch::transaction_id:
            return "transaction_id";
        case Mismatch::unit_id:
            return "unit_id";
        case Mismatch::function:
            return "function";
    }
    return "length";
}

Request read_request(const Range& range, std::uint8_t unit, std::uint16_t transaction) noexcept {
    Request r;
    r.unit = unit;
    r.address = range.address;
    r.count = range.count;
    r.transaction = transaction;
    switch (range.table) {
        case Table::coils:
            r.function = 1;
            break;
        case Table::holding:
            r.function = 3;
            break;
        case Table::input:
            r.function = 4;
            break;
    }
    return r;
}

std::size_t answer_data_bytes(const Request& r) noexcept {
    return r.function == 1 ? (std::size_t{r.count} + 7) / 8 : std::size_t{r.count} * 2;
}

std::array<std::uint8_t, tcp_request_bytes> tcp_request(const Request& r) noexcept {
    // MBAP (Modbus Messaging on TCP/IP v1.0b §3.1.3): transaction, protocol 0, the length of
    // what follows (unit id and a PDU of 5), unit id; then function, address, quantity (Modbus
    // Application Protocol v1.1b3 §6.1, §6.3, §6.4).
    return {hi(r.transaction), lo(r.transaction), 0,           0,          0, 6, r.unit, r.function,
            hi(r.address),     lo(r.address),     hi(r.count), lo(r.count)};
}

std::array<std::uint8_t, rtu_request_bytes> rtu_request(const Request& r) noexcept {
    std::array<std::uint8_t, rtu_request_bytes> out{
        r.unit, r.function, hi(r.address), lo(r.address), hi(r.count), lo(r.count), 0, 0};
    const std::uint16_t crc = crc16(std::span{out}.first(6));
    out[6] = lo(crc);
    out[7] = hi(crc);
    return out;
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept {
    // Bit by bit as §6.2.2 describes it: a few hundred bytes a frame need no table.
    std::uint16_t crc = 0xFFFF;
    for (const std::uint8_t b : bytes) {
        crc ^= b;
        for (int i = 0; i < 8; ++i) {
            const bool lsb = (crc & 1U) != 0;
            crc = static_cast<std::uint16_t>(crc >> 1U);
            if (lsb) crc ^= 0xA001;
        }
    }
    return crc;
}

AnswerCheck check_tcp_answer(const Request& q, std::span<const std::uint8_t> r) noexcept {
    if (r.size() < mbap_header_bytes) return more(mbap_header_bytes);
    // Modbus Messaging on TCP/IP v1.0b §3.1.3: the protocol identifier is 0 for Modbus, and
    // the length counts the bytes that follow it, the unit id included. Another protocol's
    // frame, or a length no PDU can have (1..253 bytes, Modbus Application Protocol v1.1b3
    // §4.1), leaves nothing to find the next answer by.
    if (be16(r[2], r[3]) != 0) return wrong(Mismatch::protocol_id, mbap_header_bytes, true);
    const std::uint16_t length = be16(r[4], r[5]);
    if (length < 2 || length > 254) return wrong(Mismatch::length, mbap_header_bytes, true);
    const std::size_t size = 6 + std::size_t{length};
    if (r.size() < size) return more(size);
    // Whole and framed: what it answers. The server copies the transaction and unit
    // identifiers of the request into its answer (v1.0b §3.1.3, the MBAP table), so an answer
    // with others is an earlier request's, or another unit's (a gateway routing wrongly).
    if (be16(r[0], r[1]) != q.transaction) return wrong(Mismatch::transaction_id, size);
    if (r[6] != q.unit) return wrong(Mismatch::unit_id, size);
    return check_pdu(q, r.subspan(mbap_header_bytes, size - mbap_header_bytes), size);
}

AnswerCheck check_rtu_answer(const Request& q, std::span<const std::uint8_t> r) noexcept {
    // Slave address, function, then an exception code or a byte count (Modbus over Serial Line
    // v1.02 §2.5.1.1), so three bytes tell the frame's length; a CRC of two closes it.
    if (r.size() < 3) return more(3);
    std::size_t size = 0;
    if (r[1] == (q.function | exception_bit)) {
        size = 5;
    } else if (r[1] == q.function) {
        size = 5 + std::size_t{r[2]};
    } else {
        // No length to read it by: the line carries something else (or noise) until silent.
        return wrong(Mismatch::function, 2, true);
    }
    if (r.size() < size) return more(size);
    const std::span<const std::uint8_t> frame = r.first(size);
    if (crc16(frame.first(size - 2)) != be16(frame[size - 1], frame[size - 2])) {
        AnswerCheck c;
        c.step = AnswerCheck::Step::crc_error;
        c.size = size;
        return c;
    }
    // A slave answers with its own address (§2.2): another's answer is not this one.
    if (frame[0] != q.unit) return wrong(Mismatch::unit_id, size);
    return check_pdu(q, frame.subspan(1, size - 3), size);
}

void unpack_answer(const Request& q, std::span<const std::uint8_t> data,
                   std::span<std::uint16_t> out) noexcept {
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (q.function == 1) {
            out[i] = static_cast<std::uint16_t>((data[i / 8] >> (i % 8)) & 1U);
        } else {
            out[i] = be16(data[2 * i], data[2 * i + 1]);
        }
    }
}

}  // namespace wake::codec::modbus
