// RTU read replies built by the bridge simulator for its bad-CRC fault: the CRC against the
// protocol's own example, whole frames against ones worked out by hand (their CRCs with a
// bitwise CRC-16/MODBUS written apart from this code, in Python, from the procedure of Modbus
// over serial line v1.02 §6.2.2), and the requests left to libmodbus's own reply.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "modbus_rtu_frame.hpp"

namespace bs = wake::bridge_sim;
using Bytes = std::vector<std::uint8_t>;

TEST(BridgeSimModbusRtuFrame, Crc16OfTheSpecsExample) {
    // "01 03 00 00 00 0A": read 10 holding registers from 0 of slave 1; the frame ends C5 CD.
    const Bytes request{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A};
    const std::uint16_t crc = bs::modbus_crc16(request);
    EXPECT_EQ(crc & 0xFFU, 0xC5U);
    EXPECT_EQ(crc >> 8U, 0xCDU);
    EXPECT_EQ(bs::modbus_crc16({}), 0xFFFFU);  // the initial value, nothing folded in
    // A frame with its CRC appended low byte first leaves no remainder.
    Bytes framed = request;
    framed.push_back(0xC5);
    framed.push_back(0xCD);
    EXPECT_EQ(bs::modbus_crc16(framed), 0U);
}

TEST(BridgeSimModbusRtuFrame, ReadRepliesByteForByte) {
    const std::vector<std::uint16_t> holding{0x1234, 0xABCD, 0x0000};
    const std::vector<std::uint16_t> input{0x0001, 0x0002, 0x0003, 0x0004, 0x0005, 0x002A};
    const std::vector<std::uint8_t> coils{1, 0, 1, 1, 0, 0, 0, 0, 1, 0};
    const bs::ModbusTables tables{holding, input, coils};
    struct Case {
        const char* legend;
        Bytes request;  // as received, CRC included
        Bytes reply;
    };
    const Case cases[] = {
        {"two holding registers",
         {0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B},
         {0x01, 0x03, 0x04, 0x12, 0x34, 0xAB, 0xCD, 0x00, 0x20}},
        {"nine coils: the first in bit 0, the ninth alone in a second byte",
         {0x01, 0x01, 0x00, 0x00, 0x00, 0x09, 0xFC, 0x0C},
         {0x01, 0x01, 0x02, 0x0D, 0x01, 0x7C, 0xAC}},
        {"one input register at 5 of slave 17",
         {0x11, 0x04, 0x00, 0x05, 0x00, 0x01, 0x23, 0x5B},
         {0x11, 0x04, 0x02, 0x00, 0x2A, 0xF9, 0x2C}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto reply = bs::rtu_read_reply(c.request, tables);
        ASSERT_TRUE(reply.has_value());
        EXPECT_EQ(*reply, c.reply);
    }
}

TEST(BridgeSimModbusRtuFrame, LeavesWhatANormalReplyRefusesToLibmodbus) {
    const std::vector<std::uint16_t> holding(10, 0);
    const std::vector<std::uint8_t> coils(4, 0);
    const bs::ModbusTables tables{holding, {}, coils};
    struct Case {
        const char* legend;
        Bytes request;  // the CRC bytes are not checked here: libmodbus has already
    };
    const Case cases[] = {
        {"a write", {0x01, 0x06, 0x00, 0x00, 0x00, 0x01, 0, 0}},
        {"discrete inputs", {0x01, 0x02, 0x00, 0x00, 0x00, 0x01, 0, 0}},
        {"no registers", {0x01, 0x03, 0x00, 0x00, 0x00, 0x00, 0, 0}},
        {"126 registers", {0x01, 0x03, 0x00, 0x00, 0x00, 0x7E, 0, 0}},
        {"past the table's end", {0x01, 0x03, 0x00, 0x08, 0x00, 0x03, 0, 0}},
        {"an empty table", {0x01, 0x04, 0x00, 0x00, 0x00, 0x01, 0, 0}},
        {"coils past the end", {0x01, 0x01, 0x00, 0x02, 0x00, 0x03, 0, 0}},
        {"2001 coils", {0x01, 0x01, 0x00, 0x00, 0x07, 0xD1, 0, 0}},
        {"cut short", {0x01, 0x03, 0x00, 0x00, 0x00}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_FALSE(bs::rtu_read_reply(c.request, tables).has_value());
    }
}
