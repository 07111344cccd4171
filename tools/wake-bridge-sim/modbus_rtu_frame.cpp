// Modbus RTU read replies; see modbus_rtu_frame.hpp.
#include "modbus_rtu_frame.hpp"

#include "codec/modbus.hpp"
#include "codec/modbus_frame.hpp"

namespace wake::bridge_sim {

std::uint16_t modbus_crc16(std::span<const std::uint8_t> bytes) noexcept {
    // One CRC for waked's master and this slave (codec/modbus_frame.hpp); mbpoll's RTU reads in
    // bridge_sim_modbus_test check it against a master nobody here wrote.
    return codec::modbus::crc16(bytes);
}

std::optional<std::vector<std::uint8_t>> rtu_read_reply(std::span<const std::uint8_t> request,
                                                        const ModbusTables& tables) {
    // Slave, function, address (2), quantity (2), CRC (2).
    constexpr std::size_t read_request_bytes = 8;
    if (request.size() != read_request_bytes) return std::nullopt;
    const std::uint8_t function = request[1];
    const auto address = static_cast<std::size_t>(request[2] << 8U | request[3]);
    const auto quantity = static_cast<std::size_t>(request[4] << 8U | request[5]);
    std::vector<std::uint8_t> out{request[0], function};
    if (function == 1) {
        if (quantity < 1 || quantity > codec::modbus::max_coils_per_read ||
            address + quantity > tables.coils.size()) {
            return std::nullopt;
        }
        // The first coil in the least significant bit of the first byte, the last byte padded
        // with zeros (v1.1b3 §6.1).
        out.push_back(static_cast<std::uint8_t>((quantity + 7) / 8));
        for (std::size_t i = 0; i < quantity; i += 8) {
            std::uint8_t byte = 0;
            for (std::size_t k = 0; k < 8 && i + k < quantity; ++k) {
                if (tables.coils[address + i + k] != 0) byte |= static_cast<std::uint8_t>(1U << k);
            }
            out.push_back(byte);
        }
    } else if (function == 3 || function == 4) {
        const std::span<const std::uint16_t> table = function == 3 ? tables.holding : tables.input;
        if (quantity < 1 || quantity > codec::modbus::max_registers_per_read ||
            address + quantity > table.size()) {
            return std::nullopt;
        }
        out.push_back(static_cast<std::uint8_t>(2 * quantity));
        for (std::size_t i = 0; i < quantity; ++i) {
            out.push_back(static_cast<std::uint8_t>(table[address + i] >> 8U));
            out.push_back(static_cast<std::uint8_t>(table[address + i] & 0xFFU));
        }
    } else {
        return std::nullopt;
    }
    const std::uint16_t crc = modbus_crc16(out);
    out.push_back(static_cast<std::uint8_t>(crc & 0xFFU));
    out.push_back(static_cast<std::uint8_t>(crc >> 8U));
    return out;
}

}  // namespace wake::bridge_sim
