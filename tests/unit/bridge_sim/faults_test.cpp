// Fault injection: the parser of --faults, and faults that do what they say on whole steps of
// the harbour scenario (drop=1 sends nothing, corrupt=1 breaks every checksum, a seed repeats
// the pattern).
#include <gtest/gtest.h>

#include <string>

#include "bridge_sim.hpp"
#include "bridge_sim_support.hpp"
#include "faults.hpp"
#include "sentence_reader.hpp"

namespace bs = wake::bridge_sim;
namespace rd = wake::bridge_sim::test;

TEST(BridgeSimFaults, ParsesSpecs) {
    struct Case {
        const char* legend;
        const char* spec;
        bs::FaultRates expected;
    };
    const Case cases[] = {
        {"all four", "drop=0.1,corrupt=0.2,dup=0.3,reorder=0.4", {0.1, 0.2, 0.3, 0.4}},
        {"one, bounds", "corrupt=1", {0.0, 1.0, 0.0, 0.0}},
        {"zero", "reorder=0", {}},
        {"empty", "", {}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto r = bs::parse_faults(c.spec);
        ASSERT_TRUE(r.has_value()) << r.error().message;
        EXPECT_DOUBLE_EQ(r->drop, c.expected.drop);
        EXPECT_DOUBLE_EQ(r->corrupt, c.expected.corrupt);
        EXPECT_DOUBLE_EQ(r->dup, c.expected.dup);
        EXPECT_DOUBLE_EQ(r->reorder, c.expected.reorder);
    }
}

TEST(BridgeSimFaults, RejectsBadSpecsWithTheReason) {
    struct Case {
        const char* legend;
        const char* spec;
        const char* error;
    };
    const Case cases[] = {
        {"unknown fault", "lose=0.1", "unknown fault 'lose' (drop, corrupt, dup, reorder)"},
        {"above one", "drop=1.5", "'drop' needs a probability in [0, 1], got '1.5'"},
        {"negative", "dup=-0.1", "'dup' needs a probability in [0, 1], got '-0.1'"},
        {"not a number", "reorder=x", "'reorder' needs a probability in [0, 1], got 'x'"},
        {"trailing junk", "drop=0.1x", "'drop' needs a probability in [0, 1], got '0.1x'"},
        {"empty value", "corrupt=", "'corrupt' needs a probability in [0, 1], got ''"},
        {"infinite", "drop=inf", "'drop' needs a probability in [0, 1], got 'inf'"},
        {"no value", "drop", "expected NAME=P, got 'drop'"},
        {"a bad second item", "drop=0.1,dup", "expected NAME=P, got 'dup'"},
        {"an empty item", "drop=0.1,,dup=0.2", "expected NAME=P, got ''"},
        {"an unknown name's value is read first", "lose=2",
         "'lose' needs a probability in [0, 1], got '2'"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto r = bs::parse_faults(c.spec);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error().message, c.error);
        EXPECT_EQ(r.error().kind, wake::common::SetupError::Kind::invalid);
    }
}

TEST(BridgeSimFaults, DropAllSendsNothing) {
    bs::BridgeSimOptions o;
    o.faults.drop = 1.0;
    rd::Harbour h{o};
    for (int k = 0; k < 30; ++k) {
        EXPECT_TRUE(h.sim.datagrams(h.player).empty());
        h.player.step(0.1);
    }
    EXPECT_GT(h.sim.fault_counts().offered, 0U);
    EXPECT_EQ(h.sim.fault_counts().dropped, h.sim.fault_counts().offered);
    EXPECT_EQ(h.sim.fault_counts().sent, 0U);
}

TEST(BridgeSimFaults, CorruptAllFailsEveryChecksum) {
    for (const bs::Format format : {bs::Format::nmea, bs::Format::iec61162_450}) {
        SCOPED_TRACE(bs::format_name(format));
        bs::BridgeSimOptions o;
        o.format = format;
        o.faults.corrupt = 1.0;
        rd::Harbour h{o};
        std::size_t lines = 0;
        for (int k = 0; k < 30; ++k) {
            for (const std::string& line : rd::sentences_of(h.sim.datagrams(h.player))) {
                EXPECT_FALSE(rd::checksum_ok(rd::strip_tag_block(line))) << line;
                ++lines;
            }
            h.player.step(0.1);
        }
        EXPECT_GT(lines, 0U);
        EXPECT_EQ(h.sim.fault_counts().corrupted, lines);
    }
}

TEST(BridgeSimFaults, DupSendsEachSentenceTwiceInARow) {
    bs::BridgeSimOptions o;
    o.faults.dup = 1.0;
    rd::Harbour h{o};
    const std::vector<std::string> lines = rd::sentences_of(h.sim.datagrams(h.player));
    ASSERT_EQ(lines.size() % 2, 0U);
    for (std::size_t i = 0; i < lines.size(); i += 2) EXPECT_EQ(lines[i], lines[i + 1]);
    EXPECT_EQ(h.sim.fault_counts().duplicated * 2, lines.size());
}

TEST(BridgeSimFaults, ReorderSwapsNeighbours) {
    bs::BridgeSimOptions clean_options;
    rd::Harbour clean{clean_options};
    bs::BridgeSimOptions o;
    o.faults.reorder = 1.0;
    rd::Harbour h{o};
    const std::vector<std::string> a = clean.sim.own_ship_sentences(clean.player);
    const std::vector<std::string> own = rd::lines_of(h.sim.datagrams(h.player).front());
    ASSERT_EQ(own.size(), a.size());
    for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
        EXPECT_EQ(own[i], a[i + 1]);
        EXPECT_EQ(own[i + 1], a[i]);
    }
}

TEST(BridgeSimFaults, SeedReproducesThePattern) {
    auto run = [](std::uint64_t seed) {
        bs::BridgeSimOptions o;
        o.faults = {0.2, 0.2, 0.2, 0.2};
        o.seed = seed;
        rd::Harbour h{o};
        std::vector<std::string> all;
        for (int k = 0; k < 50; ++k) {
            for (std::string& d : h.sim.datagrams(h.player)) all.push_back(std::move(d));
            h.player.step(0.1);
        }
        return all;
    };
    EXPECT_EQ(run(42), run(42));
    EXPECT_NE(run(42), run(43));
}

TEST(BridgeSimFaults, CorruptionChangesOneBodyCharacter) {
    const std::string clean = wake::codec::nmea::write_hdt(123.4, "HE");
    ASSERT_TRUE(rd::checksum_ok(clean));
    for (std::uint32_t pick = 0; pick < 40; ++pick) {
        SCOPED_TRACE(pick);
        std::string s = clean;
        bs::corrupt_item(s, pick);
        EXPECT_EQ(s.size(), clean.size());
        EXPECT_EQ(s.front(), '$');
        EXPECT_EQ(s.substr(s.size() - 5), clean.substr(clean.size() - 5));
        EXPECT_FALSE(rd::checksum_ok(s));
    }
}
