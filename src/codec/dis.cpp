// DIS Entity State and Remove Entity PDUs; see dis.hpp. Every field names its byte offset in
// the PDU as IEEE 1278.1-1995 §5.3.3.1 / IEEE 1278.1-2012 §7.2.2 (Entity State) and §5.3.6.2 /
// §7.5.3 (Remove Entity) lay it out; the two versions differ only in header byte 10.
#include "codec/dis.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <numbers>

#include "codec/dis_geo.hpp"

namespace wake::codec::dis {
namespace {

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double mps_per_kn = 1852.0 / 3600.0;  // 1 international nautical mile = 1852 m
/// Below this horizontal speed a course over ground is noise (about 0.1 kn).
constexpr double min_cog_speed_mps = 0.05;
/// A surface platform this far off the ellipsoid is not at sea: a sender that leaves the
/// location at (0, 0, 0) would otherwise put its ship at the north pole, 6357 km down.
constexpr double max_surface_height_m = 100e3;

/// Reads the big-endian fields of one PDU whose length was checked before: every read is
/// within the bytes it was given (asserted).
class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> bytes) noexcept : bytes_(bytes) {}

    std::uint8_t u8() noexcept {
        assert(pos_ + 1 <= bytes_.size());
        return bytes_[pos_++];
    }
    std::uint16_t u16() noexcept {
        const auto hi = u8();
        return static_cast<std::uint16_t>((hi << 8) | u8());
    }
    std::uint32_t u32() noexcept {
        const std::uint32_t hi = u16();
        return (hi << 16) | u16();
    }
    std::uint64_t u64() noexcept {
        const std::uint64_t hi = u32();
        return (hi << 32) | u32();
    }
    double f32() noexcept { return static_cast<double>(std::bit_cast<float>(u32())); }
    double f64() noexcept { return std::bit_cast<double>(u64()); }
    Vector3 vector_f32() noexcept {
        Vector3 v;
        v.x = f32();
        v.y = f32();
        v.z = f32();
        return v;
    }
    Vector3 vector_f64() noexcept {
        Vector3 v;
        v.x = f64();
        v.y = f64();
        v.z = f64();
        return v;
    }
    EntityId entity_id() noexcept {
        EntityId id;
        id.site = u16();
        id.application = u16();
        id.entity = u16();
        return id;
    }
    EntityType entity_type() noexcept {
        EntityType t;
        t.kind = u8();
        t.domain = u8();
        t.country = u16();
        t.category = u8();
        t.subcategory = u8();
        t.specific = u8();
        t.extra = u8();
        return t;
    }
    std::span<const std::uint8_t> bytes(std::size_t n) noexcept {
        assert(pos_ + n <= bytes_.size());
        const auto s = bytes_.subspan(pos_, n);
        pos_ += n;
        return s;
    }
    [[nodiscard]] std::size_t position() const noexcept { return pos_; }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t pos_ = 0;
};

class Writer {
public:
    void u8(std::uint8_t v) { out_.push_back(v); }
    void u16(std::uint16_t v) {
        u8(static_cast<std::uint8_t>(v >> 8));
        u8(static_cast<std::uint8_t>(v));
    }
    void u32(std::uint32_t v) {
        u16(static_cast<std::uint16_t>(v >> 16));
        u16(static_cast<std::uint16_t>(v));
    }
    void u64(std::uint64_t v) {
        u32(static_cast<std::uint32_t>(v >> 32));
        u32(static_cast<std::uint32_t>(v));
    }
    void f32(double v) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
    void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
    void vector_f32(const Vector3& v) {
        f32(v.x);
        f32(v.y);
        f32(v.z);
    }
    void vector_f64(const Vector3& v) {
        f64(v.x);
        f64(v.y);
        f64(v.z);
    }
    void entity_id(const EntityId& id) {
        u16(id.site);
        u16(id.application);
        u16(id.entity);
    }
    void entity_type(const EntityType& t) {
        u8(t.kind);
        u8(t.domain);
        u16(t.country);
        u8(t.category);
        u8(t.subcategory);
        u8(t.specific);
        u8(t.extra);
    }
    void zeros(std::size_t n) { out_.insert(out_.end(), n, 0); }
    std::vector<std::uint8_t> take() && { return std::move(out_); }

private:
    std::vector<std::uint8_t> out_;
};

// The PDU Header record (12 bytes): version 0, exercise 1, type 2, family 3, timestamp 4..7,
// length 8..9, then in DIS 7 PDU Status 10 and padding 11; in DIS 6 padding 10..11.
PduHeader read_header(Reader& r) noexcept {
    PduHeader h;
    h.version = r.u8();
    h.exercise = r.u8();
    h.type = r.u8();
    h.family = r.u8();
    h.timestamp = r.u32();
    h.length = r.u16();
    const std::uint8_t status = r.u8();
    h.status = h.version >= version_7 ? status : 0;
    r.u8();
    return h;
}

void write_header(Writer& w, const PduHeader& h, std::uint8_t type, std::uint8_t family,
                  std::size_t length) {
    assert(length <= 0xFFFF);
    w.u8(h.version);
    w.u8(h.exercise);
    w.u8(type);
    w.u8(family);
    w.u32(h.timestamp);
    w.u16(static_cast<std::uint16_t>(length));
    w.u8(h.version >= version_7 ? h.status : 0);
    w.u8(0);
}

bool finite(const Vector3& v) noexcept {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Result<Pdu> decode_entity_state(std::span<const std::uint8_t> pdu, const PduHeader& header) {
    if (pdu.size() < entity_state_fixed_bytes) return Error::bad_pdu;
    Reader r{pdu};
    r.bytes(header_bytes);
    EntityState s;
    s.header = header;
    s.id = r.entity_id();            // 12..17
    s.force = r.u8();                // 18
    s.variable_parameters = r.u8();  // 19
    if (pdu.size() < entity_state_fixed_bytes + s.variable_parameters * variable_parameter_bytes) {
        return Error::bad_pdu;
    }
    s.type = r.entity_type();              // 20..27
    s.alternative_type = r.entity_type();  // 28..35
    s.velocity_mps = r.vector_f32();       // 36..47
    s.location_m = r.vector_f64();         // 48..71
    s.orientation.psi_rad = r.f32();       // 72..83
    s.orientation.theta_rad = r.f32();
    s.orientation.phi_rad = r.f32();
    s.appearance = r.u32();                // 84..87
    DeadReckoning& dr = s.dead_reckoning;  // 88..127
    dr.algorithm = r.u8();
    const auto other = r.bytes(dr.other.size());
    std::copy(other.begin(), other.end(), dr.other.begin());
    dr.linear_acceleration_mps2 = r.vector_f32();
    dr.angular_velocity_radps = r.vector_f32();
    s.marking_charset = r.u8();                   // 128
    const auto marking = r.bytes(marking_chars);  // 129..139
    const auto nul = std::find(marking.begin(), marking.end(), std::uint8_t{0});
    s.marking.assign(marking.begin(), nul);
    while (!s.marking.empty() && s.marking.back() == ' ') s.marking.pop_back();
    s.capabilities = r.u32();  // 140..143
    assert(r.position() == entity_state_fixed_bytes);
    // The variable parameter records (16 bytes each) follow; their length was checked above.
    const EulerAngles& o = s.orientation;
    if (!finite(s.velocity_mps) || !finite(s.location_m) || !std::isfinite(o.psi_rad) ||
        !std::isfinite(o.theta_rad) || !std::isfinite(o.phi_rad) ||
        !finite(dr.linear_acceleration_mps2) || !finite(dr.angular_velocity_radps)) {
        return Error::bad_pdu;
    }
    return Pdu{std::move(s)};
}

Result<Pdu> decode_remove_entity(std::span<const std::uint8_t> pdu, const PduHeader& header) {
    if (pdu.size() < remove_entity_bytes) return Error::bad_pdu;
    Reader r{pdu};
    r.bytes(header_bytes);
    RemoveEntity e;
    e.header = header;
    e.originating = r.entity_id();  // 12..17
    e.receiving = r.entity_id();    // 18..23
    e.request_id = r.u32();         // 24..27
    return Pdu{e};
}

/// How decode_all() goes on after a PDU.
enum class Next : std::uint8_t { step, stop };

/// The PDU at the start of `datagram`, and whether its length can be trusted to find the next.
Result<Pdu> decode_one(std::span<const std::uint8_t> datagram, Next& next) {
    next = Next::stop;
    if (datagram.size() < header_bytes) return Error::bad_pdu;
    Reader r{datagram};
    const PduHeader h = read_header(r);
    if (h.version != version_6 && h.version != version_7) return Error::unsupported_pdu;
    if (h.length < header_bytes || h.length > datagram.size()) return Error::bad_pdu;
    next = Next::step;
    const auto pdu = datagram.first(h.length);
    switch (h.type) {
        case type_entity_state:
            return decode_entity_state(pdu, h);
        case type_remove_entity:
            return decode_remove_entity(pdu, h);
        default:
            return Error::unsupported_pdu;
    }
}

/// Body-axis (B) algorithms give the velocity and acceleration in body axes.
bool body_axes(std::uint8_t algorithm) noexcept {
    return algorithm >= 6 && algorithm <= 9;
}
/// RPW, RVW, RPB, RVB turn the orientation by the angular velocity.
bool rotating(std::uint8_t algorithm) noexcept {
    return algorithm == 3 || algorithm == 4 || algorithm == 7 || algorithm == 8;
}
/// RVW, FVW, RVB, FVB add the acceleration.
bool accelerating(std::uint8_t algorithm) noexcept {
    return algorithm == 4 || algorithm == 5 || algorithm == 8 || algorithm == 9;
}

Vector3 operator+(const Vector3& a, const Vector3& b) noexcept {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vector3 operator*(double k, const Vector3& v) noexcept {
    return {k * v.x, k * v.y, k * v.z};
}
Vector3 cross(const Vector3& a, const Vector3& b) noexcept {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(const Vector3& v) noexcept {
    return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}
/// Body components to world components: the transpose of the world-to-body matrix.
Vector3 to_world(const Matrix3& world_to_body, const Vector3& v) noexcept {
    const Matrix3& m = world_to_body;
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
}

/// Below this turn (rad) in one step the closed forms below lose digits to cancellation and
/// their Taylor series, to the terms kept, are exact to double precision.
constexpr double small_turn_rad = 1e-3;

/// The body-frame displacement of IEEE 1278.1-2012 Annex E's R1·v + R2·a: the integrals over
/// [0, t] of exp(Ωτ)·v and exp(Ωτ)·τ·a, with Ω the cross product by ω (the body turning at ω
/// while v and a stay fixed in it). With Ω² = ωωᵀ − |ω|²I both are c0·I + c1·Ω + c2·Ω².
Vector3 rotating_displacement(const Vector3& w, const Vector3& v, const Vector3& a, double t,
                              bool with_acceleration) noexcept {
    const double wn = norm(w);
    const double th = wn * t;
    double r1_1, r1_2, r2_1, r2_2;  // the Ω and Ω² coefficients of R1 and R2
    if (std::abs(th) < small_turn_rad) {
        const double w2 = wn * wn, t2 = t * t;
        r1_1 = t2 / 2.0 - w2 * t2 * t2 / 24.0;
        r1_2 = t2 * t / 6.0 - w2 * t2 * t2 * t / 120.0;
        r2_1 = t2 * t / 3.0 - w2 * t2 * t2 * t / 30.0;
        r2_2 = t2 * t2 / 8.0 - w2 * t2 * t2 * t2 / 144.0;
    } else {
        const double s = std::sin(th), c = std::cos(th);
        const double w2 = wn * wn;
        r1_1 = (1.0 - c) / w2;
        r1_2 = (th - s) / (w2 * wn);
        r2_1 = (s - th * c) / (w2 * wn);
        r2_2 = (th * th / 2.0 - (c + th * s - 1.0)) / (w2 * w2);
    }
    const Vector3 wv = cross(w, v);
    Vector3 d = t * v + r1_1 * wv + r1_2 * cross(w, wv);
    if (with_acceleration) {
        const Vector3 wa = cross(w, a);
        d = d + (t * t / 2.0) * a + r2_1 * wa + r2_2 * cross(w, wa);
    }
    return d;
}

/// exp(−Ωt): how the world-to-body matrix turns in t (IEEE 1278.1-2012 Annex E's DR matrix),
/// by Rodrigues' formula.
Matrix3 turn(const Vector3& w, double t) noexcept {
    const double wn = norm(w);
    const double th = wn * t;
    double k1, k2;  // exp(−Ωt) = I − k1·Ω + k2·Ω²
    if (std::abs(th) < small_turn_rad) {
        k1 = t * (1.0 - th * th / 6.0);
        k2 = t * t * (0.5 - th * th / 24.0);
    } else {
        k1 = std::sin(th) / wn;
        k2 = (1.0 - std::cos(th)) / (wn * wn);
    }
    const Matrix3 omega{{{0.0, -w.z, w.y}, {w.z, 0.0, -w.x}, {-w.y, w.x, 0.0}}};
    Matrix3 m{};
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
            double omega2 = 0.0;
            for (std::size_t k = 0; k < 3; ++k) omega2 += omega[i][k] * omega[k][j];
            m[i][j] = (i == j ? 1.0 : 0.0) - k1 * omega[i][j] + k2 * omega2;
        }
    }
    return m;
}

}  // namespace

Result<Pdu> decode(std::span<const std::uint8_t> datagram) {
    Next next = Next::stop;
    return decode_one(datagram, next);
}

void decode_all(std::span<const std::uint8_t> datagram,
                const std::function<void(Result<Pdu>&&)>& sink) {
    while (!datagram.empty()) {
        if (datagram.size() < header_bytes &&
            std::all_of(datagram.begin(), datagram.end(), [](std::uint8_t b) { return b == 0; })) {
            return;
        }
        Next next = Next::stop;
        Result<Pdu> pdu = decode_one(datagram, next);
        std::size_t length = 0;
        if (next == Next::step) {
            length = (static_cast<std::size_t>(datagram[8]) << 8) | datagram[9];
        }
        sink(std::move(pdu));
        if (next == Next::stop) return;
        datagram = datagram.subspan(length);
    }
}

std::vector<std::uint8_t> encode(const EntityState& pdu) {
    const std::size_t length =
        entity_state_fixed_bytes + pdu.variable_parameters * variable_parameter_bytes;
    Writer w;
    write_header(w, pdu.header, type_entity_state, family_entity_information, length);
    w.entity_id(pdu.id);
    w.u8(pdu.force);
    w.u8(pdu.variable_parameters);
    w.entity_type(pdu.type);
    w.entity_type(pdu.alternative_type);
    w.vector_f32(pdu.velocity_mps);
    w.vector_f64(pdu.location_m);
    w.f32(pdu.orientation.psi_rad);
    w.f32(pdu.orientation.theta_rad);
    w.f32(pdu.orientation.phi_rad);
    w.u32(pdu.appearance);
    const DeadReckoning& dr = pdu.dead_reckoning;
    w.u8(dr.algorithm);
    for (const std::uint8_t b : dr.other) w.u8(b);
    w.vector_f32(dr.linear_acceleration_mps2);
    w.vector_f32(dr.angular_velocity_radps);
    w.u8(pdu.marking_charset);
    const std::size_t n = std::min(pdu.marking.size(), marking_chars);
    for (std::size_t i = 0; i < n; ++i) w.u8(static_cast<std::uint8_t>(pdu.marking[i]));
    w.zeros(marking_chars - n);
    w.u32(pdu.capabilities);
    w.zeros(pdu.variable_parameters * variable_parameter_bytes);
    return std::move(w).take();
}

std::vector<std::uint8_t> encode(const RemoveEntity& pdu) {
    Writer w;
    write_header(w, pdu.header, type_remove_entity, family_simulation_management,
                 remove_entity_bytes);
    w.entity_id(pdu.originating);
    w.entity_id(pdu.receiving);
    w.u32(pdu.request_id);
    return std::move(w).take();
}

bool is_surface_platform(const EntityType& t) noexcept {
    return t.kind == 1 && t.domain == 3;
}

bool deactivated(const EntityState& s) noexcept {
    return ((s.appearance >> 23) & 1U) != 0;
}

bool addresses(const EntityId& receiving, const EntityId& id) noexcept {
    const auto field = [](std::uint16_t r, std::uint16_t v) { return r == all_entities || r == v; };
    return field(receiving.site, id.site) && field(receiving.application, id.application) &&
           field(receiving.entity, id.entity);
}

EntityState extrapolate(const EntityState& s, double dt_s) {
    EntityState out = s;
    std::uint8_t algorithm = s.dead_reckoning.algorithm;
    if (algorithm == 0 || algorithm > 9) algorithm = 2;  // "other" or unknown: taken for FPW
    if (algorithm == 1) return out;                      // static
    const Vector3& v = s.velocity_mps;
    const Vector3& a = s.dead_reckoning.linear_acceleration_mps2;
    const Vector3& w = s.dead_reckoning.angular_velocity_radps;
    const bool accelerates = accelerating(algorithm);
    if (!body_axes(algorithm)) {
        // FPW, RPW: P = P0 + V0·Δt; RVW, FVW: + ½·A0·Δt².
        Vector3 d = dt_s * v;
        if (accelerates) d = d + (dt_s * dt_s / 2.0) * a;
        out.location_m = s.location_m + d;
    } else {
        // FPB: P = P0 + R⁻¹·V·Δt; FVB: + ½·A·Δt²; RPB: P0 + R⁻¹·R1·V; RVB: + R⁻¹·R2·A, with R
        // the world-to-body matrix at the start.
        Vector3 d;
        if (rotating(algorithm)) {
            d = rotating_displacement(w, v, a, dt_s, accelerates);
        } else {
            d = dt_s * v;
            if (accelerates) d = d + (dt_s * dt_s / 2.0) * a;
        }
        out.location_m = s.location_m + to_world(world_to_body(s.orientation), d);
    }
    if (accelerates) out.velocity_mps = v + dt_s * a;
    if (rotating(algorithm)) {
        const Matrix3 r0 = world_to_body(s.orientation);
        const Matrix3 dr = turn(w, dt_s);
        Matrix3 r{};
        for (std::size_t i = 0; i < 3; ++i) {
            for (std::size_t j = 0; j < 3; ++j) {
                r[i][j] = dr[i][0] * r0[0][j] + dr[i][1] * r0[1][j] + dr[i][2] * r0[2][j];
            }
        }
        out.orientation = euler_angles_of(r);
    }
    return out;
}

std::string vessel_key(const EntityId& id) {
    return "dis:" + std::to_string(id.site) + ":" + std::to_string(id.application) + ":" +
           std::to_string(id.entity);
}

Observation observation_of(const EntityState& s) {
    Observation o;
    o.vessel_key = vessel_key(s.id);
    o.talker = "DIS";
    o.sentence = "ESPDU";
    if (deactivated(s)) {
        o.removed = true;
        return o;
    }
    if (s.marking_charset == 1 && !s.marking.empty() && s.marking.size() <= max_name_bytes &&
        std::all_of(s.marking.begin(), s.marking.end(),
                    [](char c) { return c >= 0x20 && c <= 0x7E; })) {
        o.name = s.marking;
    }
    const Geodetic g = to_geodetic(s.location_m);
    if (!std::isfinite(g.lat_deg) || !std::isfinite(g.lon_deg) ||
        !(std::abs(g.height_m) <= max_surface_height_m)) {
        o.dropped.add(DroppedField::position, DropReason::out_of_range);
        return o;
    }
    o.lat_deg = g.lat_deg;
    o.lon_deg = g.lon_deg;
    const LocalAttitude attitude = local_attitude(s.orientation, g.lat_deg, g.lon_deg);
    o.heading_true_deg = attitude.heading_deg;

    const std::uint8_t algorithm = s.dead_reckoning.algorithm;
    const Vector3 velocity = body_axes(algorithm)
                                 ? to_world(world_to_body(s.orientation), s.velocity_mps)
                                 : s.velocity_mps;
    const LocalVelocity local = local_velocity(velocity, g.lat_deg, g.lon_deg);
    const double speed_mps = std::hypot(local.east_mps, local.north_mps);
    o.sog_kn = speed_mps / mps_per_kn;
    if (speed_mps >= min_cog_speed_mps) {
        double cog = std::atan2(local.east_mps, local.north_mps) * deg_per_rad;
        if (cog < 0.0) cog += 360.0;
        if (cog >= 360.0) cog = 0.0;
        o.cog_true_deg = cog;
    }
    if (rotating(algorithm)) {
        // The heading's rate from the body rates (q about y, r about z) by the Euler-angle
        // kinematics of heading, pitch and roll: (q·sin roll + r·cos roll) / cos pitch. The
        // local frame's own turning with the Earth (15°/h) is left out.
        const double pitch = attitude.pitch_deg / deg_per_rad;
        const double roll = attitude.roll_deg / deg_per_rad;
        const Vector3& w = s.dead_reckoning.angular_velocity_radps;
        if (std::abs(std::cos(pitch)) > 1e-6) {
            o.rot_deg_per_min = (w.y * std::sin(roll) + w.z * std::cos(roll)) / std::cos(pitch) *
                                deg_per_rad * 60.0;
        }
    }
    return o;
}

}  // namespace wake::codec::dis
