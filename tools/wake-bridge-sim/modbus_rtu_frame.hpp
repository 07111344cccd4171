// Modbus RTU read replies built here rather than by libmodbus, for the one fault libmodbus
// cannot make: a reply whose CRC is wrong (modbus_reply appends a correct CRC itself). Pure,
// so the frames are tested byte for byte without a serial line.
//
// An RTU frame is the slave address, the PDU and a CRC-16 (Modbus over serial line v1.02
// §2.5.1.1); a read reply's PDU is the function, a byte count and the data (Modbus Application
// Protocol v1.1b3 §6.1, 6.3, 6.4).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "modbus_image.hpp"

namespace wake::bridge_sim {

/// CRC-16/MODBUS of `bytes` (Modbus over serial line v1.02 §6.2.2: polynomial 0xA001
/// reflected, initial value 0xFFFF). The frame carries it low byte first.
[[nodiscard]] std::uint16_t modbus_crc16(std::span<const std::uint8_t> bytes) noexcept;

/// The RTU reply to `request` (a whole RTU frame as received: slave, function, address,
/// quantity, CRC) of function 1 (coils), 3 (holding registers) or 4 (input registers), read
/// from `tables`, CRC included: nothing if the request is not such a read or asks for what a
/// normal reply would refuse (a quantity of 0 or past the protocol's limit, or an address
/// outside the table), for which libmodbus's own reply, an exception, is the right one.
[[nodiscard]] std::optional<std::vector<std::uint8_t>> rtu_read_reply(
    std::span<const std::uint8_t> request, const ModbusTables& tables);

}  // namespace wake::bridge_sim
