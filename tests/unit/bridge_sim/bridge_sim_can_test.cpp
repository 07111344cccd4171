// BridgeSim as an NMEA 2000 bus on the harbour scenario, read back by the codec's decoder: a
// step's frames carry the player's truth for the own ship and every other vessel, and a run
// written as candump -l lines parses and decodes back to every PGN on schedule, with the UDP
// output beside it when both are asked for.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bridge_sim.hpp"
#include "bridge_sim_support.hpp"
#include "codec/candump.hpp"
#include "codec/n2k.hpp"

namespace bs = wake::bridge_sim;
namespace rd = wake::bridge_sim::test;
namespace codec = wake::codec;
namespace n2k = wake::codec::n2k;

namespace {

struct Decoded {
    std::uint32_t pgn = 0;
    codec::Observation o;
};

/// Every whole message of `frames`; a frame the decoder refuses fails the test.
std::vector<Decoded> decode_all(n2k::Decoder& decoder, const std::vector<n2k::CanFrame>& frames,
                                double now_s) {
    std::vector<Decoded> out;
    for (const n2k::CanFrame& f : frames) {
        auto r = decoder.decode_frame(f, now_s);
        EXPECT_TRUE(r) << codec::error_name(r.error());
        if (r && *r) out.push_back({n2k::parse_can_id(f.id).pgn, std::move(**r)});
    }
    return out;
}

/// Where a message carries `value`, it is within `tolerance` of `expected`.
void expect_near_if(const std::optional<double>& value, double expected, double tolerance,
                    const char* what) {
    if (!value) return;
    EXPECT_NEAR(*value, expected, tolerance) << what;
}

std::map<std::uint32_t, int> count_by_pgn(const std::vector<Decoded>& messages) {
    std::map<std::uint32_t, int> n;
    for (const Decoded& d : messages) ++n[d.pgn];
    return n;
}

}  // namespace

TEST(BridgeSimCan, OneStepCarriesTheTruth) {
    bs::BridgeSimOptions o;
    o.own_id = "ferry";  // the one that turns
    rd::Harbour h{o};
    h.advance(100);  // t = 10 s: mid-turn (3 °/s from 8 s)

    n2k::Decoder decoder;
    const std::vector<Decoded> messages = decode_all(decoder, h.sim.can_frames(h.player), 0.0);
    const wake::model::Geodetic g = h.position(1);
    const double heading_deg = h.heading_deg(1);
    std::set<std::uint32_t> own_pgns;
    std::set<std::uint32_t> ais_mmsis;
    for (const Decoded& d : messages) {
        SCOPED_TRACE(d.pgn);
        ASSERT_TRUE(d.o.can_source);
        if (d.o.identity == codec::Identity::mmsi) {
            EXPECT_EQ(*d.o.can_source, 2U);
            ais_mmsis.insert(d.o.mmsi);
            continue;
        }
        EXPECT_EQ(*d.o.can_source, 1U);
        own_pgns.insert(d.pgn);
        expect_near_if(d.o.heading_true_deg, heading_deg, 0.003, "heading");
        expect_near_if(d.o.cog_true_deg, heading_deg, 0.003, "COG");
        expect_near_if(d.o.rot_deg_per_min, 180.0, 1e-3, "ROT");
        expect_near_if(d.o.sog_kn, 12.0, 0.01, "SOG");
        expect_near_if(d.o.stw_kn, 12.0, 0.01, "STW");
        expect_near_if(d.o.lat_deg, g.lat_deg, 1e-7, "latitude");
        expect_near_if(d.o.lon_deg, g.lon_deg, 1e-7, "longitude");
        if (d.pgn == wake::codec::n2k::pgn_gnss_position) {
            EXPECT_EQ(d.o.utc_date_yyyymmdd, 20260101);
            ASSERT_TRUE(d.o.utc_time_s_of_day);
            EXPECT_NEAR(*d.o.utc_time_s_of_day, 10.0, 1e-4);
        }
    }
    EXPECT_EQ(own_pgns,
              (std::set<std::uint32_t>{
                  wake::codec::n2k::pgn_vessel_heading, wake::codec::n2k::pgn_rate_of_turn,
                  wake::codec::n2k::pgn_speed, wake::codec::n2k::pgn_position_rapid,
                  wake::codec::n2k::pgn_cog_sog_rapid, wake::codec::n2k::pgn_gnss_position}));
    EXPECT_EQ(ais_mmsis, (std::set<std::uint32_t>{244123000U, 244789000U}));  // not the ferry

    // The tug, in its class A report.
    for (const Decoded& d : messages) {
        if (d.pgn != wake::codec::n2k::pgn_ais_class_a_position || d.o.mmsi != 244789000U) continue;
        ASSERT_TRUE(d.o.heading_true_deg && d.o.sog_kn && d.o.rot_deg_per_min);
        EXPECT_NEAR(*d.o.heading_true_deg, 45.0, 0.003);
        EXPECT_NEAR(*d.o.sog_kn, 8.0, 0.01);
        EXPECT_NEAR(*d.o.rot_deg_per_min, 0.0, 1e-9);
    }
}

TEST(BridgeSimCan, ARunAsCandumpLinesDecodesBack) {
    struct Case {
        const char* legend;
        bs::AisClass ais_class;
        double seconds;
        std::map<std::uint32_t, int> expected;
    };
    const Case cases[] = {
        {"class A, 2 s: static data once",
         bs::AisClass::a,
         2.0,
         {{127250, 20},
          {127251, 20},
          {128259, 20},
          {129025, 20},
          {129026, 20},
          {129029, 20},
          {129038, 40},  // 2 vessels × 20 steps
          {129794, 2}}},
        {"class B, 13 s: static data at 0, 6 and 12 s",
         bs::AisClass::b,
         13.0,
         {{127250, 130},
          {127251, 130},
          {128259, 130},
          {129025, 130},
          {129026, 130},
          {129029, 130},
          {129039, 260},
          {129809, 6},
          {129810, 6}}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        bs::BridgeSimOptions o;
        o.ais_class = c.ais_class;
        rd::Harbour h{o};
        std::vector<std::string> lines;
        bs::RunSinks sinks;
        sinks.frames = [&](double unix_time_s, const n2k::CanFrame& f) {
            lines.push_back(codec::candump::format_log_line(unix_time_s, "vcan0", f));
            return true;
        };
        const std::atomic<bool> stop{false};
        const bs::RunStats stats =
            bs::run_bridge_sim(h.player, h.sim, {10.0, 0.0, c.seconds}, sinks, stop);
        EXPECT_EQ(stats.datagrams, 0U);  // no datagram sink, no datagrams
        EXPECT_EQ(stats.can_frames, lines.size());
        EXPECT_EQ(stats.can_send_failures, 0U);

        n2k::Decoder decoder;
        std::vector<Decoded> messages;
        std::set<double> stamps;
        for (const std::string& text : lines) {
            const auto line = codec::candump::parse_line(text);
            ASSERT_TRUE(line && *line) << text;
            EXPECT_EQ((*line)->interface, "vcan0");
            ASSERT_TRUE((*line)->time_s);
            stamps.insert(*(*line)->time_s);
            for (Decoded& d : decode_all(decoder, {(*line)->frame}, *(*line)->time_s)) {
                messages.push_back(std::move(d));
            }
        }
        EXPECT_EQ(count_by_pgn(messages), c.expected);
        EXPECT_EQ(decoder.fast_packet_stats().lost(), 0U);
        // One stamp per step, the simulated time from the start.
        ASSERT_EQ(stamps.size(), static_cast<std::size_t>(std::lround(c.seconds * 10.0)));
        EXPECT_DOUBLE_EQ(*stamps.begin(), bs::default_start_unix_s);
        EXPECT_NEAR(*stamps.rbegin(), bs::default_start_unix_s + c.seconds - 0.1, 1e-6);
    }
}

TEST(BridgeSimCan, DatagramsAndFramesTogetherKeepOneSchedule) {
    rd::Harbour h{bs::BridgeSimOptions{}};
    int ais_static_sentences = 0;
    std::vector<n2k::CanFrame> frames;
    bs::RunSinks sinks;
    sinks.datagrams = [&](std::string_view d) {
        for (const std::string& line : rd::sentences_of({std::string{d}})) {
            if (rd::address_of(line) == "AIVDM" && rd::fields_of(line).at(2) == "1" &&
                rd::ais_type_of(line) == 5) {
                ++ais_static_sentences;
            }
        }
        return true;
    };
    sinks.frames = [&](double, const n2k::CanFrame& f) {
        frames.push_back(f);
        return true;
    };
    const std::atomic<bool> stop{false};
    const bs::RunStats stats = bs::run_bridge_sim(h.player, h.sim, {10.0, 0.0, 7.0}, sinks, stop);
    EXPECT_EQ(stats.steps, 70U);
    EXPECT_GT(stats.datagrams, 0U);
    EXPECT_EQ(stats.can_frames, frames.size());
    n2k::Decoder decoder;
    const std::map<std::uint32_t, int> n = count_by_pgn(decode_all(decoder, frames, 0.0));
    EXPECT_EQ(ais_static_sentences, 4);  // messages 5 at 0 and 6 s, 2 vessels
    EXPECT_EQ(n.at(129794), 4);          // and their PGNs at the same times
    EXPECT_EQ(n.at(129038), 140);
}
