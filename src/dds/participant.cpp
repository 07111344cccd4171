// Participants, topics and QoS; see participant.hpp.
#include "dds/participant.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fastcdr/exceptions/Exception.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>

#include "wake/v1/wakePubSubTypes.h"

namespace wake::dds {

namespace {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
namespace msgs = wake_msgs::msg::dds_;

constexpr const char* profile_prefix = "wake.";
constexpr std::uint32_t socket_buffer_bytes = 4U << 20;
constexpr const char* live_set_flow_name = "wake.live_set.flow";
// 25.6 MB/s: a thousand vessels' live sets to sixteen readers take about 18.
constexpr std::int32_t live_set_bytes_per_10ms = 256 * 1024;

Locator_t udp_locator(const std::string& address, std::uint32_t port) {
    Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(l, address);
    l.port = port;
    return l;
}

// The generated type, counting the samples that do not deserialize (a rogue writer's bytes
// under our type's name): Fast DDS drops those without a word. fastddsgen 2's deserialize
// catches Fast CDR's NotEnoughMemoryException alone; a boolean byte other than 0 or 1 (or an
// unknown encapsulation) throws BadParamException through it, out of take_next_sample or, for
// a writer that sends no key hash (Cyclone DDS), out of the receive thread computing the key,
// and that ended the process (tests/interop, DdsInterop.RogueSamplesAreCountedAndSurvived).
// Every Fast CDR exception is a sample that did not deserialize.
template <class Base>
class Counted final : public Base {
public:
    explicit Counted(std::atomic<std::uint64_t>& failures) : failures_(failures) {}
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        bool ok = false;
        try {
            ok = Base::deserialize(payload, data);
        } catch (const eprosima::fastcdr::exception::Exception&) {
            ok = false;
        }
        if (!ok) failures_.fetch_add(1, std::memory_order_relaxed);
        return ok;
    }

private:
    std::atomic<std::uint64_t>& failures_;
};

fdds::TypeSupport type_of(Channel c, std::atomic<std::uint64_t>& failures) {
    switch (c) {
        case Channel::fleet:
            return fdds::TypeSupport{new Counted<msgs::FleetState_PubSubType>(failures)};
        case Channel::births:
            return fdds::TypeSupport{new Counted<msgs::Births_PubSubType>(failures)};
        case Channel::live_set:
            return fdds::TypeSupport{new Counted<msgs::LiveSet_PubSubType>(failures)};
        case Channel::ship_state:
            return fdds::TypeSupport{new Counted<msgs::ShipState_PubSubType>(failures)};
    }
    return {};
}

std::string profile_name(Channel c, const char* role) {
    return std::string{profile_prefix} + channel_name(c) + "." + role;
}

// Instances and samples a history holds: a whole fleet, keep-last `depth` each.
void limit(fdds::ResourceLimitsQosPolicy& r, std::int32_t instances, std::int32_t depth) {
    r.max_instances = instances;
    r.max_samples_per_instance = depth;
    r.max_samples = instances * depth;
    r.allocated_samples = 64;
}

// The IPv4 addresses of this host's interfaces (of this network namespace), as text.
std::vector<std::string> local_ipv4_addresses() {
    std::vector<std::string> out;
    ifaddrs* list = nullptr;
    if (getifaddrs(&list) != 0) return out;
    for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
        if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
        char text[INET_ADDRSTRLEN] = {};
        sockaddr_in a{};
        std::memcpy(&a, i->ifa_addr, sizeof a);
        if (inet_ntop(AF_INET, &a.sin_addr, text, sizeof text) != nullptr) out.emplace_back(text);
    }
    freeifaddrs(list);
    return out;
}

// Fast DDS 2.9 (UDPv4Transport's constructor) drops whitelist entries that match no local
// address, logs an error and, when none is left, opens no socket at all: the participant is
// deaf and mute while waked reports itself ready. A named interface that is not here (a typo,
// an address not yet configured) is refused at start-up instead.
common::SetupResult<> check_interfaces(const DdsUri& uri) {
    if (uri.interfaces.empty()) return {};
    const std::vector<std::string> local = local_ipv4_addresses();
    for (const std::string& a : uri.interfaces) {
        if (std::find(local.begin(), local.end(), a) == local.end()) {
            return common::SetupError{uri.text + ": interface " + a +
                                      " is no IPv4 address of this host"};
        }
    }
    return {};
}

}  // namespace

const char* channel_name(Channel c) noexcept {
    switch (c) {
        case Channel::fleet:
            return "fleet";
        case Channel::births:
            return "births";
        case Channel::live_set:
            return "live_set";
        case Channel::ship_state:
            return "ship_state";
    }
    return "?";
}

const char* topic_name(Channel c) noexcept {
    switch (c) {
        case Channel::fleet:
            return "rt/wake/fleet";
        case Channel::births:
            return "rt/wake/births";
        case Channel::live_set:
            return "rt/wake/live_set";
        case Channel::ship_state:
            return "rt/wake/ship_state";
    }
    return "?";
}

const char* type_name(Channel c) noexcept {
    switch (c) {
        case Channel::fleet:
            return "wake_msgs::msg::dds_::FleetState_";
        case Channel::births:
            return "wake_msgs::msg::dds_::Births_";
        case Channel::live_set:
            return "wake_msgs::msg::dds_::LiveSet_";
        case Channel::ship_state:
            return "wake_msgs::msg::dds_::ShipState_";
    }
    return "?";
}

common::SetupResult<std::unique_ptr<Participant>> Participant::open(
    const DdsUri& uri, std::string_view name, const std::string& profiles_file) {
    if (auto checked = check_interfaces(uri); !checked) return std::move(checked).error();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // Fast DDS reads FASTRTPS_DEFAULT_PROFILES_FILE (or DEFAULT_FASTRTPS_PROFILES.xml) only
    // when asked, and only before the first default QoS is taken.
    (void)factory->load_profiles();
    if (!profiles_file.empty() &&
        factory->load_XML_profiles_file(profiles_file) != ReturnCode_t::RETCODE_OK) {
        return common::SetupError{
            "cannot load the DDS profiles " + profiles_file + " (Fast DDS logs why on stderr)",
            common::SetupError::Kind::unreadable};
    }
    fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
    const bool from_profile =
        factory->get_participant_qos_from_profile(std::string{profile_prefix} + "participant",
                                                  qos) == ReturnCode_t::RETCODE_OK;
    qos.name(std::string{name});
    // Live sets, large and reliable, are sent (and resent to a reader that lost some) at a
    // bounded rate, so that readers that cannot keep up cost waked their repairs up to it and
    // no more.
    auto live_flow = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
    live_flow->name = live_set_flow_name;
    live_flow->max_bytes_per_period = live_set_bytes_per_10ms;
    live_flow->period_ms = 10;
    qos.flow_controllers().push_back(live_flow);
    if (!from_profile) {
        // UDPv4 alone (no shared memory: its segments outlive a process killed with -9), on
        // the interfaces the URI names, or on loopback with unicast discovery to 127.0.0.1.
        auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
        // A tick's births come as a burst of parts (about 200 kB at 1,000 vessels): room for
        // a few ticks, so that a reader busy for a moment does not lose them to a full socket.
        // Linux caps it at net.core.rmem_max / wmem_max (docs/daemon.md, "Distribution").
        udp->receiveBufferSize = socket_buffer_bytes;
        udp->sendBufferSize = socket_buffer_bytes;
        // A send never waits for room in the socket: what does not fit is dropped, as a
        // network drops it (best-effort births lost, reliable samples repaired), and waked's
        // tick, which writes the records itself, goes on.
        udp->non_blocking_send = true;
        // Unicast discovery reaches the participants of one domain and host by their
        // well-known ports, participant id by id: Fast DDS probes ids 0..3 by default, so the
        // fifth participant on a host (a standby, a second reader) would find nobody beyond
        // them. At most max_participants_per_host find each other.
        udp->maxInitialPeersRange = max_participants_per_host;
        qos.transport().use_builtin_transports = false;
        qos.transport().user_transports.clear();
        auto& builtin = qos.wire_protocol().builtin;
        if (uri.loopback_only()) {
            udp->interfaceWhiteList.emplace_back("127.0.0.1");
            builtin.metatrafficUnicastLocatorList.clear();
            builtin.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1", 0));
            builtin.initialPeersList.push_back(udp_locator("127.0.0.1", 0));
        } else {
            for (const std::string& a : uri.interfaces) udp->interfaceWhiteList.push_back(a);
            // Fast DDS announces itself to its initial peers alone, and takes the discovery
            // multicast group for them only while the list is empty: a `peer` would silence
            // the announcements to the group (BuiltinProtocols::initBuiltinProtocols, 2.9).
            // `peer` adds a peer, so the group stays in the list.
            if (!uri.peers.empty()) {
                builtin.initialPeersList.push_back(udp_locator(
                    std::string{default_multicast_group}, discovery_multicast_port(uri.domain)));
            }
        }
        for (const std::string& p : uri.peers)
            builtin.initialPeersList.push_back(udp_locator(p, 0));
        qos.transport().user_transports.push_back(udp);
    }
    std::unique_ptr<Participant> p{new Participant{uri}};
    p->participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(uri.domain), qos);
    if (p->participant_ == nullptr) {
        return common::SetupError{"cannot join DDS domain " + std::to_string(uri.domain) +
                                  " (Fast DDS logs why on stderr)"};
    }
    return p;
}

Participant::~Participant() {
    if (participant_ == nullptr) return;
    (void)participant_->delete_contained_entities();
    (void)fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Publisher& Participant::publisher() {
    if (publisher_ == nullptr) {
        fdds::PublisherQos q = participant_->get_default_publisher_qos();
        if (!uri_.partition.empty()) q.partition().push_back(uri_.partition.c_str());
        publisher_ = participant_->create_publisher(q);
    }
    return *publisher_;
}

fdds::Subscriber& Participant::subscriber() {
    if (subscriber_ == nullptr) {
        fdds::SubscriberQos q = participant_->get_default_subscriber_qos();
        if (!uri_.partition.empty()) q.partition().push_back(uri_.partition.c_str());
        subscriber_ = participant_->create_subscriber(q);
    }
    return *subscriber_;
}

fdds::Topic& Participant::topic(Channel c) {
    fdds::Topic*& t = topics_[static_cast<int>(c)];
    if (t == nullptr) {
        fdds::TypeSupport type = type_of(c, malformed_[static_cast<int>(c)]);
        (void)type.register_type(participant_, type_name(c));
        t = participant_->create_topic(topic_name(c), type_name(c),
                                       participant_->get_default_topic_qos());
    }
    return *t;
}

fdds::DataWriterQos Participant::writer_qos(Channel c, const WriterTuning& tuning) {
    fdds::DataWriterQos q = publisher().get_default_datawriter_qos();
    if (publisher().get_datawriter_qos_from_profile(profile_name(c, "writer"), q) !=
        ReturnCode_t::RETCODE_OK) {
        // Keep-last 1 a vessel; births one instance a shard, a tick's parts each.
        const bool births = c == Channel::births;
        q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
        q.history().depth = births ? births_depth : 1;
        limit(q.resource_limits(), births ? max_shards : 100000, q.history().depth);
        // Every write goes at once, from the writing thread (SYNCHRONOUS, Fast DDS's
        // default): a tick is a few Births_ parts of kilobytes and the records that changed,
        // so there is nothing for an asynchronous writer's thread to gather into fewer
        // datagrams, only a hop that adds to the latency.
        switch (c) {
            case Channel::births:
                q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
                q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
                q.deadline().period = Duration_t{tuning.births_deadline_s};
                break;
            case Channel::fleet:
            case Channel::live_set:
            case Channel::ship_state:
                q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
                // A write never waits long for a reader's acknowledgements: keep-last 1 per
                // vessel replaces what a slow reader has not taken.
                q.reliability().max_blocking_time = Duration_t{0.01};
                q.durability().kind = c == Channel::ship_state
                                          ? fdds::VOLATILE_DURABILITY_QOS
                                          : fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
                // Fast DDS's default heartbeat is 3 s: a late reader (Cyclone DDS's above all)
                // would wait that long for what the writer holds.
                q.reliable_writer_qos().times.heartbeatPeriod = Duration_t{0.1};
                if (c == Channel::live_set) {
                    q.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
                    q.publish_mode().flow_controller_name = live_set_flow_name;
                }
                break;
        }
    }
    // waked's own, over a profile too: the lease its writes assert, and the ownership.
    if (c != Channel::ship_state) {
        q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
        q.liveliness().lease_duration = Duration_t{tuning.lease_s};
        q.liveliness().announcement_period = Duration_t{tuning.lease_s / 3.0};
    }
    if (tuning.exclusive) {
        q.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
        q.ownership_strength().value = tuning.strength;
    }
    return q;
}

fdds::DataReaderQos Participant::reader_qos(Channel c, const ReaderTuning& tuning) {
    fdds::DataReaderQos q = subscriber().get_default_datareader_qos();
    if (subscriber().get_datareader_qos_from_profile(profile_name(c, "reader"), q) !=
        ReturnCode_t::RETCODE_OK) {
        q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
        switch (c) {
            case Channel::births:
            case Channel::ship_state:
                // Best-effort takes any writer; a few samples a vessel (a few ticks' parts a
                // shard) wait to be taken.
                q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
                q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
                q.history().depth = c == Channel::births ? 2 * births_depth : 8;
                break;
            case Channel::fleet:
            case Channel::live_set:
                q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
                q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
                q.history().depth = 1;
                break;
        }
        limit(q.resource_limits(),
              c == Channel::births ? std::min(tuning.max_instances, max_shards)
                                   : tuning.max_instances,
              q.history().depth);
        // Births and live sets, the bulk of the bytes, go once to the group whatever the
        // readers (live sets reliable over multicast: each reader acknowledges by unicast and
        // is repaired alone; a late joiner's history comes by unicast). Records stay unicast:
        // many small reliable samples, whose acknowledgements from every reader cost more on
        // a group than the copies they save.
        if ((c == Channel::births || c == Channel::live_set) && !uri_.multicast.empty()) {
            q.endpoint().multicast_locator_list.push_back(
                udp_locator(uri_.multicast, user_multicast_port(uri_.domain)));
        }
    }
    q.ownership().kind =
        tuning.exclusive ? fdds::EXCLUSIVE_OWNERSHIP_QOS : fdds::SHARED_OWNERSHIP_QOS;
    // A finite lease: Fast DDS watches a writer's liveliness (and passes an exclusive instance
    // on when it dies) only for a reader that asks for one, and of the reader's kind:
    // MANUAL_BY_TOPIC, what waked's writers assert with every tick (Fast DDS 2.9 notices an
    // AUTOMATIC writer's death only with its participant's, 20 s on: eProsima/Fast-DDS#4373).
    if (c != Channel::ship_state) {
        q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
        q.liveliness().lease_duration = Duration_t{uri_.lease_s};
    }
    return q;
}

}  // namespace wake::dds
