// Stream bytes per particle, per frame, for each encoding, on a real fleet (docs/performance.md,
// "Daemon, decoders and stream").
//
// The model runs as the daemon runs it (wake::model::Fleet, 60 Hz), a snapshot is filled from it
// (stream::fill_snapshot) and encoded with stream::encode_particle_frame, exactly what the
// server sends, and the serialized size of the delimited ServerMessage is divided by the
// particles it carries. Averaged over one second of ticks once every store is in its steady
// state. The bytes are split into positions, runs and the rest (keys, origins, tick, framing),
// so it shows where the bytes go.
//
// One what-if figure is computed from the same snapshot for INT16_DELTA, without changing the
// encoder: runs as packed varints (count, and age in ticks instead of a float). It only sizes
// the data; no such encoding exists on the wire.
//
// Run: build/release/tests/bench/wake-bench-stream-size
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "model/fleet.hpp"
#include "model/geo_frame.hpp"
#include "model/vessel.hpp"
#include "model/vessel_class.hpp"
#include "stream/encoder.hpp"
#include "stream/snapshot.hpp"
#include "wake/v1/stream.pb.h"

namespace {

namespace model = wake::model;
namespace stream = wake::stream;

struct Ship {
    const char* key;
    const char* class_name;
    double speed_kn;
    double heading_deg;
    double east_m;
    double north_m;
};

std::size_t varint_size(std::uint64_t v) {
    std::size_t n = 1;
    while (v >= 0x80U) {
        v >>= 7U;
        ++n;
    }
    return n;
}

/// Bytes of one encoded frame, split by what they carry.
struct Sizes {
    double total = 0.0;      ///< delimited ServerMessage{particles}: what goes on the socket
    double positions = 0.0;  ///< the positions fields' contents
    double runs = 0.0;       ///< the Run submessages with their tags and lengths
    double fleet = 0.0;      ///< the FleetState of the same tick, delimited
    double particles = 0.0;
    double run_count = 0.0;
    double packed_runs = 0.0;  ///< what-if: count and age in ticks as packed varints
};

void add_frame(const stream::Snapshot& snap, stream::ParticleEncoding enc, double dt_s,
               Sizes& sum) {
    wake::v1::ServerMessage message;
    stream::encode_particle_frame(snap, stream::VesselFilter{}, enc, *message.mutable_particles());
    const std::size_t body = message.ByteSizeLong();
    sum.total += static_cast<double>(body + varint_size(body));
    wake::v1::ServerMessage fleet;
    stream::encode_fleet_state(snap, stream::VesselFilter{}, *fleet.mutable_fleet());
    const std::size_t fleet_body = fleet.ByteSizeLong();
    sum.fleet += static_cast<double>(fleet_body + varint_size(fleet_body));
    for (const auto& v : message.particles().vessels()) {
        sum.positions += static_cast<double>(v.positions().size());
        sum.run_count += v.runs_size();
        std::size_t particles = 0;
        for (const auto& r : v.runs()) {
            const std::size_t n = r.ByteSizeLong();
            sum.runs += static_cast<double>(1 + varint_size(n) + n);
            sum.packed_runs += static_cast<double>(
                varint_size(r.count()) +
                varint_size(static_cast<std::uint64_t>(std::lround(r.age_s() / dt_s))));
            particles += r.count();
        }
        sum.particles += static_cast<double>(particles);
    }
}

void run_scenario(const char* title, const std::vector<Ship>& ships) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 3};
    const model::GeoFrame frame{51.95, 4.05};
    for (const Ship& s : ships) {
        model::WakeVessel& v = fleet.vessel(s.key, s.class_name);
        model::VesselObservation obs;
        obs.east_m = s.east_m;
        obs.north_m = s.north_m;
        obs.heading_rad = s.heading_deg * model::deg_to_rad;
        obs.speed_mps = s.speed_kn * model::knot_mps;
        obs.rate_of_turn_radps = 0.0;
        v.vessel().observe(obs);
    }
    const double dt_s = fleet.clock().dt_s();
    const auto keep_alive = [&] {
        for (const Ship& s : ships) {
            model::VesselObservation now;
            now.time_s = fleet.time_s();
            fleet.observe(s.key, now);
        }
    };
    for (int i = 0; i < 600; ++i) {  // 10 s: every store in its steady state
        keep_alive();
        fleet.tick();
    }
    const stream::ParticleEncoding encodings[] = {
        {stream::Encoding::float32, stream::default_resolution_m},
        {stream::Encoding::int16, stream::default_resolution_m},
        {stream::Encoding::int16_delta, stream::default_resolution_m},
    };
    constexpr std::size_t kinds = std::size(encodings);
    Sizes sizes[kinds];
    constexpr int frames = 60;
    stream::Snapshot snap;
    for (int i = 0; i < frames; ++i) {
        keep_alive();
        fleet.tick();
        stream::fill_snapshot(fleet, &frame, snap);
        for (std::size_t e = 0; e < kinds; ++e) add_frame(snap, encodings[e], dt_s, sizes[e]);
    }

    std::printf("\n%s: %zu vessel(s), %.0f particles per frame (mean of %d frames after 10 s)\n",
                title, ships.size(), sizes[0].particles / frames, frames);
    std::printf("  %-11s %12s %12s %10s %10s %10s %12s\n", "encoding", "bytes/frame", "B/particle",
                "positions", "runs", "other", "+FleetState");
    const char* names[] = {"float32", "int16", "int16-delta"};
    for (std::size_t e = 0; e < kinds; ++e) {
        const Sizes& s = sizes[e];
        const double other = s.total - s.positions - s.runs;
        std::printf("  %-11s %12.0f %12.3f %10.3f %10.3f %10.4f %12.3f\n", names[e],
                    s.total / frames, s.total / s.particles, s.positions / s.particles,
                    s.runs / s.particles, other / s.particles, (s.total + s.fleet) / s.particles);
    }
    const Sizes& i16 = sizes[2];
    std::printf("  runs per frame %.0f, %.1f bytes each; FleetState %.0f bytes per tick\n",
                i16.run_count / frames, i16.runs / i16.run_count, i16.fleet / frames);
    const double other = i16.total - i16.positions - i16.runs;
    std::printf(
        "  what-if, int16-delta with packed runs (varint count + age in ticks): %.3f B/particle\n",
        (i16.positions + i16.packed_runs + other) / i16.particles);
    std::printf("  int16-delta per particle per frame: %.3f bytes (target <= 6): %s\n",
                i16.total / i16.particles, i16.total / i16.particles <= 6.0 ? "met" : "not met");
}

}  // namespace

int main() {
    run_scenario("one container ship, 18 kn", {{"big", "container", 18.0, 30.0, 0.0, 0.0}});
    run_scenario("harbour: container 18 kn, ferry 15 kn, two tugs 8 kn",
                 {{"big", "container", 18.0, 30.0, 0.0, 0.0},
                  {"ferry", "ferry", 15.0, 200.0, 800.0, 400.0},
                  {"tug-1", "tug", 8.0, 90.0, -600.0, -300.0},
                  {"tug-2", "tug", 8.0, 270.0, -900.0, 500.0}});
    return 0;
}
