// The QoS of wake's topics (src/dds/participant.hpp): the code's defaults, which profile of a
// Fast DDS XML file replaces them, and what waked's configuration sets over either. No
// traffic: the participants join a loopback domain and look at their own QoS.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "dds/participant.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using wake::dds::Channel;

std::unique_ptr<wake::dds::Participant> open(const std::string& profiles = {}) {
    auto uri = wake::dds::parse_dds_uri("dds://" + std::to_string(200 + ::getpid() % 30) +
                                        "?partition=qos");
    auto p = wake::dds::Participant::open(*uri, "qos-test", profiles);
    EXPECT_TRUE(p) << (p ? "" : p.error().message);
    return p ? std::move(*p) : nullptr;
}

TEST(DdsQos, DefaultsAreTheDocumentedOnes) {
    auto p = open();
    ASSERT_NE(p, nullptr);
    const fdds::DataWriterQos fleet = p->writer_qos(Channel::fleet, {});
    EXPECT_EQ(fleet.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(fleet.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(fleet.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(fleet.history().depth, 1);
    EXPECT_EQ(fleet.ownership().kind, fdds::SHARED_OWNERSHIP_QOS);
    EXPECT_EQ(fleet.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    const fdds::DataWriterQos births = p->writer_qos(Channel::births, {});
    EXPECT_EQ(births.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(births.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
    EXPECT_EQ(births.deadline().period, eprosima::fastrtps::Duration_t{0.5});
    EXPECT_EQ(births.history().depth, wake::dds::births_depth) << "a tick's parts, a shard";
    EXPECT_EQ(births.resource_limits().max_instances, wake::dds::max_shards);
    const fdds::DataWriterQos live = p->writer_qos(Channel::live_set, {});
    EXPECT_EQ(live.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
    const fdds::DataReaderQos reader = p->reader_qos(Channel::births, {});
    EXPECT_EQ(reader.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(reader.history().depth, 2 * wake::dds::births_depth) << "two ticks' parts";
    EXPECT_EQ(reader.resource_limits().max_instances, wake::dds::max_shards);
    EXPECT_EQ(reader.liveliness().lease_duration, eprosima::fastrtps::Duration_t{0.25});
    EXPECT_TRUE(reader.endpoint().multicast_locator_list.empty()) << "loopback: unicast";
}

TEST(DdsQos, StandbyTuningIsExclusiveWithItsStrengthAndLease) {
    auto p = open();
    ASSERT_NE(p, nullptr);
    const fdds::DataWriterQos q =
        p->writer_qos(Channel::births, {.exclusive = true, .strength = 10, .lease_s = 0.5});
    EXPECT_EQ(q.ownership().kind, fdds::EXCLUSIVE_OWNERSHIP_QOS);
    EXPECT_EQ(q.ownership_strength().value, 10U);
    EXPECT_EQ(q.liveliness().lease_duration, eprosima::fastrtps::Duration_t{0.5});
    EXPECT_EQ(p->reader_qos(Channel::fleet, {.exclusive = true}).ownership().kind,
              fdds::EXCLUSIVE_OWNERSHIP_QOS);
}

// A profile of the channel's name in the XML replaces the defaults, as Fast DDS users expect;
// waked's ownership is still applied over it.
TEST(DdsQos, AnXmlProfileReplacesTheDefaults) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("wake-qos-" + std::to_string(::getpid()) + ".xml");
    std::ofstream{path} << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="wake.births.writer">
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>3</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="wake.births.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
)";
    auto p = open(path.string());
    ASSERT_NE(p, nullptr);
    const fdds::DataWriterQos q =
        p->writer_qos(Channel::births, {.exclusive = true, .strength = 3});
    EXPECT_EQ(q.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(q.history().depth, 3);
    EXPECT_EQ(q.ownership().kind, fdds::EXCLUSIVE_OWNERSHIP_QOS);
    EXPECT_EQ(p->reader_qos(Channel::births, {}).history().depth, 20);
    // A channel the file says nothing of keeps the defaults.
    EXPECT_EQ(p->writer_qos(Channel::fleet, {}).durability().kind,
              fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
    std::filesystem::remove(path);
}

TEST(DdsQos, AnUnreadableProfilesFileIsAStartUpError) {
    auto uri = wake::dds::parse_dds_uri("dds://1");
    const auto p = wake::dds::Participant::open(*uri, "qos-test", "/nonexistent/wake.xml");
    ASSERT_FALSE(p);
    EXPECT_EQ(p.error().kind, wake::common::SetupError::Kind::unreadable);
    EXPECT_NE(p.error().message.find("/nonexistent/wake.xml"), std::string::npos);
}

}  // namespace
