// Fuzz target: the Signal K JSON codec (wake::codec::signalk), what a signalk:// source does
// with a server's WebSocket messages, its full model and its endpoints document. The first
// byte picks the reader (and, for messages, whether a self is known, and small limits that
// reach the bounds); the rest is the text. Every observation is checked against what the
// codec promises its consumers; a broken promise aborts.
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "codec/signalk.hpp"
#include "fuzz_support.hpp"

namespace {

namespace signalk = wake::codec::signalk;
using wake::codec::Observation;

void require(bool ok) {
    if (!ok) std::abort();
}

void check_angle(const std::optional<double>& deg) {
    if (deg) require(std::isfinite(*deg) && *deg >= 0.0 && *deg < 360.0);
}

void check(const Observation& o) {
    require(o.talker == "SK");
    require(o.sentence == "delta" || o.sentence == "model");
    require(o.lat_deg.has_value() == o.lon_deg.has_value());
    if (o.lat_deg) {
        require(std::isfinite(*o.lat_deg) && std::abs(*o.lat_deg) <= 90.0);
        require(std::isfinite(*o.lon_deg) && std::abs(*o.lon_deg) <= 180.0);
    }
    check_angle(o.heading_true_deg);
    check_angle(o.heading_magnetic_deg);
    check_angle(o.cog_true_deg);
    if (o.magnetic_variation_deg) require(std::abs(*o.magnetic_variation_deg) <= 180.0);
    for (const auto& kn : {o.sog_kn, o.stw_kn}) {
        if (kn) require(std::isfinite(*kn) && *kn >= 0.0);
    }
    if (o.rot_deg_per_min) require(std::isfinite(*o.rot_deg_per_min));
    // The four distances come together or not at all, none negative.
    const bool any = o.to_bow_m || o.to_stern_m || o.to_port_m || o.to_starboard_m;
    const bool all = o.to_bow_m && o.to_stern_m && o.to_port_m && o.to_starboard_m;
    require(any == all);
    if (all) {
        for (const double d : {*o.to_bow_m, *o.to_stern_m, *o.to_port_m, *o.to_starboard_m}) {
            require(std::isfinite(d) && d >= 0.0);
        }
    }
    for (const auto& s : {o.name, o.callsign}) {
        if (s) require(!s->empty() && s->size() <= wake::codec::max_name_bytes);
    }
    if (o.vessel_key) require(o.vessel_key->starts_with("signalk:"));
    if (o.identity == wake::codec::Identity::mmsi) {
        require(o.mmsi >= 1 && o.mmsi <= 999'999'999 && !o.vessel_key);
    }
    if (o.ship_type) require(*o.ship_type >= 1 && *o.ship_type <= 255);
    if (o.draught_m) require(std::isfinite(*o.draught_m) && *o.draught_m > 0.0);
    wake::fuzz::consume(o);
}

void check(const signalk::Outcome& out, const signalk::Limits& limits) {
    for (const Observation& o : out.observations) check(o);
    for (const wake::codec::Error e : out.rejects) wake::fuzz::consume(e);
    // At most one observation per update (per vessel in a model).
    require(out.observations.size() <= std::max(limits.max_updates, limits.max_vessels));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::uint8_t mode = data[0];
    const std::string_view text = wake::fuzz::as_text(data + 1, size - 1);
    signalk::Limits limits;
    if ((mode & 0x10) != 0) {
        // Small bounds, so that short inputs reach each of them.
        limits.max_depth = 4;
        limits.max_updates = 2;
        limits.max_values = 3;
        limits.max_vessels = 2;
        limits.max_message_bytes = limits.max_document_bytes = 512;
    }
    signalk::Parser parser{limits};
    if ((mode & 0x20) != 0) parser.set_self("vessels.urn:mrn:imo:mmsi:211457160");
    switch (mode & 0x03) {
        case 0:
        case 3: {
            std::optional<signalk::Hello> hello;
            const signalk::Outcome out = parser.parse_message(text, &hello);
            check(out, limits);
            if (hello) {
                require(hello->self_context.empty() || hello->self_context.starts_with("vessels."));
                wake::fuzz::consume(*hello);
            }
            // The same text again: the parser's remembered state must not change the promises.
            check(parser.parse_message(text), limits);
            break;
        }
        case 1:
            check(parser.parse_full_model(text), limits);
            break;
        case 2: {
            const auto e = signalk::parse_endpoints(text);
            if (e) {
                require(!e->http_url.empty() || !e->ws_url.empty());
                wake::fuzz::consume(*e);
            } else {
                wake::fuzz::consume(e.error());
            }
            break;
        }
    }
    return 0;
}
