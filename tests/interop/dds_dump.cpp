// wake-dds-dump: wake's topics read with Fast DDS through the daemon's own participant and
// generated types (wake::dds_client's Participant, not DdsFeed's births sync), one JSON line a
// sample, printed exactly as wake-cyclone-tap prints Cyclone DDS's: the reference the interop
// test compares Cyclone's reading of the same samples with.
//
//     wake-dds-dump dds://DOMAIN[?partition=P] [--samples N] [--seconds S]
//
// First line {"ready":...} once its readers exist; stops after --samples (0: no limit) or
// --seconds (0: none), or on SIGINT/SIGTERM.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "wake/v1/wake.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msgs = wake_msgs::msg::dds_;
using wake::dds::Channel;

volatile std::sig_atomic_t stop_requested = 0;

extern "C" void on_signal(int /*signo*/) {
    stop_requested = 1;
}

// The JSON of wake-cyclone-tap (cyclone_tap.c), built the same way: strings escaped as RFC
// 8259 §7 asks, doubles with 17 digits or null where not finite, particles as length and
// FNV-1a 64.
class Line {
public:
    Line(const char* topic, const std::string& key, std::uint64_t clock_id, std::uint64_t tick) {
        text_ = "{\"topic\":\"";
        text_ += topic;
        text_ += "\",\"key\":";
        string(key);
        number("clock_id", clock_id);
        number("tick", tick);
    }
    void string(const std::string& s) {
        text_ += '"';
        for (const char ch : s) {
            const auto c = static_cast<unsigned char>(ch);
            if (c == '"' || c == '\\') {
                text_ += '\\';
                text_ += ch;
            } else if (c < 0x20) {
                char esc[8];
                std::snprintf(esc, sizeof esc, "\\u%04x", c);
                text_ += esc;
            } else {
                text_ += ch;
            }
        }
        text_ += '"';
    }
    void text(const char* name, const std::string& s) {
        field(name);
        string(s);
    }
    void number(const char* name, std::uint64_t v) {
        field(name);
        text_ += std::to_string(v);
    }
    void real(const char* name, double v) {
        field(name);
        if (!std::isfinite(v)) {
            text_ += "null";
            return;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        text_ += buf;
    }
    void flag(const char* name, bool v) {
        field(name);
        text_ += v ? "true" : "false";
    }
    template <class Seq>
    void list(const char* name, const Seq& values) {
        field(name);
        text_ += '[';
        bool first = true;
        for (const auto v : values) {
            if (!first) text_ += ',';
            first = false;
            text_ += std::to_string(static_cast<unsigned long>(v));
        }
        text_ += ']';
    }
    void strings(const char* name, const std::vector<std::string>& values) {
        field(name);
        text_ += '[';
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i != 0) text_ += ',';
            string(values[i]);
        }
        text_ += ']';
    }
    void particles(const std::vector<std::uint8_t>& bytes) {
        std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64 (draft-eastlake-fnv §2)
        for (const std::uint8_t b : bytes) {
            h ^= b;
            h *= 1099511628211ULL;
        }
        number("particles_bytes", bytes.size());
        char hex[24];
        std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
        text("particles_fnv1a", hex);
    }
    void print() {
        text_ += "}\n";
        std::fwrite(text_.data(), 1, text_.size(), stdout);
    }

private:
    void field(const char* name) {
        text_ += ",\"";
        text_ += name;
        text_ += "\":";
    }
    std::string text_;
};

void print(const msgs::FleetState_& s) {
    Line l{"rt/wake/fleet", s.key(), s.clock_id(), s.tick()};
    l.text("shard", s.shard());
    l.real("time_s", s.time_s());
    l.real("step_s", s.step_s());
    l.real("origin_lat_deg", s.origin_lat_deg());
    l.real("origin_lon_deg", s.origin_lon_deg());
    l.number("mmsi", s.mmsi());
    l.text("name", s.name());
    l.flag("has_position", s.has_position());
    l.real("lat_deg", s.lat_deg());
    l.real("lon_deg", s.lon_deg());
    l.real("east_m", s.east_m());
    l.real("north_m", s.north_m());
    l.flag("has_heading", s.has_heading());
    l.real("heading_deg", s.heading_deg());
    l.flag("has_speed", s.has_speed());
    l.real("speed_kn", s.speed_kn());
    l.real("length_m", s.length_m());
    l.real("beam_m", s.beam_m());
    l.real("age_s", s.age_s());
    l.flag("stale", s.stale());
    l.flag("emitting", s.emitting());
    l.flag("position_is_antenna", s.position_is_antenna());
    l.strings("sources", s.sources());
    l.print();
}

// One line per vessel entry, as wake-cyclone-tap prints them.
void print(const msgs::Births_& s) {
    for (const msgs::VesselBirths_& e : s.vessels()) {
        Line l{"rt/wake/births", e.key(), s.clock_id(), s.tick()};
        l.text("shard", s.shard());
        l.real("time_s", s.time_s());
        l.real("step_s", s.step_s());
        l.real("origin_lat_deg", s.origin_lat_deg());
        l.real("origin_lon_deg", s.origin_lon_deg());
        l.number("part", s.part());
        l.number("parts", s.parts());
        l.flag("has_position", e.has_position());
        l.real("lat_deg", e.lat_deg());
        l.real("lon_deg", e.lon_deg());
        l.real("east_m", e.east_m());
        l.real("north_m", e.north_m());
        l.flag("has_heading", e.has_heading());
        l.real("heading_deg", e.heading_deg());
        l.flag("has_speed", e.has_speed());
        l.real("speed_kn", e.speed_kn());
        l.real("length_m", e.length_m());
        l.real("beam_m", e.beam_m());
        l.real("age_s", e.age_s());
        l.flag("stale", e.stale());
        l.flag("emitting", e.emitting());
        l.flag("position_is_antenna", e.position_is_antenna());
        l.flag("continues", e.continues());
        l.number("encoding", e.encoding());
        l.real("resolution_m", static_cast<double>(e.resolution_m()));
        l.list("run_emitters", e.run_emitters());
        l.list("run_counts", e.run_counts());
        l.particles(e.particles());
        l.print();
    }
}

void print(const msgs::LiveSet_& s) {
    Line l{"rt/wake/live_set", s.key(), s.clock_id(), s.tick()};
    l.real("time_s", s.time_s());
    l.real("step_s", s.step_s());
    l.number("encoding", s.encoding());
    l.real("resolution_m", static_cast<double>(s.resolution_m()));
    l.list("run_emitters", s.run_emitters());
    l.list("run_counts", s.run_counts());
    l.list("run_ages", s.run_ages());
    l.particles(s.particles());
    l.print();
}

// Takes and prints what `reader` holds, up to `limit` samples (0: all); how many it printed.
template <class Sample>
std::uint64_t drain(fdds::DataReader* reader, std::uint64_t limit) {
    Sample sample;
    fdds::SampleInfo info;
    std::uint64_t printed = 0;
    while ((limit == 0 || printed < limit) &&
           reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        print(sample);
        ++printed;
    }
    std::fflush(stdout);
    return printed;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"wake's DDS topics read with Fast DDS, one JSON line a sample"};
    std::string uri_text;
    std::uint64_t max_samples = 0;
    double seconds = 0.0;
    app.add_option("uri", uri_text, "dds://DOMAIN[?partition=NAME]")->required();
    app.add_option("--samples", max_samples, "stop after this many samples (0: no limit)");
    app.add_option("--seconds", seconds, "stop after this long (0: no limit)")
        ->check(CLI::NonNegativeNumber);
    CLI11_PARSE(app, argc, argv);
    auto uri = wake::dds::parse_dds_uri(uri_text);
    if (!uri) {
        std::cerr << "wake-dds-dump: " << uri.error().message << '\n';
        return 2;
    }
    auto opened = wake::dds::Participant::open(*uri, "wake-dds-dump");
    if (!opened) {
        std::cerr << "wake-dds-dump: " << opened.error().message << '\n';
        return 1;
    }
    wake::dds::Participant& p = **opened;
    // The QoS DdsFeed's readers ask for (Participant::reader_qos): the same matching.
    const wake::dds::ReaderTuning tuning{};
    fdds::DataReader* readers[3] = {};
    const Channel channels[3] = {Channel::fleet, Channel::births, Channel::live_set};
    fdds::WaitSet waitset;
    for (int k = 0; k < 3; ++k) {
        readers[k] = p.subscriber().create_datareader(&p.topic(channels[k]),
                                                      p.reader_qos(channels[k], tuning));
        if (readers[k] == nullptr) {
            std::cerr << "wake-dds-dump: cannot read " << wake::dds::topic_name(channels[k])
                      << " (Fast DDS logs why on stderr)\n";
            return 1;
        }
        fdds::StatusCondition& condition = readers[k]->get_statuscondition();
        (void)condition.set_enabled_statuses(fdds::StatusMask::data_available());
        (void)waitset.attach_condition(condition);
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::printf("{\"ready\":\"wake-dds-dump\",\"domain\":%u,\"partition\":\"%s\"}\n", uri->domain,
                uri->partition.c_str());
    std::fflush(stdout);

    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(seconds));
    std::uint64_t printed = 0;
    while (stop_requested == 0 && (max_samples == 0 || printed < max_samples)) {
        // A bounded wait, so that a signal is seen within it.
        fdds::ConditionSeq active;
        (void)waitset.wait(active, eprosima::fastrtps::Duration_t{0.1});
        const auto left = [&] { return max_samples == 0 ? 0 : max_samples - printed; };
        printed += drain<msgs::FleetState_>(readers[0], left());
        if (max_samples == 0 || printed < max_samples) {
            printed += drain<msgs::Births_>(readers[1], left());
        }
        if (max_samples == 0 || printed < max_samples) {
            printed += drain<msgs::LiveSet_>(readers[2], left());
        }
        if (seconds > 0.0 && std::chrono::steady_clock::now() >= deadline) break;
    }
    for (fdds::DataReader* r : readers) (void)p.subscriber().delete_datareader(r);
    return 0;
}
