// Fleet tracking: merges what every source says about every vessel into one model vessel each.
//
// Observations arrive field by field from many sources (a GNSS's RMC, a gyro's HDT, AIS
// position and static reports). Each field of each vessel remembers the priority of the source
// that set it and when: a source of equal or higher priority replaces it at once, a lower one
// only after the field has gone unrefreshed for `field_hold_s`, so a backup sensor takes over
// when the main one falls silent but does not fight it while it talks. Impossible values are
// bad input, rejected whole and counted by reason. Memory is bounded: at most `max_vessels`,
// a newcomer past that evicts the vessel heard from least recently (kept in LRU order, so a
// flood of new MMSIs costs constant time per newcomer), except that a source's own ship and
// the vessels the configuration names are never evicted.
//
// Positions: the tracker keeps every vessel's geodetic fix as reported, and gives the model
// its place in the world frame (the tangent plane at the origin). The plane's north is true
// north only on the origin's meridian, so headings are turned by the meridian convergence at
// the fix on the way in and back on the way out (geodetic()), and lat/lon are never read back
// from the plane: what a client is told is the fix itself, moved by the model's dead reckoning
// since it. Beyond `world_radius_m` from the origin a vessel is tracked and streamed but makes
// no wake: float32 particles there lose their precision and the plane its shape.
#pragma once

#include <array>
#include <cstdint>
#include <list>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "codec/observation.hpp"
#include "model/fleet.hpp"
#include "model/geo_frame.hpp"

namespace wake::track {

enum class RejectReason : std::uint8_t {
    non_finite,            ///< NaN or infinity in any field
    speed_out_of_range,    ///< SOG or STW < 0 or > 80 kn
    heading_out_of_range,  ///< heading or COG outside [0, 360)
    position_off_globe,    ///< |lat| > 90 or |lon| > 180
    rot_out_of_range,      ///< |rate of turn| > 720°/min (AIS tops out near 709)
    size_out_of_range,     ///< a dimension < 0 or > 1000 m
    no_identity,           ///< an AIS report with MMSI 0
    fleet_full,            ///< a newcomer while every tracked vessel is one never evicted
};
inline constexpr std::size_t reject_reason_count = 8;
[[nodiscard]] const char* reject_reason_name(RejectReason r) noexcept;

/// Where an observation came from, as far as the tracker cares.
struct SourceInfo {
    std::string name;             ///< the source's bound URI, for the vessel's source list
    int priority = 0;             ///< higher wins
    std::string own_key = "own";  ///< key of the ship this source's own-ship sentences describe
    std::string own_class{};      ///< vessel class of that ship; empty: the default class
};

/// A vessel the configuration knows by key, MMSI or name (the first of them given decides):
/// its size and class. Such a vessel is never evicted.
struct KnownVessel {
    std::string key;         ///< "own", "own/GP0001" (a source's own ship), "244123000", …
    std::uint32_t mmsi = 0;  ///< 0 and no key: match by name
    std::string name;
    double length_m = 0.0;  ///< 0: unknown
    double beam_m = 0.0;
    std::string vessel_class;  ///< empty: by AIS ship type, else "default"
};

struct TrackerConfig {
    /// Twice the fleet the end-to-end benchmark holds (1,000 moving vessels, 124 MiB), so that a
    /// busy port's AIS picture fits with room; the particle budget bounds what they cost.
    std::size_t max_vessels = 2048;
    double field_hold_s = 5.0;
    /// Vessels farther from the origin are tracked and streamed but emit nothing.
    double world_radius_m = 100'000.0;
    std::vector<KnownVessel> known;
};

/// Where a vessel is, as a client is told: WGS84 and true heading.
struct GeoPose {
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double heading_true_deg = 0.0;  ///< [0, 360)
};

/// What the tracker knows beside the model vessel: identity, static data, provenance.
struct TrackedVessel {
    std::string key;
    std::uint32_t mmsi = 0;
    std::string name;
    std::string callsign;
    std::uint32_t ship_type = 0;
    double lat_deg = 0.0;  ///< the last fix as reported (the antenna's place, for AIS)
    double lon_deg = 0.0;
    bool has_position = false;
    double last_update_s = 0.0;
    std::vector<std::string> sources;  ///< at most max_sources_per_vessel, first come
    /// Changes whenever name or sources do, to a value no other vessel's ever had (the
    /// tracker's count of such changes, from 1): a copy made at one revision is still current.
    std::uint64_t labels_revision = 0;
    /// Never evicted: a source's own ship, or a vessel the configuration names.
    bool pinned = false;
    std::string source_class;  ///< an own ship's class, from its source
    /// The fix in the world frame (where the model's pose was put, before the antenna
    /// offsets), and the meridian convergence there (GeoFrame::convergence_rad).
    double fix_east_m = 0.0;
    double fix_north_m = 0.0;
    double convergence_rad = 0.0;
    bool beyond_radius = false;

    // Per-field merge state: who set it (priority) and when.
    struct Field {
        int priority = 0;
        double time_s = -1e300;
        bool set = false;
    };
    Field position, heading, speed, stw, rot, size;
    bool heading_is_true = false;  ///< false while heading only comes from COG
    // GNSS antenna offsets from AIS static data (forward and to starboard of the hull centre).
    double antenna_forward_m = 0.0;
    double antenna_starboard_m = 0.0;
    /// The model's position is the fix itself, the antenna's place: no heading or course was
    /// known to turn the offsets above into east and north (an AIS report with both "not
    /// available"). The hull centre is placed from it as soon as either is heard.
    bool position_is_antenna = false;
    double length_m = 0.0;
    double beam_m = 0.0;
};

inline constexpr std::size_t max_sources_per_vessel = 8;

class Tracker {
public:
    /// `origin` of the world frame; absent: the first position heard becomes it.
    Tracker(model::Fleet& fleet, std::optional<model::Geodetic> origin, TrackerConfig config);

    /// Merges one observation; returns the reason if it was rejected (nothing of it is used).
    std::optional<RejectReason> ingest(const codec::Observation& obs, const SourceInfo& source,
                                       double now_s);

    /// Forgets vessels the model has dropped (call after each model tick).
    void prune();
    /// WGS84 position and true heading of `t` with the model pose `pose`: its fix, moved by
    /// however far the pose is from where the fix put it (antenna offsets, dead reckoning).
    /// Exactly the fix when the pose has not moved from it. Only for vessels with a position.
    [[nodiscard]] GeoPose geodetic(const TrackedVessel& t, const model::Pose& pose) const;
    /// True heading of a model heading (the world frame's) for `t`, degrees in [0, 360).
    [[nodiscard]] static double true_heading_deg(const TrackedVessel& t, double frame_heading_rad);
    /// New configuration (SIGHUP): the known-vessel table and limits; vessels are kept.
    void reconfigure(TrackerConfig config);

    [[nodiscard]] const TrackedVessel* find(std::string_view key) const;
    [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
    /// Fields cleared as impossible while the rest of their observation was merged, by
    /// codec::DroppedField (always out of range).
    [[nodiscard]] const std::array<std::uint64_t, codec::dropped_field_count>& field_drops()
        const noexcept {
        return field_drops_;
    }
    [[nodiscard]] const std::array<std::uint64_t, reject_reason_count>& rejects() const noexcept {
        return rejects_;
    }
    [[nodiscard]] std::uint64_t evictions() const noexcept { return evictions_; }
    /// Vessels dropped because their sender said they left (Observation::removed).
    [[nodiscard]] std::uint64_t removals() const noexcept { return removals_; }
    [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }
    /// Vessels now farther from the origin than world_radius_m.
    [[nodiscard]] std::size_t beyond_radius() const noexcept;
    /// The world frame; null until an origin is known.
    [[nodiscard]] const model::GeoFrame* frame() const noexcept {
        return frame_ ? &*frame_ : nullptr;
    }

    /// The key an observation is about.
    [[nodiscard]] static std::string key_of(const codec::Observation& obs,
                                            const SourceInfo& source);

private:
    /// ingest() for an observation with nothing impossible left in it.
    std::optional<RejectReason> ingest_valid(const codec::Observation& obs,
                                             const SourceInfo& source, double now_s);
    struct Entry;
    using Map = std::unordered_map<std::string, Entry>;

    /// The vessel with `key`, admitted if new (nullptr: no room, every vessel pinned).
    TrackedVessel* admit(const std::string& key, double now_s);
    void touch(Map::iterator it);
    /// Drops an entry and its place in the LRU order; the one after it.
    Map::iterator forget(Map::iterator it);
    void apply_static(TrackedVessel& t, const codec::Observation& obs, int priority, double now_s);
    void apply_class(TrackedVessel& t);
    [[nodiscard]] const KnownVessel* known_for(const TrackedVessel& t) const;
    void pin(Map::iterator it);

    model::Fleet& fleet_;
    std::optional<model::GeoFrame> frame_;
    TrackerConfig config_;
    // Unpinned vessels in order of their last update, least recent first: the eviction order.
    std::list<std::string> lru_;
    struct Entry {
        TrackedVessel vessel;
        std::list<std::string>::iterator lru;  // lru_.end() when pinned
    };
    Map entries_;
    std::uint64_t labels_revisions_ = 0;  ///< TrackedVessel::labels_revision's count
    std::array<std::uint64_t, reject_reason_count> rejects_{};
    std::array<std::uint64_t, codec::dropped_field_count> field_drops_{};
    std::uint64_t evictions_ = 0;
    std::uint64_t removals_ = 0;
    std::uint64_t accepted_ = 0;
};

/// The vessel class an AIS ship type suggests (ITU-R M.1371-5 Table 53): tugs and towing (31,
/// 32, 52) → "tug", passenger (60-69) → "ferry", cargo and tankers (70-89) → "container",
/// anything else empty (the default class).
[[nodiscard]] std::string_view class_for_ship_type(std::uint32_t ship_type) noexcept;

}  // namespace wake::track
