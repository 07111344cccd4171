// A DDS domain participant for wake's topics: the network a dds:// URI names, the topics and
// their types, and the QoS of every writer and reader (docs/daemon.md, "Distribution").
//
// QoS comes from the code's defaults below, or, where the profiles loaded (the file named by
// `profiles` in waked's configuration or by FASTRTPS_DEFAULT_PROFILES_FILE, as Fast DDS users
// expect; config/dds/wake_profiles.xml is the defaults written out) hold a profile of the
// channel's name, from that profile: `wake.participant`, `wake.fleet.writer`,
// `wake.fleet.reader`, `wake.births.writer`, … Ownership, its strength and the liveliness
// lease that waked's configuration sets are applied over either.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/setup_error.hpp"
#include "dds/dds_uri.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace wake::dds {

namespace fdds = eprosima::fastdds::dds;

/// wake's topics, each of one type (proto/wake/v1/wake.idl).
enum class Channel : std::uint8_t { fleet, births, live_set, ship_state };
inline constexpr int channel_count = 4;
/// "fleet", "births", "live_set", "ship_state": the profiles' and the metrics' names.
[[nodiscard]] const char* channel_name(Channel c) noexcept;
/// ROS 2's DDS names: "rt/wake/fleet", …
[[nodiscard]] const char* topic_name(Channel c) noexcept;
/// "wake_msgs::msg::dds_::FleetState_", …
[[nodiscard]] const char* type_name(Channel c) noexcept;

/// Participants of one domain on one host that find each other by unicast discovery (the
/// loopback default, and `peer=`): the ids Fast DDS probes at each peer address.
inline constexpr std::uint32_t max_participants_per_host = 32;

/// Births_ instances (shards) a reader keeps at most, and the samples (a tick's parts) the
/// writer keeps of its own.
inline constexpr std::int32_t max_shards = 1024;
inline constexpr std::int32_t births_depth = 32;

/// What waked's configuration sets of its writers' QoS.
struct WriterTuning {
    /// EXCLUSIVE ownership with this strength (hot standby, shards); unset: SHARED.
    bool exclusive = false;
    std::uint32_t strength = 0;
    /// Liveliness (MANUAL_BY_TOPIC, asserted by every tick's writes): a reader takes a writer
    /// for dead this long after its last tick, and an exclusive instance passes to the next
    /// strongest.
    double lease_s = 0.25;
    /// Births' deadline: at most this between two samples of a shard.
    double births_deadline_s = 0.5;
};

/// Readers: which ownership to match (a reader matches writers of its own kind only).
struct ReaderTuning {
    bool exclusive = false;
    /// Instances a reader keeps at most (a rogue writer's new keys are refused past them).
    std::int32_t max_instances = 100000;
};

class Participant {
public:
    /// Joins `uri`'s domain on its network, named `name` in discovery. Loads `profiles_file`
    /// first if given.
    [[nodiscard]] static common::SetupResult<std::unique_ptr<Participant>> open(
        const DdsUri& uri, std::string_view name, const std::string& profiles_file = {});
    ~Participant();
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;

    [[nodiscard]] const DdsUri& uri() const noexcept { return uri_; }
    [[nodiscard]] fdds::DomainParticipant& get() noexcept { return *participant_; }
    /// The publisher and subscriber of the URI's partition, made on first use.
    [[nodiscard]] fdds::Publisher& publisher();
    [[nodiscard]] fdds::Subscriber& subscriber();
    /// The channel's topic, its type registered, made on first use.
    [[nodiscard]] fdds::Topic& topic(Channel c);

    /// Samples of the channel that did not deserialize, since open.
    [[nodiscard]] std::uint64_t malformed(Channel c) const noexcept {
        return malformed_[static_cast<int>(c)].load(std::memory_order_relaxed);
    }

    [[nodiscard]] fdds::DataWriterQos writer_qos(Channel c, const WriterTuning& tuning);
    [[nodiscard]] fdds::DataReaderQos reader_qos(Channel c, const ReaderTuning& tuning);

private:
    explicit Participant(DdsUri uri) : uri_(std::move(uri)) {}

    DdsUri uri_;
    fdds::DomainParticipant* participant_ = nullptr;
    fdds::Publisher* publisher_ = nullptr;
    fdds::Subscriber* subscriber_ = nullptr;
    fdds::Topic* topics_[channel_count] = {};
    std::atomic<std::uint64_t> malformed_[channel_count] = {};
};

}  // namespace wake::dds
