// A Modbus master's read requests as bytes, and every answer checked against the request it
// answers before a register of it is believed: over TCP (the MBAP header) and over an RTU
// serial line (slave address and CRC). Pure, so that each wrong answer a hostile or confused
// slave can send is tested byte for byte; the polling (ingest/modbus_client.hpp) does the I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "codec/modbus.hpp"

namespace wake::codec::modbus {

/// Why an answer is not the one to the request just sent. The first check that fails names
/// it; they run as check_tcp_answer and check_rtu_answer say.
enum class Mismatch : std::uint8_t {
    protocol_id,     ///< TCP: the MBAP protocol identifier is not 0 (Modbus)
    length,          ///< a length (MBAP length, byte count) that is not the request's answer's
    transaction_id,  ///< TCP: not the transaction identifier of the request
    unit_id,         ///< not the unit (TCP) or slave address (RTU) asked
    function,        ///< neither the request's function nor its exception (function + 0x80)
};
inline constexpr std::size_t mismatch_count = 5;
/// "protocol_id", "length", "transaction_id", "unit_id", "function": the metric's labels.
[[nodiscard]] std::string_view mismatch_name(Mismatch m) noexcept;

/// One read request: function 1 (coils), 3 (holding) or 4 (input registers).
struct Request {
    std::uint8_t unit = 1;
    std::uint8_t function = 3;
    std::uint16_t address = 0;
    std::uint16_t count = 1;
    std::uint16_t transaction = 0;  ///< TCP only
};
/// The request that reads `range` from `unit`.
[[nodiscard]] Request read_request(const Range& range, std::uint8_t unit,
                                   std::uint16_t transaction) noexcept;

/// Data bytes of a right answer: two a register (Modbus Application Protocol v1.1b3 §6.3,
/// §6.4), one bit a coil in whole bytes (§6.1).
[[nodiscard]] std::size_t answer_data_bytes(const Request& request) noexcept;

inline constexpr std::size_t mbap_header_bytes = 7;  ///< Modbus Messaging on TCP/IP v1.0b §3.1.3
inline constexpr std::size_t tcp_request_bytes = mbap_header_bytes + 5;
inline constexpr std::size_t rtu_request_bytes = 8;  ///< address, PDU of 5, CRC
/// The largest answer a read can get: the PDU is at most 253 bytes (Modbus Application Protocol
/// v1.1b3 §4.1), after an MBAP header or between an RTU address and CRC.
inline constexpr std::size_t max_answer_bytes = mbap_header_bytes + 253;

[[nodiscard]] std::array<std::uint8_t, tcp_request_bytes> tcp_request(const Request& r) noexcept;
[[nodiscard]] std::array<std::uint8_t, rtu_request_bytes> rtu_request(const Request& r) noexcept;

/// CRC-16/MODBUS of `bytes` (Modbus over Serial Line v1.02 §6.2.2: polynomial 0xA001
/// reflected, initial value 0xFFFF); a frame carries it low byte first (§2.5.1.2).
[[nodiscard]] std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept;

/// Where reading an answer stands, given the bytes received since the request was sent.
struct AnswerCheck {
    enum class Step : std::uint8_t {
        more,       ///< read until `size` bytes are in, then check again
        data,       ///< the right answer: `data` holds its registers or coils as sent
        exception,  ///< the slave's exception to this request, `exception_code` (any, 0..255)
        mismatch,   ///< an answer, but not to this request (`mismatch`)
        crc_error,  ///< RTU: the frame's CRC is wrong
    };
    Step step = Step::more;
    /// The answer's size in bytes as far as known; for `mismatch` and `crc_error` the bytes
    /// that are the answer (the rest, if any, is not).
    std::size_t size = 0;
    Mismatch mismatch = Mismatch::length;
    /// With a mismatch: where the next answer starts is unknown (a length not to be trusted,
    /// an RTU function whose frame length is unknown); what follows has to be thrown away
    /// (TCP: the connection; RTU: the line until it is silent).
    bool framing_lost = false;
    std::uint8_t exception_code = 0;
    std::span<const std::uint8_t> data;
};

/// `received` (the bytes so far, from the first of the answer) checked against `request` over
/// TCP. The MBAP length is trusted for framing only within 2..254 (a unit id and a PDU of
/// 1..253 bytes); the whole answer is then checked field by field.
[[nodiscard]] AnswerCheck check_tcp_answer(const Request& request,
                                           std::span<const std::uint8_t> received) noexcept;
/// The same over an RTU line: the frame's length follows from its function and byte count,
/// and its CRC is checked before its address, function or lengths are believed.
[[nodiscard]] AnswerCheck check_rtu_answer(const Request& request,
                                           std::span<const std::uint8_t> received) noexcept;

/// A right answer's `data` as `count` values: registers big-endian (§4.2), coils one a value,
/// 0 or 1, the first coil in the first byte's least significant bit (§6.1).
void unpack_answer(const Request& request, std::span<const std::uint8_t> data,
                   std::span<std::uint16_t> out) noexcept;

}  // namespace wake::codec::modbus
