// config/dds/wake_profiles.xml is the code's QoS written out (src/dds/participant.cpp): loaded,
// every channel's writer and reader QoS is what the code gives without it, policy for policy.
// An executable of its own: Fast DDS keeps the profiles it loaded for the rest of the process.
#include <gtest/gtest.h>

#include <unistd.h>

#include "dds/participant.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using wake::dds::Channel;

struct Qos {
    fdds::DataWriterQos writer;
    fdds::DataReaderQos reader;
};

TEST(DdsShippedProfiles, AreTheCodesDefaults) {
    auto uri = wake::dds::parse_dds_uri("dds://" + std::to_string(200 + ::getpid() % 30) +
                                        "?partition=profiles");
    auto plain = wake::dds::Participant::open(*uri, "profiles-test");
    ASSERT_TRUE(plain);
    const Channel channels[] = {Channel::fleet, Channel::births, Channel::live_set,
                                Channel::ship_state};
    std::vector<Qos> defaults;
    for (const Channel c : channels) {
        defaults.push_back({(*plain)->writer_qos(c, {}), (*plain)->reader_qos(c, {})});
    }
    plain->reset();
    auto loaded = wake::dds::Participant::open(
        *uri, "profiles-test", std::string{WAKE_SOURCE_DIR} + "/config/dds/wake_profiles.xml");
    ASSERT_TRUE(loaded) << loaded.error().message;
    for (std::size_t i = 0; i < std::size(channels); ++i) {
        SCOPED_TRACE(wake::dds::channel_name(channels[i]));
        const Qos& want = defaults[i];
        const fdds::DataReaderQos r = (*loaded)->reader_qos(channels[i], {});
        EXPECT_EQ(r.reliability().kind, want.reader.reliability().kind);
        EXPECT_EQ(r.durability().kind, want.reader.durability().kind);
        EXPECT_EQ(r.history(), want.reader.history());
        EXPECT_EQ(r.resource_limits(), want.reader.resource_limits());
        EXPECT_EQ(r.liveliness(), want.reader.liveliness());
        if (channels[i] == Channel::ship_state) continue;  // written by host simulators
        const fdds::DataWriterQos w = (*loaded)->writer_qos(channels[i], {});
        EXPECT_EQ(w.reliability().kind, want.writer.reliability().kind);
        EXPECT_EQ(w.reliability().max_blocking_time, want.writer.reliability().max_blocking_time);
        EXPECT_EQ(w.durability().kind, want.writer.durability().kind);
        EXPECT_EQ(w.history(), want.writer.history());
        EXPECT_EQ(w.resource_limits(), want.writer.resource_limits());
        EXPECT_EQ(w.deadline(), want.writer.deadline());
        EXPECT_EQ(w.liveliness(), want.writer.liveliness());
        EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod,
                  want.writer.reliable_writer_qos().times.heartbeatPeriod);
    }
}

}  // namespace
