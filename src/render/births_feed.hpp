// The births stream → what a renderer keeps: the fleet of the last FleetState and, for the GPU,
// every particle once, as the launch state it was born with.
//
// A births-mode client gets each particle once (proto/wake/v1/stream.proto, BirthsFrame) and
// places it itself at any time from then on, so the viewer never holds or walks the live set on
// the CPU: each tick's births are appended to `pending()`, which the renderer uploads in one
// buffer update, and the vertex shader evaluates them. What the CPU keeps per particle is
// nothing; per vessel, a slot and a generation. A particle carries its vessel's slot and the
// generation it was born in: when a vessel's particles are replaced (a live set for it, a
// live-set snapshot of the whole fleet) or it leaves the FleetState, its generation moves on and
// the GPU stops drawing the older ones at once, long before their death ticks. Which frames
// apply, and when everything starts afresh, is decided by the client library's
// client::BirthsSync, as for client::LiveSet: the feed is only its keeper.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "stream/client/births.hpp"
#include "stream/client/births_sync.hpp"

namespace wake::v1 {
class BirthsFrame;
class FleetState;
}  // namespace wake::v1

namespace wake::render {

/// One particle as the GPU holds it: its launch state, life and vessel; 44 bytes, the vertex
/// layout of the particle buffers (particle_buffer.hpp). Ticks are the stream's, modulo 2^32
/// (the shaders subtract them as unsigned: right for any life under 2^31 ticks).
struct GpuParticle {
    float x0, y0, z0;
    float vx, vy, vz;
    float az;
    std::uint32_t birth_tick;
    std::uint32_t death_tick;
    std::uint32_t vessel;   ///< slot << 16 | generation (BirthsFeed)
    std::uint32_t emitter;  ///< client::Emitter
};
static_assert(sizeof(GpuParticle) == 44);

[[nodiscard]] constexpr std::uint32_t vessel_tag(std::uint32_t slot, std::uint32_t generation) {
    return slot << 16U | (generation & 0xFFFFU);
}

/// A vessel as the last FleetState gave it, with its slot.
struct ViewVessel {
    std::string key;
    std::uint32_t mmsi = 0;
    std::string name;
    bool has_position = false;
    double east_m = 0.0;
    double north_m = 0.0;
    bool has_heading = false;
    double heading_deg = 0.0;  ///< true, clockwise from north
    bool has_speed = false;
    double speed_kn = 0.0;
    double length_m = 0.0;
    double beam_m = 0.0;
    bool stale = false;
    bool emitting = false;
    std::uint32_t slot = 0;
    /// What name or MMSI shows it as: the name, else the MMSI, else the key.
    [[nodiscard]] std::string label() const;
};

class BirthsFeed : private client::BirthsKeeper {
public:
    /// Vessel slots (16 bits in GpuParticle::vessel): more vessels than this in a FleetState
    /// are listed, without particles.
    static constexpr std::size_t max_slots = 65535;

    /// What take(BirthsFrame) did; resynced: everything drawn before is gone.
    using Outcome = client::BirthsSync::Outcome;

    struct Stats {
        std::uint64_t births = 0;  ///< particles appended, live sets' included
        std::array<std::uint64_t, client::emitter_count> births_by_emitter{};
        std::uint64_t resyncs = 0;
        std::uint64_t vessel_sets = 0;  ///< single vessels' live sets taken outside snapshots
        std::uint64_t out_of_step = 0;
        std::uint64_t bad_messages = 0;
        std::uint64_t vessels_without_slot = 0;  ///< beyond max_slots, drawn without particles
    };

    BirthsFeed();

    /// A FleetState: the fleet is now its vessels, in its order; vessels gone from it lose
    /// their particles (their generation moves on and their slot is free again).
    void take(const v1::FleetState& fleet);
    /// A BirthsFrame; the first error of a bad vessel is in last_error().
    Outcome take(const v1::BirthsFrame& births);

    [[nodiscard]] const std::vector<ViewVessel>& vessels() const noexcept { return vessels_; }
    [[nodiscard]] const ViewVessel* find(std::string_view key) const noexcept;
    /// Particles appended since the caller last emptied it, in arrival order.
    [[nodiscard]] std::vector<GpuParticle>& pending() noexcept { return pending_; }
    /// Each slot's current generation (the low 16 bits a particle's tag must carry to be
    /// drawn), and whether any changed since the last clear_generations_changed().
    [[nodiscard]] std::span<const std::uint32_t> generations() const noexcept {
        return generations_;
    }
    [[nodiscard]] bool generations_changed() const noexcept { return generations_changed_; }
    void clear_generations_changed() noexcept { generations_changed_ = false; }

    [[nodiscard]] bool in_step() const noexcept { return sync_.in_step(); }
    /// The tick of the last births applied (or FleetState taken), its time and the step.
    [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
    [[nodiscard]] double time_s() const noexcept { return time_s_; }
    [[nodiscard]] double step_s() const noexcept { return step_s_; }
    /// Particles alive at tick(), per emitter, as counted from their death ticks: exact but for
    /// particles of a vessel whose particles were replaced, which count until their death.
    [[nodiscard]] std::array<std::uint64_t, client::emitter_count> live() const noexcept {
        return live_;
    }
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
    [[nodiscard]] client::BirthsError last_error() const noexcept { return sync_.last_error(); }
    /// Forgets everything (a new connection): every slot's generation moves on, and births
    /// wait for the new connection's first live set.
    void reset();

private:
    /// Everything drawn before goes: every slot's generation moves on.
    void forget_all() override;
    /// Takes the deaths due by `tick` off live().
    void advance_to(std::uint64_t tick) override;
    void take_vessel(const VesselBirths& births) override;
    /// The vessel's slot, taking a free one for a new key; max_slots when none is left.
    std::uint32_t slot_for(const std::string& key);
    void invalidate(std::uint32_t slot);
    void forget_live();
    void append(std::uint32_t slot, const client::Particle& p, client::Emitter e);

    client::BirthsSync sync_;

    std::vector<ViewVessel> vessels_;
    std::unordered_map<std::string, std::size_t> index_;    // key → vessels_
    std::unordered_map<std::string, std::uint32_t> slots_;  // key → slot
    std::vector<std::uint32_t> free_slots_;
    std::vector<std::uint32_t> generations_;
    bool generations_changed_ = true;
    std::vector<GpuParticle> pending_;
    // Deaths per tick modulo the wheel, per emitter, for live(); lives past it count as its
    // length (the server's are at most 20 s, 1,200 ticks).
    static constexpr std::size_t wheel_ticks = 8192;
    std::vector<std::array<std::uint32_t, client::emitter_count>> wheel_;
    std::array<std::uint64_t, client::emitter_count> live_{};
    // The drawing clock: FleetStates move it on as well as births.
    std::uint64_t tick_ = 0;
    bool have_tick_ = false;
    double time_s_ = 0.0;
    double step_s_ = 1.0 / 60.0;
    Stats stats_;
};

}  // namespace wake::render
