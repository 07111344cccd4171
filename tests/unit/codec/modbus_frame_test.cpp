// A Modbus master's requests byte for byte, and every answer a wrong or hostile slave can send
// told from the right one, with its exact reason: codec/modbus_frame.hpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "codec/modbus_frame.hpp"

namespace {

namespace mb = wake::codec::modbus;
using Bytes = std::vector<std::uint8_t>;
using Step = mb::AnswerCheck::Step;

/// An MBAP header (transaction, protocol, length, unit) and `pdu`, as Modbus Messaging on
/// TCP/IP v1.0b §3.1.3 lays them out.
Bytes mbap(std::uint16_t transaction, std::uint16_t protocol, std::uint16_t length,
           std::uint8_t unit, const Bytes& pdu) {
    Bytes b{static_cast<std::uint8_t>(transaction >> 8),
            static_cast<std::uint8_t>(transaction),
            static_cast<std::uint8_t>(protocol >> 8),
            static_cast<std::uint8_t>(protocol),
            static_cast<std::uint8_t>(length >> 8),
            static_cast<std::uint8_t>(length),
            unit};
    for (const std::uint8_t x : pdu) b.push_back(x);  // not insert(): GCC 12's -Warray-bounds
    return b;
}

/// An RTU frame: `body` (address and PDU) and its CRC, low byte first; `crc_xor` spoils it.
Bytes rtu(const Bytes& body, std::uint16_t crc_xor = 0) {
    Bytes b = body;
    const std::uint16_t crc = mb::crc16(body) ^ crc_xor;
    b.push_back(static_cast<std::uint8_t>(crc & 0xFFU));
    b.push_back(static_cast<std::uint8_t>(crc >> 8));
    return b;
}

TEST(ModbusFrame, RequestsAreTheProtocolsBytes) {
    const mb::Range holding{mb::Table::holding, 0, 10};
    // The request of Modbus over Serial Line's example, CRC C5 CD (v1.02 §6.2.2's algorithm).
    const auto r = mb::rtu_request(mb::read_request(holding, 1, 0));
    EXPECT_EQ(Bytes(r.begin(), r.end()), (Bytes{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A, 0xC5, 0xCD}));
    const auto t = mb::tcp_request(mb::read_request({mb::Table::input, 0x1234, 125}, 7, 0xBEEF));
    EXPECT_EQ(Bytes(t.begin(), t.end()),
              (Bytes{0xBE, 0xEF, 0, 0, 0, 6, 7, 0x04, 0x12, 0x34, 0x00, 0x7D}));
    const auto c = mb::tcp_request(mb::read_request({mb::Table::coils, 3, 10}, 1, 1));
    EXPECT_EQ(c[7], 0x01);
    EXPECT_EQ(mb::answer_data_bytes(mb::read_request({mb::Table::coils, 3, 10}, 1, 1)), 2U);
    EXPECT_EQ(mb::answer_data_bytes(mb::read_request({mb::Table::coils, 3, 16}, 1, 1)), 2U);
    EXPECT_EQ(mb::answer_data_bytes(mb::read_request({mb::Table::coils, 3, 17}, 1, 1)), 3U);
    EXPECT_EQ(mb::answer_data_bytes(mb::read_request(holding, 1, 1)), 20U);
}

struct AnswerCase {
    const char* legend;
    Bytes received;
    Step step;
    std::size_t size;
    mb::Mismatch mismatch = mb::Mismatch::length;  ///< with Step::mismatch
    bool framing_lost = false;
    std::uint8_t exception_code = 0;  ///< with Step::exception
};

void expect_case(const AnswerCase& c, const mb::AnswerCheck& got) {
    EXPECT_EQ(got.step, c.step);
    EXPECT_EQ(got.size, c.size);
    if (c.step == Step::mismatch) {
        EXPECT_EQ(mb::mismatch_name(got.mismatch), mb::mismatch_name(c.mismatch));
        EXPECT_EQ(got.framing_lost, c.framing_lost);
    }
    if (c.step == Step::exception) {
        EXPECT_EQ(got.exception_code, c.exception_code);
    }
}

// Holding registers 0..1 of unit 1, transaction 7.
const mb::Request tcp_q = mb::read_request({mb::Table::holding, 0, 2}, 1, 7);
const Bytes data_pdu{0x03, 0x04, 0xAA, 0xBB, 0xCC, 0xDD};

TEST(ModbusFrame, TcpAnswersAreCheckedFieldByField) {
    using M = mb::Mismatch;
    const AnswerCase cases[] = {
        {"the right answer", mbap(7, 0, 7, 1, data_pdu), Step::data, 13},
        {"part of the MBAP header", Bytes{0, 7, 0, 0, 0}, Step::more, 7},
        {"the header, the PDU to come", mbap(7, 0, 7, 1, {}), Step::more, 13},
        {"the header and part of the PDU", mbap(7, 0, 7, 1, {0x03, 0x04, 0xAA}), Step::more, 13},
        {"exception code 0, which v1.1b3 §7 does not define", mbap(7, 0, 3, 1, {0x83, 0}),
         Step::exception, 9, M::length, false, 0},
        {"exception code 12", mbap(7, 0, 3, 1, {0x83, 12}), Step::exception, 9, M::length, false,
         12},
        {"exception code 255", mbap(7, 0, 3, 1, {0x83, 255}), Step::exception, 9, M::length, false,
         255},
        {"unit id 7 to a request of unit 1", mbap(7, 0, 7, 7, data_pdu), Step::mismatch, 13,
         M::unit_id},
        {"transaction 8 to transaction 7", mbap(8, 0, 7, 1, data_pdu), Step::mismatch, 13,
         M::transaction_id},
        {"protocol id 1", mbap(7, 1, 7, 1, data_pdu), Step::mismatch, 7, M::protocol_id, true},
        {"protocol id 0x0100 (libmodbus 3.1.6's && lets it through)",
         mbap(7, 0x100, 7, 1, data_pdu), Step::mismatch, 7, M::protocol_id, true},
        {"MBAP length 0", mbap(7, 0, 0, 1, data_pdu), Step::mismatch, 7, M::length, true},
        {"MBAP length 1: a unit id and no function", mbap(7, 0, 1, 1, data_pdu), Step::mismatch, 7,
         M::length, true},
        {"MBAP length 65535", mbap(7, 0, 65535, 1, data_pdu), Step::mismatch, 7, M::length, true},
        {"MBAP length 255: a PDU of 254 bytes", mbap(7, 0, 255, 1, data_pdu), Step::mismatch, 7,
         M::length, true},
        {"function 4 to function 3", mbap(7, 0, 7, 1, {0x04, 0x04, 0xAA, 0xBB, 0xCC, 0xDD}),
         Step::mismatch, 13, M::function},
        {"the exception of function 4", mbap(7, 0, 3, 1, {0x84, 2}), Step::mismatch, 9,
         M::function},
        {"a register short, MBAP length and byte count agreeing",
         mbap(7, 0, 5, 1, {3, 2, 0xAA, 0xBB}), Step::mismatch, 11, M::length},
        {"byte count 4, 3 bytes of data", mbap(7, 0, 6, 1, {3, 4, 0xAA, 0xBB, 0xCC}),
         Step::mismatch, 12, M::length},
        {"byte count 6, 4 bytes of data", mbap(7, 0, 7, 1, {3, 6, 0xAA, 0xBB, 0xCC, 0xDD}),
         Step::mismatch, 13, M::length},
        {"an exception with a byte too many", mbap(7, 0, 4, 1, {0x83, 2, 0}), Step::mismatch, 10,
         M::length},
        {"a function and nothing else", mbap(7, 0, 2, 1, {0x03}), Step::mismatch, 8, M::length},
        // Several wrong: the framing first, then what the answer answers.
        {"unit 7 and function 4", mbap(7, 0, 7, 7, {0x04, 0x04, 0xAA, 0xBB, 0xCC, 0xDD}),
         Step::mismatch, 13, M::unit_id},
        {"transaction 8 and length 0", mbap(8, 0, 0, 1, data_pdu), Step::mismatch, 7, M::length,
         true},
    };
    for (const AnswerCase& c : cases) {
        SCOPED_TRACE(c.legend);
        expect_case(c, mb::check_tcp_answer(tcp_q, c.received));
    }
    // What follows a whole answer is not looked at: it is the next one's.
    Bytes two = mbap(7, 0, 7, 1, data_pdu);
    two.push_back(0x55);
    EXPECT_EQ(mb::check_tcp_answer(tcp_q, two).size, 13U);
}

TEST(ModbusFrame, RtuAnswersAreCheckedAfterTheirCrc) {
    using M = mb::Mismatch;
    const mb::Request q = mb::read_request({mb::Table::holding, 0, 2}, 1, 0);
    const AnswerCase cases[] = {
        {"the right answer", rtu({1, 3, 4, 0xAA, 0xBB, 0xCC, 0xDD}), Step::data, 9},
        {"address and function", Bytes{1, 3}, Step::more, 3},
        {"address, function and byte count", Bytes{1, 3, 4}, Step::more, 9},
        {"all but the CRC's last byte", Bytes{1, 3, 4, 0xAA, 0xBB, 0xCC, 0xDD, 0}, Step::more, 9},
        {"a wrong CRC", rtu({1, 3, 4, 0xAA, 0xBB, 0xCC, 0xDD}, 1), Step::crc_error, 9},
        {"slave 7 to a request of slave 1, its CRC right", rtu({7, 3, 4, 0xAA, 0xBB, 0xCC, 0xDD}),
         Step::mismatch, 9, M::unit_id},
        {"slave 7 and a wrong CRC: noise, not another slave",
         rtu({7, 3, 4, 0xAA, 0xBB, 0xCC, 0xDD}, 1), Step::crc_error, 9},
        {"function 4 to function 3: no length to frame it by",
         rtu({1, 4, 4, 0xAA, 0xBB, 0xCC, 0xDD}), Step::mismatch, 2, M::function, true},
        {"exception code 0", rtu({1, 0x83, 0}), Step::exception, 5, M::length, false, 0},
        {"exception code 255", rtu({1, 0x83, 255}), Step::exception, 5, M::length, false, 255},
        {"a register short, its byte count agreeing", rtu({1, 3, 2, 0xAA, 0xBB}), Step::mismatch, 7,
         M::length},
    };
    for (const AnswerCase& c : cases) {
        SCOPED_TRACE(c.legend);
        expect_case(c, mb::check_rtu_answer(q, c.received));
    }
}

TEST(ModbusFrame, RightAnswersUnpackAsSent) {
    // The data is a view into the bytes received: they are kept.
    const Bytes answer = mbap(7, 0, 7, 1, data_pdu);
    const auto got = mb::check_tcp_answer(tcp_q, answer);
    ASSERT_EQ(got.step, Step::data);
    std::vector<std::uint16_t> regs(2);
    mb::unpack_answer(tcp_q, got.data, regs);
    EXPECT_EQ(regs, (std::vector<std::uint16_t>{0xAABB, 0xCCDD}));
    // Coils 0..9: the first in the first byte's least significant bit (v1.1b3 §6.1).
    const mb::Request coils = mb::read_request({mb::Table::coils, 0, 10}, 1, 3);
    const Bytes coil_answer = mbap(3, 0, 5, 1, {0x01, 0x02, 0x55, 0x02});
    const auto c = mb::check_tcp_answer(coils, coil_answer);
    ASSERT_EQ(c.step, Step::data);
    std::vector<std::uint16_t> bits(10);
    mb::unpack_answer(coils, c.data, bits);
    EXPECT_EQ(bits, (std::vector<std::uint16_t>{1, 0, 1, 0, 1, 0, 1, 0, 0, 1}));
}

}  // namespace
