// DIS (IEEE 1278.1 Distributed Interactive Simulation) on UDP: the Entity State and Remove
// Entity PDUs of versions 6 (IEEE 1278.1-1995 as amended by 1278.1a-1998) and 7 (IEEE
// 1278.1-2012), decoded, encoded, dead reckoned by the sender's own algorithm, and turned into
// the observations the tracker takes.
// Pure: bytes in, PDUs and observations out; every multi-byte field is big-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "codec/observation.hpp"
#include "codec/result.hpp"

namespace wake::codec::dis {

/// The port DIS exercises use by custom (Wireshark's dissector and most simulators default to
/// it; the standard names none).
inline constexpr std::uint16_t default_port = 3000;

/// IEEE 1278.1 Entity Identifier record: site, application, entity.
struct EntityId {
    std::uint16_t site = 0, application = 0, entity = 0;
    friend auto operator<=>(const EntityId&, const EntityId&) = default;
};
/// IEEE 1278.1 special values of an Entity Identifier's fields: ALL_SITES, ALL_APPLIC and
/// ALL_ENTITIES are 0xFFFF (NO_SITE, NO_APPLIC, NO_ENTITY are 0; RQST_ASSIGN_ID is 0xFFFE).
inline constexpr std::uint16_t all_entities = 0xFFFF;

/// IEEE 1278.1 Entity Type record (values from SISO-REF-010).
struct EntityType {
    std::uint8_t kind = 0, domain = 0;
    std::uint16_t country = 0;
    std::uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
    friend bool operator==(const EntityType&, const EntityType&) = default;
};

struct Vector3 {
    double x = 0, y = 0, z = 0;
};

/// IEEE 1278.1 Euler Angles record: the rotations about z (psi), then y (theta), then x (phi)
/// that take the world (geocentric) axes onto the entity's body axes (x forward, y to
/// starboard, z down).
struct EulerAngles {
    double psi_rad = 0, theta_rad = 0, phi_rad = 0;
};

/// IEEE 1278.1 Dead Reckoning Parameters record (40 bytes on the wire).
struct DeadReckoning {
    std::uint8_t algorithm = 1;            ///< IEEE 1278.1 Annex E: 1 static .. 9 FVB
    std::array<std::uint8_t, 15> other{};  ///< "other parameters", kept as they came
    Vector3 linear_acceleration_mps2;      ///< world axes for the *W algorithms, body for *B
    Vector3 angular_velocity_radps;        ///< body axes, about x, y, z
};

/// IEEE 1278.1 PDU Header record (12 bytes).
struct PduHeader {
    std::uint8_t version = 7, exercise = 1, type = 0, family = 0;
    std::uint32_t timestamp = 0;  ///< DIS time units as sent (not interpreted here)
    std::uint16_t length = 0;     ///< the whole PDU, header included, in bytes
    std::uint8_t status = 0;      ///< DIS 7 PDU Status (byte 10); 0 in 6, where it is padding
};

/// Protocol versions this codec reads (SISO-REF-010 Protocol Version: 6 is IEEE 1278.1a-1998,
/// 7 IEEE 1278.1-2012); 5 (IEEE 1278.1-1995) and older are refused.
inline constexpr std::uint8_t version_6 = 6, version_7 = 7;
/// PDU types and families (SISO-REF-010 DIS-PDU Type and Protocol Family).
inline constexpr std::uint8_t type_entity_state = 1, type_remove_entity = 12;
inline constexpr std::uint8_t family_entity_information = 1, family_simulation_management = 5;

inline constexpr std::size_t header_bytes = 12;
/// The Entity State PDU without its variable parameter records (IEEE 1278.1-1995 §5.3.3.1,
/// IEEE 1278.1-2012 §7.2.2).
inline constexpr std::size_t entity_state_fixed_bytes = 144;
/// One articulation parameter (DIS 6) or variable parameter (DIS 7) record.
inline constexpr std::size_t variable_parameter_bytes = 16;
/// The Remove Entity PDU: header, originating and receiving ids, request id.
inline constexpr std::size_t remove_entity_bytes = 28;
/// Characters of the Entity Marking record after its character-set byte.
inline constexpr std::size_t marking_chars = 11;

struct EntityState {
    PduHeader header;
    EntityId id;
    std::uint8_t force = 0;
    EntityType type, alternative_type;
    /// World (geocentric) axes for dead-reckoning algorithms 1..5 (and 0 or unknown ones),
    /// body axes for 6..9 (FPB, RPB, RVB, FVB), as IEEE 1278.1 defines the field; float32.
    Vector3 velocity_mps;
    Vector3 location_m;       ///< geocentric (WGS84 ECEF), float64
    EulerAngles orientation;  ///< float32
    std::uint32_t appearance = 0;
    DeadReckoning dead_reckoning;
    std::uint8_t marking_charset = 1;  ///< 1: ASCII (SISO-REF-010 Entity Marking Character Set)
    /// Up to 11 bytes as sent, cut at the first NUL and trailing spaces trimmed; encode()
    /// writes at most 11 bytes of it.
    std::string marking;
    std::uint32_t capabilities = 0;
    /// Number of variable parameter (articulation) records: their bytes are length-checked
    /// and skipped; encode() writes this many records of zeros.
    std::uint8_t variable_parameters = 0;
};

struct RemoveEntity {
    PduHeader header;
    EntityId originating, receiving;
    std::uint32_t request_id = 0;
};

using Pdu = std::variant<EntityState, RemoveEntity>;

/// The first PDU of a datagram. Its header is checked first: fewer than 12 bytes, a length
/// below 12 or past the datagram is `bad_pdu`; a version other than 6 and 7, or a type other
/// than Entity State (1) and Remove Entity (12), is `unsupported_pdu`; a length below the PDU's
/// fixed size (144 + 16 per variable parameter, 28) is `bad_pdu`, and so is a float that is
/// not finite. Bytes past the PDU's fields but within its length are ignored. The PDU took
/// `header.length` bytes of the datagram: where more follow, decode_all() goes on there.
/// Never reads past `datagram`.
[[nodiscard]] Result<Pdu> decode(std::span<const std::uint8_t> datagram);

/// Every PDU of a datagram, back to back, each as decode() takes the first: DIS 7 bundles
/// several PDUs into one datagram (IEEE 1278.1-2012), and DIS 6 senders that do are read the
/// same way. `sink` gets one Result per PDU. A PDU of another type or with a bad field is
/// reported and stepped over by its length; one whose header or length cannot be trusted
/// (bad_pdu from the header, an unsupported version) ends the datagram. Trailing NUL bytes
/// shorter than a header are taken for padding.
void decode_all(std::span<const std::uint8_t> datagram,
                const std::function<void(Result<Pdu>&&)>& sink);

/// Type 1, family 1; header.length filled in (144 + 16 per variable parameter); the other
/// header fields as given (status written in version 7 only). Doubles for float32 fields are
/// rounded to float; a marking is cut to 11 bytes and NUL padded.
[[nodiscard]] std::vector<std::uint8_t> encode(const EntityState& pdu);
/// Type 12, family 5, 28 bytes.
[[nodiscard]] std::vector<std::uint8_t> encode(const RemoveEntity& pdu);

/// Kind 1 (platform), domain 3 (surface): SISO-REF-010 Entity Kind and Platform Domain.
[[nodiscard]] bool is_surface_platform(const EntityType& t) noexcept;

/// Appearance bit 23, "State": 1 = deactivated (SISO-REF-010 Entity State appearance of
/// platforms, the same bit in every platform domain's record).
[[nodiscard]] bool deactivated(const EntityState& s) noexcept;

/// Whether a Remove Entity's `receiving` id names entity `id`: each field equal, or 0xFFFF
/// (ALL_SITES, ALL_APPLIC, ALL_ENTITIES) for any.
[[nodiscard]] bool addresses(const EntityId& receiving, const EntityId& id) noexcept;

/// Dead reckoning by the PDU's own algorithm (IEEE 1278.1-2012 Annex E): 1 static, 2 FPW,
/// 3 RPW, 4 RVW, 5 FVW, 6 FPB, 7 RPB, 8 RVB, 9 FVB. The location is advanced by `dt_s` (which
/// may be negative); the R** algorithms also turn the orientation by the angular velocity, the
/// *V* ones also add the acceleration to the velocity (in the axes the velocity is given in).
/// Algorithm 0 ("other") and those above 9 have no meaning here: they are taken for FPW, the
/// commonest. The header (timestamp included) and every other field are copied unchanged.
[[nodiscard]] EntityState extrapolate(const EntityState& s, double dt_s);

/// What an Entity State PDU says, as the tracker takes it: vessel_key "dis:SITE:APP:ENTITY",
/// talker "DIS", sentence "ESPDU"; lat/lon from the geocentric location; heading_true_deg
/// [0, 360) from the orientation at that place; sog_kn and cog_true_deg from the horizontal
/// velocity (no cog below 0.05 m/s); rot_deg_per_min (positive: bow to starboard) where the
/// dead-reckoning algorithm carries rotation (3, 4, 7, 8); name from an ASCII (charset 1)
/// marking of printable characters only. A deactivated entity gives a removal instead: key,
/// talker, sentence and `removed`. No sizes: the caller applies the entity-type table
/// (dis_entity_types.hpp).
[[nodiscard]] Observation observation_of(const EntityState& s);

/// The key observation_of() gives, for removals: "dis:SITE:APP:ENTITY" in decimal.
[[nodiscard]] std::string vessel_key(const EntityId& id);

}  // namespace wake::codec::dis
