// Snapshot encoding, the INT16 quantizer and the per-tick frame cache; see encoder.hpp.
#include "stream/encoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/varint.hpp"
#include "stream/births_encoder.hpp"
#include "stream/client/varint.hpp"
#include "stream/round.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {

namespace {

static_assert(static_cast<int>(model::Emitter::ship_wave) == v1::EMITTER_SHIP_WAVE &&
                  static_cast<int>(model::Emitter::bow) == v1::EMITTER_BOW &&
                  static_cast<int>(model::Emitter::stern) == v1::EMITTER_STERN,
              "model and wire emitter numbers are cast into each other");

constexpr std::size_t float32_bytes_per_particle = 12;
// An int16 delta spans at most ±65,534 units: zigzagged, at most 17 bits, 3 varint bytes.
constexpr std::size_t max_delta_bytes = 3;

// Both take n == 0 with null pointers (an empty std::string's or std::vector's data() may be
// null); memcpy's pointers must be valid even for 0 bytes (C17 7.24.1p2), so that case returns
// before it. Found by fuzzing: a FLOAT32 vessel with no particles.
void put_floats_le(char* out, const float* in, std::size_t n) noexcept {
    if (n == 0) return;
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(out, in, n * sizeof(float));
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            const auto u = std::bit_cast<std::uint32_t>(in[i]);
            for (unsigned b = 0; b < 4; ++b) out[i * 4 + b] = static_cast<char>(u >> (8U * b));
        }
    }
}

constexpr std::size_t int16_bytes_per_particle = 6;

/// Both int16 encodings: the same box, origin and quanta; `delta` picks INT16_DELTA's varint
/// differences over INT16's fixed little-endian triplets.
void encode_int16(const SnapshotVessel& v, float requested_m, bool delta,
                  v1::ParticleFrame_VesselParticles& out) {
    const std::size_t n = v.particle_count();
    const float* xyz = v.xyz.data();
    double lo[3] = {0.0, 0.0, 0.0};
    double hi[3] = {0.0, 0.0, 0.0};
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = xyz + i * 3;
        // The model never makes a non-finite position; one would only spoil the box.
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
        for (int a = 0; a < 3; ++a) {
            const auto c = static_cast<double>(p[a]);
            lo[a] = any ? std::min(lo[a], c) : c;
            hi[a] = any ? std::max(hi[a], c) : c;
        }
        any = true;
    }
    double origin[3];
    double half_m = 0.0;
    for (int a = 0; a < 3; ++a) {
        origin[a] = 0.5 * (lo[a] + hi[a]);
        half_m = std::max(half_m, 0.5 * (hi[a] - lo[a]));
    }
    // The quantum goes on the wire as a float, so the fit is checked with the float value.
    float res_m = requested_m;
    if (static_cast<double>(res_m) * int16_limit < half_m) {
        res_m = static_cast<float>(half_m / int16_limit);
        while (static_cast<double>(res_m) * int16_limit < half_m) {
            res_m = std::nextafter(res_m, std::numeric_limits<float>::infinity());
        }
    }
    const double inv = 1.0 / static_cast<double>(res_m);
    out.set_encoding(delta ? v1::ENCODING_INT16_DELTA : v1::ENCODING_INT16);
    out.set_origin_east_m(origin[0]);
    out.set_origin_north_m(origin[1]);
    out.set_origin_up_m(origin[2]);
    out.set_resolution_m(res_m);
    std::string& bytes = *out.mutable_positions();
    const auto quantum = [&](std::size_t i) {
        const double q = round_to_even((static_cast<double>(xyz[i]) - origin[i % 3]) * inv);
        // The clamp only ever acts on a non-finite input (NaN compares false: 0).
        return static_cast<std::int32_t>(q >= -int16_limit && q <= int16_limit ? q : 0.0);
    };
    if (!delta) {
        bytes.resize(n * int16_bytes_per_particle);
        for (std::size_t i = 0; i < n * 3; ++i) {
            const auto u = static_cast<std::uint16_t>(quantum(i));
            bytes[2 * i] = static_cast<char>(u & 0xFFU);
            bytes[2 * i + 1] = static_cast<char>(u >> 8U);
        }
        return;
    }
    // Worst case 3 varint bytes per value; particles of one run sit close together, so most
    // deltas take one or two (about 4.5 bytes per particle in the harbour scene).
    bytes.resize(n * 3 * max_delta_bytes);
    char* w = bytes.data();
    std::int32_t previous[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n * 3; ++i) {
        const std::int32_t c = quantum(i);
        const std::int32_t d = c - previous[i % 3];
        previous[i % 3] = c;
        // Zigzag, then base-128 varint, as protobuf's sint32.
        w = client::put_varint(w, client::zigzag(d));
    }
    bytes.resize(static_cast<std::size_t>(w - bytes.data()));
}

}  // namespace

float clamp_resolution_m(float requested_m) noexcept {
    if (!(requested_m > 0.0F)) return default_resolution_m;
    // The steps as float literals, so that a client asking for exactly a step gets it back
    // bit for bit.
    constexpr float steps[] = {0.001F, 0.002F, 0.005F, 0.01F, 0.02F, 0.05F, 0.1F, 0.2F, 0.5F, 1.0F};
    static_assert(steps[0] == min_resolution_m && steps[std::size(steps) - 1] == max_resolution_m);
    for (const float step : steps) {
        if (requested_m <= step) return step;
    }
    return max_resolution_m;
}

VesselFilter::VesselFilter(std::vector<std::string> keys) : keys_(std::move(keys)) {
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
}

bool VesselFilter::admits(std::string_view key) const noexcept {
    if (keys_.empty()) return true;
    const auto it =
        std::lower_bound(keys_.begin(), keys_.end(), key,
                         [](const std::string& k, std::string_view x) { return k < x; });
    return it != keys_.end() && *it == key;
}

void encode_fleet_vessel(const SnapshotVessel& v, v1::FleetState_Vessel& w) {
    w.set_key(v.key);
    w.set_mmsi(v.mmsi);
    w.set_name(v.name);
    if (v.has_position) {
        w.set_lat_deg(v.lat_deg);
        w.set_lon_deg(v.lon_deg);
        w.set_east_m(v.east_m);
        w.set_north_m(v.north_m);
    }
    if (v.has_heading) w.set_heading_deg(v.heading_deg);
    if (v.has_speed) w.set_speed_kn(v.speed_kn);
    w.set_length_m(v.length_m);
    w.set_beam_m(v.beam_m);
    w.set_age_s(v.age_s);
    w.set_stale(v.stale);
    w.set_emitting(v.emitting);
    w.set_position_is_antenna(v.position_is_antenna);
    for (const std::string& s : v.sources) w.add_sources(s);
}

void encode_fleet_part(const SnapshotVessel& v, std::string& out) {
    thread_local v1::FleetState scratch;
    scratch.clear_vessels();
    encode_fleet_vessel(v, *scratch.add_vessels());
    out.clear();
    scratch.AppendToString(&out);  // only field 5 is set: the vessel's entry
}

void encode_fleet_state(const Snapshot& snap, const VesselFilter& filter, v1::FleetState& out) {
    out.Clear();
    out.set_time_s(snap.time_s);
    out.set_tick(snap.tick);
    out.set_origin_lat_deg(snap.origin_lat_deg);
    out.set_origin_lon_deg(snap.origin_lon_deg);
    for (const SnapshotVessel& v : snap.vessels()) {
        if (filter.admits(v.key)) encode_fleet_vessel(v, *out.add_vessels());
    }
}

void encode_particles(const SnapshotVessel& v, ParticleEncoding enc,
                      v1::ParticleFrame_VesselParticles& out) {
    out.Clear();
    out.set_key(v.key);
    for (const ParticleRun& r : v.runs) {
        v1::ParticleFrame_Run& w = *out.add_runs();
        w.set_emitter(static_cast<v1::Emitter>(r.emitter));
        w.set_count(r.count);
        w.set_age_s(r.age_s);
    }
    if (enc.encoding != Encoding::float32) {
        encode_int16(v, clamp_resolution_m(enc.resolution_m), enc.encoding == Encoding::int16_delta,
                     out);
        return;
    }
    out.set_encoding(v1::ENCODING_FLOAT32);
    std::string& bytes = *out.mutable_positions();
    bytes.resize(v.particle_count() * float32_bytes_per_particle);
    put_floats_le(bytes.data(), v.xyz.data(), v.particle_count() * 3);
}

void encode_particle_frame(const Snapshot& snap, const VesselFilter& filter, ParticleEncoding enc,
                           v1::ParticleFrame& out) {
    // Clear() keeps the cleared vessel entries, and their position strings' capacity, for the
    // add_vessels() of the next tick.
    out.Clear();
    out.set_tick(snap.tick);
    out.set_time_s(snap.time_s);
    for (const SnapshotVessel& v : snap.vessels()) {
        if (filter.admits(v.key)) encode_particles(v, enc, *out.add_vessels());
    }
}

FrameEncoder::FrameEncoder()
    : fleet_scratch_(std::make_unique<v1::FleetState>()),
      particles_scratch_(std::make_unique<v1::ParticleFrame>()),
      births_scratch_(std::make_unique<v1::BirthsFrame>()) {}

FrameEncoder::~FrameEncoder() = default;

void FrameEncoder::begin_tick(const Snapshot& snap) {
    snap_ = &snap;
    cache_.clear();
}

SharedBytes FrameEncoder::fleet_state(const VesselFilter& filter) {
    return find_or_encode(Kind::fleet, filter, ParticleEncoding{});
}

SharedBytes FrameEncoder::particle_frame(const VesselFilter& filter, ParticleEncoding enc) {
    if (enc.encoding != Encoding::float32) {
        enc.resolution_m = clamp_resolution_m(enc.resolution_m);
    } else {
        enc.resolution_m = 0.0F;  // one FLOAT32 frame whatever resolution was asked for
    }
    return find_or_encode(Kind::particles, filter, enc);
}

ParticleEncoding births_encoding(ParticleEncoding enc) noexcept {
    if (enc.encoding != Encoding::float32) {
        // INT16 and INT16_DELTA ask for the same births: one quantized layout.
        enc.encoding = Encoding::int16;
        enc.resolution_m = clamp_resolution_m(enc.resolution_m);
    } else {
        enc.resolution_m = 0.0F;
    }
    return enc;
}

SharedBytes FrameEncoder::births_frame(const VesselFilter& filter, ParticleEncoding enc,
                                       bool live_set) {
    return find_or_encode(live_set ? Kind::live_set : Kind::births, filter, births_encoding(enc));
}

namespace {

// ServerMessage{fleet = 1} or {particles = 2} around an encoded body, delimited. Written by
// hand rather than through a ServerMessage: clearing a oneof frees its member, and with it
// the particle buffers this encoder reuses from tick to tick.
SharedBytes envelope(int field, const google::protobuf::MessageLite& body) {
    const std::size_t body_size = body.ByteSizeLong();
    std::string head;
    // Tag: field number, wire type 2 (length-delimited).
    common::put_varint(head, (static_cast<std::uint64_t>(field) << 3U) | 2U);
    common::put_varint(head, body_size);
    auto out = std::make_shared<std::string>();
    common::put_varint(*out, head.size() + body_size);
    out->append(head);
    const std::size_t at = out->size();
    out->resize(at + body_size);
    body.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(out->data() + at));
    return out;
}

// from_parts over the snapshot's vessels that `filter` admits, in its order.
template <class Part>
SharedBytes from_vessel_parts(int field, const std::string& head, const Snapshot& snap,
                              const VesselFilter& filter, const Part& part) {
    std::vector<const std::string*> parts;
    parts.reserve(snap.vessels().size());
    for (const SnapshotVessel& v : snap.vessels()) {
        if (filter.admits(v.key)) parts.push_back(&part(v));
    }
    return from_parts(field, head, parts);
}

}  // namespace

SharedBytes from_parts(int field, const std::string& head,
                       const std::vector<const std::string*>& parts) {
    std::size_t body = head.size();
    for (const std::string* p : parts) body += p->size();
    std::string tag;
    // Tag: field number, wire type 2 (length-delimited).
    common::put_varint(tag, (static_cast<std::uint64_t>(field) << 3U) | 2U);
    common::put_varint(tag, body);
    auto out = std::make_shared<std::string>();
    common::put_varint(*out, tag.size() + body);
    out->reserve(out->size() + tag.size() + body);
    out->append(tag);
    out->append(head);
    for (const std::string* p : parts) out->append(*p);
    return out;
}

SharedBytes FrameEncoder::find_or_encode(Kind kind, const VesselFilter& filter,
                                         ParticleEncoding enc) {
    for (const Entry& e : cache_) {
        if (e.kind == kind && e.encoding == enc && e.filter == filter) return e.bytes;
    }
    static const Snapshot empty;
    const Snapshot& snap = snap_ != nullptr ? *snap_ : empty;
    SharedBytes bytes;
    switch (kind) {
        case Kind::fleet:
            if (snap.has_fleet_parts) {
                fleet_scratch_->Clear();
                fleet_scratch_->set_time_s(snap.time_s);
                fleet_scratch_->set_tick(snap.tick);
                fleet_scratch_->set_origin_lat_deg(snap.origin_lat_deg);
                fleet_scratch_->set_origin_lon_deg(snap.origin_lon_deg);
                bytes = from_vessel_parts(
                    v1::ServerMessage::kFleetFieldNumber, fleet_scratch_->SerializeAsString(), snap,
                    filter,
                    [](const SnapshotVessel& v) -> const std::string& { return v.fleet_part; });
                break;
            }
            encode_fleet_state(snap, filter, *fleet_scratch_);
            bytes = envelope(v1::ServerMessage::kFleetFieldNumber, *fleet_scratch_);
            break;
        case Kind::particles:
            encode_particle_frame(snap, filter, enc, *particles_scratch_);
            bytes = envelope(v1::ServerMessage::kParticlesFieldNumber, *particles_scratch_);
            break;
        case Kind::births: {
            // Each vessel's part already encoded by the fill, on the worker threads (where the
            // snapshot has them for this layout): the header and the admitted vessels' parts.
            const auto& encs = snap.births_part_encodings;
            const auto it = std::find(encs.begin(), encs.end(), enc);
            if (it != encs.end()) {
                const auto k = static_cast<std::size_t>(it - encs.begin());
                births_scratch_->Clear();
                births_scratch_->set_tick(snap.tick);
                births_scratch_->set_time_s(snap.time_s);
                births_scratch_->set_step_s(snap.step_s);
                bytes = from_vessel_parts(v1::ServerMessage::kBirthsFieldNumber,
                                          births_scratch_->SerializeAsString(), snap, filter,
                                          [k](const SnapshotVessel& v) -> const std::string& {
                                              return v.births_parts[k];
                                          });
                break;
            }
            encode_births_frame(snap, filter, enc, false, *births_scratch_);
            bytes = envelope(v1::ServerMessage::kBirthsFieldNumber, *births_scratch_);
            break;
        }
        case Kind::live_set:
            encode_births_frame(snap, filter, enc, kind == Kind::live_set, *births_scratch_);
            bytes = envelope(v1::ServerMessage::kBirthsFieldNumber, *births_scratch_);
            break;
    }
    ++encoded_;
    cache_.push_back({kind, filter, enc, bytes});
    return bytes;
}

}  // namespace wake::stream
