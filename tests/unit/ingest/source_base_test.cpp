// What a kind of source gets from SourceBase: its name, its state with the reason and the
// reconnects it counts, its counters' snapshot; and what each kind of the table says it counts
// of its own (its metric families, Source::add_metrics).
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <asio/io_context.hpp>

#include "codec/error.hpp"
#include "codec/observation.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"
#include "metrics/registry.hpp"

namespace wake::ingest {
namespace {

/// A kind that is nothing but the base: what it does on its own thread, the test does by hand.
class BareSource final : public SourceBase {
public:
    BareSource(std::string uri, ObservationSink sink)
        : SourceBase(std::move(uri), std::move(sink), [] { return 12.5; }) {}
    [[nodiscard]] common::SetupResult<> start() override {
        set_live();
        return {};
    }
    void stop() noexcept override { set_state(SourceState::stopped); }
    void lose(std::string why) { set_state(SourceState::reconnecting, std::move(why)); }
    void give_up(std::string why) { set_state(SourceState::failed, std::move(why)); }
    void back() { set_live(); }
    /// One datagram of one line, decoded.
    void arrive(codec::Observation obs) {
        hand_on(std::move(obs), now_s());
        counters().add_line();
        counters().add_datagram(20);
    }
    /// One datagram of one line, rejected.
    void reject(codec::Error e) {
        counters().add_reject(e);
        counters().add_line();
        counters().add_datagram(7);
    }
    void say(codec::Observation obs) { hand_on_uncounted(std::move(obs), now_s()); }
};

struct Handed {
    std::string sentence;
    double time_s;
};

struct Step {
    const char* legend;
    std::function<void(BareSource&)> act;
    SourceState state;
    const char* reason;
    std::uint64_t reconnects;
};

void run_steps(const std::vector<Step>& steps) {
    BareSource source{"test://bus", [](codec::Observation&&, double) {}};
    for (const Step& s : steps) {
        SCOPED_TRACE(s.legend);
        s.act(source);
        EXPECT_EQ(source.state(), s.state);
        EXPECT_EQ(source.state_reason(), s.reason);
        EXPECT_EQ(source.stats().reconnects, s.reconnects);
    }
}

TEST(SourceBase, StateCarriesItsReasonAndCountsReconnects) {
    run_steps({
        {"made: stopped", [](BareSource&) {}, SourceState::stopped, "", 0},
        {"started", [](BareSource& s) { (void)s.start(); }, SourceState::live, "", 0},
        {"its bus gone", [](BareSource& s) { s.lose("interface vcan9 is down"); },
         SourceState::reconnecting, "interface vcan9 is down", 0},
        {"the bus back: a reconnect, the reason gone", [](BareSource& s) { s.back(); },
         SourceState::live, "", 1},
        {"gone again, another reason", [](BareSource& s) { s.lose("no interface vcan9"); },
         SourceState::reconnecting, "no interface vcan9", 1},
        {"back again", [](BareSource& s) { s.back(); }, SourceState::live, "", 2},
        {"live while live: no reconnect", [](BareSource& s) { s.back(); }, SourceState::live, "",
         2},
        {"failed, with why", [](BareSource& s) { s.give_up("no such map"); }, SourceState::failed,
         "no such map", 2},
        {"stopped: no reason", [](BareSource& s) { s.stop(); }, SourceState::stopped, "", 2},
        {"started again from stopped: not a reconnect", [](BareSource& s) { (void)s.start(); },
         SourceState::live, "", 2},
    });
}

TEST(SourceBase, NotLiveUntilItsDeviceCameIsNoReconnect) {
    // A bus missing at start-up (can://), or a gateway that has not answered yet (modbus-tcp:):
    // coming live the first time is not coming back.
    run_steps({
        {"waiting from the start", [](BareSource& s) { s.lose("no interface vcan9"); },
         SourceState::reconnecting, "no interface vcan9", 0},
        {"still waiting", [](BareSource& s) { s.lose("interface vcan9 is down"); },
         SourceState::reconnecting, "interface vcan9 is down", 0},
        {"live the first time", [](BareSource& s) { s.back(); }, SourceState::live, "", 0},
        {"gone", [](BareSource& s) { s.lose("interface vcan9 is down"); },
         SourceState::reconnecting, "interface vcan9 is down", 0},
        {"back", [](BareSource& s) { s.back(); }, SourceState::live, "", 1},
    });
}

TEST(SourceBase, NamesItselfByItsUriAndCountsWhatItHandsOn) {
    std::vector<Handed> handed;
    BareSource source{"test://bus?x=1", [&](codec::Observation&& obs, double time_s) {
                          handed.push_back({obs.sentence, time_s});
                      }};
    EXPECT_EQ(source.name(), "test://bus?x=1");
    EXPECT_EQ(source.bound_uri(), "test://bus?x=1");
    ASSERT_TRUE(source.start());

    codec::Observation hdt;
    hdt.sentence = "HDT";
    hdt.dropped.add(codec::DroppedField::heading_true, codec::DropReason::out_of_range);
    source.arrive(hdt);
    source.arrive(hdt);
    source.reject(codec::Error::bad_checksum);
    // What the source says of itself goes to the sink but is not counted as arrived.
    codec::Observation gone;
    gone.sentence = "GONE";
    gone.link_lost = true;
    source.say(gone);

    ASSERT_EQ(handed.size(), 3U);
    EXPECT_EQ(handed[0].sentence, "HDT");
    EXPECT_EQ(handed[0].time_s, 12.5);  // the clock it was given
    EXPECT_EQ(handed[2].sentence, "GONE");

    const SourceStats s = source.stats();
    EXPECT_EQ(s.datagrams, 3U);
    EXPECT_EQ(s.bytes, 47U);
    EXPECT_EQ(s.lines, 3U);
    EXPECT_EQ(s.observations, 2U);
    EXPECT_EQ(s.rejected(), 1U);
    EXPECT_EQ(s.rejects[static_cast<std::size_t>(codec::Error::bad_checksum)], 1U);
    EXPECT_EQ(s.lines,
              s.observations + s.rejected() + s.fragments_buffered + s.fast_packet_frames_buffered);
    ASSERT_EQ(s.by_sentence.size(), 1U);
    EXPECT_EQ(s.by_sentence.at("HDT"), 2U);
    EXPECT_EQ(s.fields_dropped[field_drop_index(codec::DroppedField::heading_true,
                                                codec::DropReason::out_of_range)],
              2U);
    EXPECT_EQ(source.ais_stats().timed_out + source.ais_stats().evicted, 0U);
}

TEST(SourceKinds, EachKindsSourceIsNamedByItsUriAndReportsTheFamiliesOfItsOwn) {
    struct Case {
        const char* legend;
        const char* uri;
        const char* own;  ///< the first sample its own families write, before anything happened
    };
    const Case cases[] = {
        {"UDP: nothing of its own", "udp://127.0.0.1:0", nullptr},
        {"SocketCAN: nothing of its own", "can://vcan9", nullptr},
        {"a candump log: its clock", "candump:/nonexistent/bus.log",
         "wake_log_clock_jumps_total{source=\"S\",direction=\"forward\"} 0\n"},
        {"an NMEA log: its clock", "file:/nonexistent/nmea.log",
         "wake_log_clock_jumps_total{source=\"S\",direction=\"forward\"} 0\n"},
        {"Modbus TCP: its requests", "modbus-tcp://127.0.0.1:1502",
         "wake_modbus_polls_total{source=\"S\"} 0\n"},
        {"Modbus RTU: its requests", "modbus-rtu:/dev/null",
         "wake_modbus_polls_total{source=\"S\"} 0\n"},
    };
    asio::io_context io;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto kind = find_source_kind(c.uri);
        ASSERT_TRUE(kind) << kind.error().message;
        const auto options = (*kind)->read_options({c.uri, nullptr, nullptr});
        ASSERT_TRUE(options) << options.error().message;
        const std::unique_ptr<Source> source = (*kind)->make(
            c.uri, **options,
            {io.get_executor(), [](codec::Observation&&, double) {}, [] { return 0.0; }});
        EXPECT_EQ(source->name(), c.uri);
        EXPECT_EQ(source->bound_uri(), c.uri);
        EXPECT_EQ(source->state(), SourceState::stopped);
        EXPECT_EQ(source->state_reason(), "");
        EXPECT_EQ(source->stats().lines, 0U);
        // Its kind's families are its own: declared and written by the source, there at zero
        // from the start (every such source is listed in them), none for a kind without any.
        metrics::Registry registry;
        source->add_metrics(registry, "source=\"S\"");
        const std::string text = registry.text();
        if (c.own == nullptr) {
            EXPECT_EQ(text, "");
        } else {
            EXPECT_NE(text.find(c.own), std::string::npos) << text;
        }
    }
}

}  // namespace
}  // namespace wake::ingest
