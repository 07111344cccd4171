// What the stream sends about one tick, in plain C++: the input of the encoder, filled by the
// daemon from the model every tick.
//
// The model keeps particles in three rings per vessel, with holes; the wire wants them
// contiguous and grouped into runs (one emitter, one birth tick), so the gathering happens
// once per tick here, not once per client. Buffers are reused: after the first few ticks a
// refill allocates nothing unless the fleet or its particle counts grow. This file is the one
// place where stream depends on wake::model.
//
// Births mode sends launch states instead of positions: each tick's births, and a vessel's
// whole live set where a client starts or the vessel's particles changed otherwise than by
// births and deaths. Whether they did is decided here, from one tick to the next (continuity),
// since only the model knows.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "model/emitters.hpp"
#include "model/particle_store.hpp"
#include "stream/encoding.hpp"

namespace wake::model {
class Fleet;
class Parallel;
class GeoFrame;
class WakeVessel;
}  // namespace wake::model

namespace wake::stream {

/// Consecutive particles of one emitter born at the same tick.
struct ParticleRun {
    model::Emitter emitter = model::Emitter::ship_wave;
    std::uint32_t count = 0;
    float age_s = 0.0F;  ///< (tick − birth tick) × step
};

/// Launch states, as the births stream sends them: emitter 0's particles, then 1's, then 2's,
/// each oldest first (the stores' order).
struct LaunchSet {
    std::vector<model::Particle> particles;
    std::array<std::uint32_t, model::emitter_count> counts{};  ///< particles per emitter

    void clear() noexcept {
        particles.clear();
        counts = {};
    }
};

/// Births continuity: what a vessel's stores looked like when last filled with births.
struct BirthsContinuity {
    std::uint32_t tick = 0;
    std::uint32_t hull_revision = 0;
    std::uint64_t spawned = 0;  ///< births its stores ever accepted
};

/// One vessel as FleetState.Vessel describes it, plus its particles.
struct SnapshotVessel {
    std::string key;
    std::uint32_t mmsi = 0;  ///< 0: unknown
    std::string name;
    // Presence, as FleetState carries it: what is not known is not sent.
    bool has_position = false;  ///< lat/lon and east/north
    bool has_heading = false;
    bool has_speed = false;
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double east_m = 0.0;
    double north_m = 0.0;
    double heading_deg = 0.0;  ///< true, clockwise from north, [0, 360)
    double speed_kn = 0.0;     ///< through the water
    double length_m = 0.0;
    double beam_m = 0.0;
    double age_s = 0.0;  ///< since the last observation
    bool stale = false;
    bool emitting = false;  ///< making a wake this tick
    /// The position is the antenna's: offsets known, no heading or course to apply them with.
    bool position_is_antenna = false;
    std::vector<std::string> sources;
    /// The annotator's own (VesselAnnotator): which of its copies name and sources hold, so
    /// that it writes them only when they changed. A fill without an annotator sets it to 0.
    std::uint64_t labels_revision = 0;

    /// World ENU metres, 3 floats per particle, in run order.
    std::vector<float> xyz;
    /// Runs in the order of `xyz`; their counts sum to particle_count().
    std::vector<ParticleRun> runs;

    [[nodiscard]] std::size_t particle_count() const noexcept { return xyz.size() / 3; }

    // Births mode (Snapshot::has_births).
    /// Particles born at this tick.
    LaunchSet births;
    /// Every particle alive at this tick; filled where has_live.
    LaunchSet live;
    bool has_live = false;
    /// This tick's births build on the live set of the tick before, as filled then: no
    /// particle left the vessel but at its death tick. False for a vessel the previous fill did
    /// not have, one whose stores were refitted (its size or class changed, and particles that
    /// no longer fit were dropped) and one removed and created again under its key; its live
    /// set is then filled and sent whole.
    bool births_continue = false;
    /// Per Snapshot::births_part_encodings: this vessel's entry of the tick's BirthsFrame
    /// (not a live-set snapshot) in that layout, serialized; empty when it has nothing to send.
    /// Only the first births_part_encodings.size() are this tick's: a fill without births
    /// leaves what an earlier one wrote (its memory is reused).
    std::vector<std::string> births_parts;
    /// Per Snapshot::births_part_encodings, where has_live and the fill was asked for live
    /// parts (SnapshotContent::live_parts): the live set as a VesselBirths of its own
    /// (live_set set), serialized; empty otherwise (for this tick: the memory is reused).
    std::vector<std::string> live_parts;
    /// Where Snapshot::has_fleet_parts: this vessel's entry of the tick's FleetState,
    /// serialized (encode_fleet_part).
    std::string fleet_part;

    /// fill_wakes's own: the vessel this slot held at the last fill with births, and its
    /// stores then (fill_fleet leaves both as they are, so a fleet whose vessels did not change
    /// finds each vessel's in its own slot).
    std::string births_key;
    BirthsContinuity births_seen;
};

/// What a fill gathers: positions for full frames, launch states for births.
struct SnapshotContent {
    bool positions = true;   ///< SnapshotVessel::xyz and runs
    bool births = false;     ///< births and births_continue (and live where not continuing)
    bool live_sets = false;  ///< every vessel's live set
    /// Births layouts (births_encoding()) whose per-vessel parts the fill encodes with the
    /// births, on the fill's threads, so that the BirthsFrame is only put together after.
    std::vector<ParticleEncoding> births_encodings;
    /// With births, also the live set of each vessel whose turn it is: every `live_set_every`
    /// ticks per vessel, the vessels spread over those ticks by key (live_set_turn), so that
    /// refreshing every live set costs each tick the same share. 0: none.
    std::uint32_t live_set_every = 0;
    /// Every live set filled (has_live) is also encoded whole in each of births_encodings, on
    /// the fill's threads, into SnapshotVessel::live_parts.
    bool live_parts = false;
};

/// Whether `key`'s live set is due at `tick` when each is refreshed every `every` ticks: at one
/// tick in `every`, the same for a key from tick to tick and from run to run (FNV-1a of the
/// key), so that the keys' turns spread evenly over the period.
[[nodiscard]] bool live_set_turn(std::string_view key, std::uint64_t tick,
                                 std::uint32_t every) noexcept;

/// One tick of the whole fleet. Vessel slots are kept between ticks so that their buffers are
/// reused; only vessels()[0, size) are current.
class Snapshot {
public:
    double time_s = 0.0;  ///< simulation time
    std::uint64_t tick = 0;
    double origin_lat_deg = 0.0;
    double origin_lon_deg = 0.0;
    double step_s = 0.0;  ///< the simulation step (births frames carry it)
    /// Births mode: the vessels' births, births_continue and (where not continuing) live sets
    /// are filled; with has_live_sets, every vessel's live set.
    bool has_births = false;
    bool has_live_sets = false;
    /// Every vessel's fleet_part is encoded (fill_fleet with fleet_parts).
    bool has_fleet_parts = false;
    /// The layouts SnapshotVessel::births_parts hold, as the fill was asked.
    std::vector<ParticleEncoding> births_part_encodings;

    /// Forgets the vessels (keeps their buffers).
    void clear() noexcept { size_ = 0; }
    /// A vessel slot to fill, holding whatever an earlier tick left in it: set every field.
    /// May move the other slots (references to them do not survive the call).
    SnapshotVessel& add_vessel();
    [[nodiscard]] std::span<SnapshotVessel> vessels() noexcept { return {slots_.data(), size_}; }
    [[nodiscard]] std::span<const SnapshotVessel> vessels() const noexcept {
        return {slots_.data(), size_};
    }
    /// Every slot, those past vessels() included (what earlier ticks left in them).
    [[nodiscard]] std::span<SnapshotVessel> all_slots() noexcept { return slots_; }
    [[nodiscard]] std::size_t particle_count() const noexcept;

    /// The last fill with births (fill_wakes keeps it): its fleet's roster revision and how
    /// many slots it filled (SnapshotVessel::births_key and births_seen); no slots: none.
    struct BirthsFill {
        std::uint64_t roster_revision = 0;
        std::size_t slots = 0;
    };
    [[nodiscard]] BirthsFill& births_fill() noexcept { return births_fill_; }
    /// fill_wakes's look-ups by key when the vessels changed, kept for their capacity.
    [[nodiscard]] std::unordered_map<std::string, BirthsContinuity>& continuity_by_key() noexcept {
        return continuity_by_key_;
    }
    [[nodiscard]] std::vector<const BirthsContinuity*>& continuity_scratch() noexcept {
        return continuity_scratch_;
    }

private:
    std::vector<SnapshotVessel> slots_;
    std::size_t size_ = 0;
    BirthsFill births_fill_;
    std::unordered_map<std::string, BirthsContinuity> continuity_by_key_;
    std::vector<const BirthsContinuity*> continuity_scratch_;
};

/// Replaces `out`'s particles and runs with the live particles of `v` at `tick`: the three
/// stores in emitter order, each oldest first, a new run wherever the birth tick changes.
void fill_particles(const model::WakeVessel& v, std::uint32_t tick, double dt_s,
                    SnapshotVessel& out);
/// The same from views noted at `tick` (ParticleStore::view) in a held `pool`, at any later
/// tick: the particles alive at `tick`, evaluated at it.
void fill_particles(const model::ParticlePool& pool,
                    const std::array<model::ParticleStore::View, model::emitter_count>& views,
                    std::uint32_t tick, double dt_s, SnapshotVessel& out);

/// Sets key, position (ENU and, with a `frame`, WGS84), heading, speed and their presence,
/// size, age, staleness and emission of `out` from the model at `time_s`. Leaves mmsi, name
/// and sources, which the model does not know, to the caller; without a frame also lat/lon.
///
/// The model lives in the tangent plane at the frame's origin and keeps no height, so the
/// frame's WGS84 is exact only near the origin (about d³/2R² off at distance d) and its
/// headings are the plane's, not true north's, away from the origin's meridian: a caller that
/// tracks geodetic positions itself (the daemon) passes no frame and sets lat/lon and the true
/// heading from what it tracked.
void fill_kinematics(const model::WakeVessel& v, const model::GeoFrame* frame, double time_s,
                     SnapshotVessel& out);

/// Replaces `out` with the launch states of `v`'s particles born at `tick` (births) or alive
/// at it (live).
void fill_births(const model::WakeVessel& v, std::uint32_t tick, LaunchSet& out);
void fill_live(const model::WakeVessel& v, std::uint32_t tick, LaunchSet& out);

/// The first half of a tick's fill, once the fleet has advanced (model::Fleet::advance):
/// time, tick, origin and every vessel's kinematics, in the fleet's order, with no particles.
/// Without an annotator, mmsi, name and sources are emptied. What a FleetState needs, before
/// the tick's particles are born. On `parallel`'s threads if given.
/// What a caller adds to vessel i's slot (mmsi, name, sources, its own positions) once the
/// fill has set it, on the fill's thread for that vessel. Name and sources hold the slot's
/// last values until then, with its labels_revision: the annotator sets them, emptying what it
/// does not know, where they are not already what it would write.
using VesselAnnotator = std::function<void(std::size_t, SnapshotVessel&)>;
/// With `fleet_parts`, each vessel's FleetState entry is serialized too, on the same threads
/// (after `annotate`), so that a FleetState of a thousand vessels is only put together after.
void fill_fleet(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                model::Parallel* parallel = nullptr, const VesselAnnotator& annotate = {},
                bool fleet_parts = false);
/// fill_fleet in steps, for a caller that fills each vessel in a pass of its own over the
/// fleet (the daemon: right after its pose moves on, model::Fleet::move_poses): the header and
/// a slot per vessel, then vessel i's slot, on any thread, once each.
void begin_fleet_fill(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                      bool fleet_parts);
void fill_fleet_vessel(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                       std::size_t i, const VesselAnnotator& annotate = {});

/// The second half, once the fleet has emitted (model::Fleet::emit) and with the same vessels:
/// what `content` asks for, per vessel, on `parallel`'s threads if given (the same result). With
/// births, each vessel's continuity is judged against the previous fill with births, which must
/// have been of the tick before for any vessel to continue.
void fill_wakes(const model::Fleet& fleet, Snapshot& out, SnapshotContent content,
                model::Parallel* parallel = nullptr);

/// fill_wakes in steps, for a caller that fills each vessel in a pass of its own (the daemon:
/// right after the vessel emits, model::Fleet::emit): made before the pass (it looks up what
/// each vessel's births build on), vessel(i) once for each vessel on any thread once vessel i
/// has emitted, finish() after the pass. The fleet's vessels stay the same throughout.
class WakesFill {
public:
    WakesFill(const model::Fleet& fleet, Snapshot& out, SnapshotContent content);
    void vessel(std::size_t i) const;
    void finish();

private:
    const model::Fleet& fleet_;
    Snapshot& out_;
    SnapshotContent content_;
    std::uint32_t tick_;
    double dt_s_;
    std::size_t n_;
    bool by_slot_ = false;
};

/// The whole fleet at its current tick: fill_fleet, then fill_wakes.
void fill_snapshot(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                   SnapshotContent content = {});

}  // namespace wake::stream
