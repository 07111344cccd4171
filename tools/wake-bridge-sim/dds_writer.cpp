// ShipState_ over DDS; see dds_writer.hpp.
#include "dds_writer.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "wake/v1/wake.h"

namespace wake::bridge_sim {

struct DdsShipWriter::Impl {
    std::unique_ptr<dds::Participant> participant;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
    wake_msgs::msg::dds_::ShipState_ sample;
};

DdsShipWriter::DdsShipWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsShipWriter::~DdsShipWriter() = default;

common::SetupResult<std::unique_ptr<DdsShipWriter>> DdsShipWriter::open(const std::string& uri) {
    auto parsed = dds::parse_dds_uri(uri);
    if (!parsed) return parsed.error();
    auto p = dds::Participant::open(*parsed, "wake-bridge-sim");
    if (!p) return p.error();
    auto impl = std::make_unique<Impl>();
    impl->participant = std::move(*p);
    dds::Participant& part = *impl->participant;
    impl->writer = part.publisher().create_datawriter(
        &part.topic(dds::Channel::ship_state), part.writer_qos(dds::Channel::ship_state, {}));
    if (impl->writer == nullptr) {
        return common::SetupError{"cannot make the DDS writer of " + uri};
    }
    return std::unique_ptr<DdsShipWriter>{new DdsShipWriter{std::move(impl)}};
}

bool DdsShipWriter::write(const ShipStateFields& f) {
    wake_msgs::msg::dds_::ShipState_& s = impl_->sample;
    s.key(f.key);
    s.has_mmsi(f.mmsi != 0);
    s.mmsi(f.mmsi);
    s.has_name(!f.name.empty());
    s.name(f.name);
    s.has_position(true);
    s.lat_deg(f.lat_deg);
    s.lon_deg(f.lon_deg);
    s.has_heading(true);
    s.heading_deg(f.heading_deg);
    s.has_speed(true);
    s.speed_kn(f.speed_kn);
    s.has_course(true);
    s.cog_deg(f.cog_deg);
    s.has_sog(true);
    s.sog_kn(f.sog_kn);
    s.has_rate_of_turn(true);
    s.rate_of_turn_deg_min(f.rate_of_turn_deg_min);
    s.has_size(f.length_m > 0.0 && f.beam_m > 0.0);
    s.length_m(f.length_m);
    s.beam_m(f.beam_m);
    s.has_time(true);
    s.unix_time_s(f.unix_time_s);
    return impl_->writer->write(&s);
}

int DdsShipWriter::matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    (void)impl_->writer->get_publication_matched_status(st);
    return st.current_count;
}

}  // namespace wake::bridge_sim
