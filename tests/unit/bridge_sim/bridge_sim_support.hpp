// The harbour scenario (config/scenarios/harbour.toml) ready to play through a BridgeSim, and
// functions that take a step's datagrams apart into sentences, for the bridge simulator tests.
#pragma once

#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bridge_sim.hpp"
#include "config/loaders.hpp"
#include "model/scenario.hpp"
#include "model/vessel_class.hpp"
#include "sentence_reader.hpp"

namespace wake::bridge_sim::test {

// The sentence reader's functions beside the harbour's, under the one name these tests use.
using namespace wake::testing::sentence;

inline model::Scenario load_harbour() {
    auto loaded = config::load_scenario(WAKE_SOURCE_DIR "/config/scenarios/harbour.toml",
                                        model::builtin_vessel_classes());
    EXPECT_TRUE(loaded) << loaded.error().message;
    return std::move(loaded).value_or(model::Scenario{});
}

/// The simulator of `scenario` with the built-in classes. A refusal is a broken test (the
/// harbour has the vessels these tests name), thrown so that gtest fails the test that made it
/// with the message: a fixture's constructor has no ASSERT to stop with.
inline BridgeSim create_sim(const model::Scenario& scenario, const BridgeSimOptions& options) {
    auto made = BridgeSim::create(scenario, model::builtin_vessel_classes(), options);
    if (!made) throw std::runtime_error("BridgeSim::create: " + made.error().message);
    return std::move(made).value();
}

/// Scenario, player and simulator together; the player stays at t = 0 until stepped.
struct Harbour {
    explicit Harbour(const BridgeSimOptions& options)
        : scenario(load_harbour()), player(scenario), sim(create_sim(scenario, options)) {}

    /// Steps the player `steps` times by 0.1 s, the default rate's step.
    void advance(int steps) {
        for (int k = 0; k < steps; ++k) player.step(0.1);
    }
    /// Vessel `i`'s position at the player's time.
    [[nodiscard]] model::Geodetic position(std::size_t i) const {
        const model::TruthState& t = player.truth(i);
        return player.frame().to_geodetic({t.east_m, t.north_m, 0.0});
    }
    /// Vessel `i`'s heading at the player's time, degrees.
    [[nodiscard]] double heading_deg(std::size_t i) const {
        return player.truth(i).heading_rad * 180.0 / std::numbers::pi;
    }

    model::Scenario scenario;
    model::ScenarioPlayer player;
    BridgeSim sim;
};

/// IEC 61162-450 datagram header.
inline constexpr std::string_view udpbc{"UdPbC\0", 6};

/// A line without its leading `\…\` tag block, if it has one.
inline std::string strip_tag_block(const std::string& line) {
    if (line.empty() || line.front() != '\\') return line;
    const std::size_t close = line.find('\\', 1);
    return close == std::string::npos ? line : line.substr(close + 1);
}

/// Every line of every datagram, with the IEC 61162-450 header removed (tag blocks kept).
inline std::vector<std::string> sentences_of(const std::vector<std::string>& datagrams) {
    std::vector<std::string> out;
    for (std::string_view d : datagrams) {
        if (d.substr(0, udpbc.size()) == udpbc) d.remove_prefix(udpbc.size());
        for (std::string& line : lines_of(d)) out.push_back(std::move(line));
    }
    return out;
}

/// `GPRMC`, `AIVDM`, … of a sentence (tag block ignored).
inline std::string address_of(const std::string& line) {
    return fields_of(strip_tag_block(line)).at(0);
}

/// The AIS message id of a single-sentence `!AIVDM`, or of the first fragment of a longer one.
inline unsigned ais_type_of(const std::string& line) {
    const std::vector<std::string> f = fields_of(strip_tag_block(line));
    return static_cast<unsigned>(Payload{f.at(5).substr(0, 1), 0}.u(0, 6));
}

}  // namespace wake::bridge_sim::test
