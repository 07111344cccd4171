// --dds dds://DOMAIN: the scenario's vessels as a host simulator publishes its own ships, one
// ShipState_ sample per vessel per step on rt/wake/ship_state (proto/wake/v1/wake.idl), what
// waked's dds:// source reads. Kept behind this header so that only dds_writer.cpp sees DDS.
#pragma once

#include <memory>
#include <string>

#include "common/setup_error.hpp"
#include "proto_writer.hpp"

namespace wake::bridge_sim {

class DdsShipWriter {
public:
    /// Joins `uri`'s domain and makes the writer; the problem if it cannot.
    [[nodiscard]] static common::SetupResult<std::unique_ptr<DdsShipWriter>> open(
        const std::string& uri);
    ~DdsShipWriter();
    DdsShipWriter(const DdsShipWriter&) = delete;
    DdsShipWriter& operator=(const DdsShipWriter&) = delete;

    /// One sample; false if the writer refused it.
    bool write(const ShipStateFields& state);
    /// Readers matched now.
    [[nodiscard]] int matched() const;

private:
    struct Impl;
    explicit DdsShipWriter(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace wake::bridge_sim
