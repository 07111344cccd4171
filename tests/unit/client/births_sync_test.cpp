// The births subscription's one state machine (client::BirthsSync), which the live set and the
// viewer's births feed both follow: which frames apply and which wait for a live set (gaps,
// births before any live set, ticks seen twice or late, undecodable vessels), what a keeper is
// handed for those that apply, in what order, and the counts. Hand-built messages, no server.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "births_messages.hpp"
#include "stream/client/births_sync.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::client {
namespace {

using Outcome = BirthsSync::Outcome;
using testing::add_run;
using testing::births_frame;
using testing::Launch;

/// Writes down every call, `|` between them: "forget", "advance T", "KEY[ whole][ snap] N"
/// (N particles in R runs, R shown when not 1).
class Recorder final : public BirthsKeeper {
public:
    std::string calls;

    void forget_all() override { add("forget"); }
    void advance_to(std::uint64_t tick) override { add("advance " + std::to_string(tick)); }
    void take_vessel(const VesselBirths& b) override {
        std::ostringstream s;
        s << b.key << (b.live_set ? " whole" : "") << (b.in_snapshot ? " snap" : "") << ' '
          << b.particles.size();
        if (b.runs.size() != 1) s << '/' << b.runs.size();
        add(s.str());
    }

private:
    void add(const std::string& call) { calls += (calls.empty() ? "" : "|") + call; }
};

/// A frame at `tick`, a snapshot when `snapshot`, its vessels as space-separated keys: a key
/// alone has one birth; `key*` its whole live set of two particles of two ages; `key!` a
/// particle cut short (truncated).
v1::BirthsFrame frame(std::uint64_t tick, bool snapshot, std::string_view vessels) {
    v1::BirthsFrame b = births_frame(tick, snapshot);
    std::istringstream in{std::string{vessels}};
    std::string token;
    while (in >> token) {
        v1::BirthsFrame_VesselBirths& v = *b.add_vessels();
        const char mark = token.back();
        const bool whole = mark == '*' || snapshot;
        v.set_key(mark == '*' || mark == '!' ? token.substr(0, token.size() - 1) : token);
        v.set_live_set(whole);
        const Launch p{1.0F, 2.0F, 0.5F, 1.0F, 0.0F, 1.0F, -9.8F, 100};
        if (whole) {
            add_run(v, v1::EMITTER_SHIP_WAVE, 1, {p}, true);
            add_run(v, v1::EMITTER_STERN, 0, {p}, true);
        } else {
            add_run(v, v1::EMITTER_BOW, 0, {p}, false);
        }
        if (mark == '!') v.mutable_particles()->pop_back();
    }
    return b;
}

struct Step {
    std::uint64_t tick;
    bool snapshot;
    std::string_view vessels;
    Outcome expected;
    std::string_view calls;  ///< what the keeper was handed for this frame
};

struct SyncCase {
    const char* legend;
    std::vector<Step> steps;
    bool in_step;        ///< after the last step
    std::uint64_t tick;  ///< of the last frame taken
    BirthsSync::Stats stats;
};

constexpr bool births_only = false;
constexpr bool live_sets = true;

// Stats: births, live_set_particles, resyncs, vessel_sets, snapshot_vessels, out_of_step,
// bad_messages.
const SyncCase sync_cases[] = {
    {"births before any live set wait for one; the tick after it applies",
     {{5, births_only, "a", Outcome::out_of_step, ""},
      {6, births_only, "a", Outcome::out_of_step, ""},
      {7, live_sets, "a b", Outcome::resynced,
       "forget|advance 7|a whole snap 2/2|b whole snap 2/2"},
      {8, births_only, "a", Outcome::applied, "advance 8|a 1"}},
     true,
     8,
     {1, 4, 1, 0, 2, 2, 0}},
    {"a tick lost: it, the ticks after it and the lost one arriving late all wait",
     {{10, live_sets, "a", Outcome::resynced, "forget|advance 10|a whole snap 2/2"},
      {11, births_only, "a", Outcome::applied, "advance 11|a 1"},
      {13, births_only, "a", Outcome::out_of_step, ""},
      {14, births_only, "a", Outcome::out_of_step, ""},
      {12, births_only, "a", Outcome::out_of_step, ""}},
     false,
     11,
     {1, 2, 1, 0, 1, 3, 0}},
    {"the live set after a gap starts afresh and the tick after it applies",
     {{10, live_sets, "a", Outcome::resynced, "forget|advance 10|a whole snap 2/2"},
      {12, births_only, "a", Outcome::out_of_step, ""},
      {15, live_sets, "b", Outcome::resynced, "forget|advance 15|b whole snap 2/2"},
      {16, births_only, "b", Outcome::applied, "advance 16|b 1"}},
     true,
     16,
     {1, 4, 2, 0, 2, 1, 0}},
    {"a tick seen twice or an older one is a gap: refused, and what follows until a live set",
     {{20, live_sets, "a", Outcome::resynced, "forget|advance 20|a whole snap 2/2"},
      {21, births_only, "a", Outcome::applied, "advance 21|a 1"},
      {21, births_only, "a", Outcome::out_of_step, ""},
      {20, births_only, "a", Outcome::out_of_step, ""},
      {22, births_only, "a", Outcome::out_of_step, ""},
      {22, live_sets, "a", Outcome::resynced, "forget|advance 22|a whole snap 2/2"}},
     true,
     22,
     {1, 4, 2, 0, 2, 3, 0}},
    {"a live set while in step, at the very next tick or any other, starts afresh",
     {{1, live_sets, "a", Outcome::resynced, "forget|advance 1|a whole snap 2/2"},
      {2, births_only, "a", Outcome::applied, "advance 2|a 1"},
      {3, live_sets, "a", Outcome::resynced, "forget|advance 3|a whole snap 2/2"},
      {9, live_sets, "", Outcome::resynced, "forget|advance 9"},
      {10, births_only, "", Outcome::applied, "advance 10"}},
     true,
     10,
     {1, 4, 3, 0, 2, 0, 0}},
    {"a vessel's own live set outside a snapshot is whole, and counted as a vessel set",
     {{1, live_sets, "a", Outcome::resynced, "forget|advance 1|a whole snap 2/2"},
      {2, births_only, "a* b", Outcome::applied, "advance 2|a whole 2/2|b 1"},
      {3, births_only, "b*", Outcome::applied, "advance 3|b whole 2/2"}},
     true,
     3,
     {1, 6, 1, 2, 1, 0, 0}},
    {"an undecodable vessel: the ones before it were handed over, not it nor those after",
     {{1, live_sets, "a", Outcome::resynced, "forget|advance 1|a whole snap 2/2"},
      {2, births_only, "a b! c", Outcome::bad_message, "advance 2|a 1"},
      {3, births_only, "a", Outcome::out_of_step, ""},
      {4, live_sets, "a", Outcome::resynced, "forget|advance 4|a whole snap 2/2"}},
     true,
     4,
     {1, 4, 2, 0, 2, 1, 1}},
    {"an undecodable vessel in a snapshot leaves it out of step",
     {{1, live_sets, "a!", Outcome::bad_message, "forget|advance 1"},
      {2, births_only, "a", Outcome::out_of_step, ""}},
     false,
     1,
     {0, 0, 0, 0, 0, 1, 1}},
};

TEST(ClientBirthsSync, AppliesWhatBuildsOnTheLastTickAndWaitsForALiveSetOtherwise) {
    for (const SyncCase& c : sync_cases) {
        SCOPED_TRACE(c.legend);
        BirthsSync sync;
        Recorder keeper;
        for (const Step& s : c.steps) {
            SCOPED_TRACE(s.tick);
            keeper.calls.clear();
            EXPECT_EQ(sync.take(frame(s.tick, s.snapshot, s.vessels), keeper), s.expected);
            EXPECT_EQ(keeper.calls, s.calls);
        }
        EXPECT_EQ(sync.in_step(), c.in_step);
        EXPECT_EQ(sync.tick(), c.tick);
        const BirthsSync::Stats& st = sync.stats();
        EXPECT_EQ(st.births, c.stats.births);
        EXPECT_EQ(st.live_set_particles, c.stats.live_set_particles);
        EXPECT_EQ(st.resyncs, c.stats.resyncs);
        EXPECT_EQ(st.vessel_sets, c.stats.vessel_sets);
        EXPECT_EQ(st.snapshot_vessels, c.stats.snapshot_vessels);
        EXPECT_EQ(st.out_of_step, c.stats.out_of_step);
        EXPECT_EQ(st.bad_messages, c.stats.bad_messages);
    }
}

TEST(ClientBirthsSync, HandsOverParticlesInRunOrderWithTheFramesClock) {
    BirthsSync sync;
    Recorder keeper;
    v1::BirthsFrame snap = births_frame(30, true);
    snap.set_step_s(0.05);
    auto& a = *snap.add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_SHIP_WAVE, 4,
            {{1.0F, 0, 0, 0, 0, 0, 0, 10}, {2.0F, 0, 0, 0, 0, 0, 0, 10}}, true);
    add_run(a, v1::EMITTER_BOW, 1, {{3.0F, 0, 0, 0, 0, 0, 0, 7}}, true);
    std::vector<Particle> seen;
    std::vector<BirthRun> runs;
    struct Copier final : BirthsKeeper {
        std::vector<Particle>* seen;
        std::vector<BirthRun>* runs;
        void forget_all() override {}
        void advance_to(std::uint64_t) override {}
        void take_vessel(const VesselBirths& b) override {
            seen->assign(b.particles.begin(), b.particles.end());
            runs->assign(b.runs.begin(), b.runs.end());
        }
    } copier;
    copier.seen = &seen;
    copier.runs = &runs;
    ASSERT_EQ(sync.take(snap, copier), Outcome::resynced);
    EXPECT_EQ(sync.step_s(), 0.05);
    EXPECT_EQ(sync.time_s(), snap.time_s());
    ASSERT_EQ(runs.size(), 2U);
    EXPECT_EQ(runs[0].emitter, Emitter::ship_wave);
    EXPECT_EQ(runs[0].count, 2U);
    EXPECT_EQ(runs[0].birth_tick, 26U);
    EXPECT_EQ(runs[1].emitter, Emitter::bow);
    ASSERT_EQ(seen.size(), 3U);
    EXPECT_EQ(seen[0].x0, 1.0F);
    EXPECT_EQ(seen[1].x0, 2.0F);
    EXPECT_EQ(seen[2].birth_tick, 29U);
    EXPECT_EQ(seen[2].death_tick, 36U);

    // A refused frame leaves the clock and the last error as they were.
    v1::BirthsFrame late = births_frame(40, false);
    late.set_step_s(0.5);
    EXPECT_EQ(sync.take(late, keeper), Outcome::out_of_step);
    EXPECT_EQ(sync.tick(), 30U);
    EXPECT_EQ(sync.step_s(), 0.05);
    EXPECT_EQ(sync.last_error(), BirthsError::none);
    EXPECT_TRUE(keeper.calls.empty());
}

TEST(ClientBirthsSync, AnUndecodableVesselSaysWhy) {
    BirthsSync sync;
    Recorder keeper;
    v1::BirthsFrame snap = frame(1, true, "a");
    snap.mutable_vessels(0)->mutable_particles()->push_back('\0');
    EXPECT_EQ(sync.take(snap, keeper), Outcome::bad_message);
    EXPECT_EQ(sync.last_error(), BirthsError::trailing_bytes);
    EXPECT_FALSE(sync.in_step());
}

TEST(ClientBirthsSync, ARestartWaitsForTheNewConnectionsLiveSetAndKeepsTheCounts) {
    BirthsSync sync;
    Recorder keeper;
    ASSERT_EQ(sync.take(frame(1, true, "a"), keeper), Outcome::resynced);
    ASSERT_EQ(sync.take(frame(2, false, "a"), keeper), Outcome::applied);
    sync.restart();
    EXPECT_FALSE(sync.in_step());
    keeper.calls.clear();
    EXPECT_EQ(sync.take(frame(3, false, "a"), keeper), Outcome::out_of_step)
        << "the tick after the old connection's last";
    EXPECT_TRUE(keeper.calls.empty());
    ASSERT_EQ(sync.take(frame(500, true, "a"), keeper), Outcome::resynced);
    EXPECT_EQ(sync.take(frame(501, false, "a"), keeper), Outcome::applied);
    EXPECT_EQ(sync.stats().resyncs, 2U);
    EXPECT_EQ(sync.stats().births, 2U);
    EXPECT_EQ(sync.stats().out_of_step, 1U);
}

}  // namespace
}  // namespace wake::client
