// Signal K (signalk.org/specification, v1): the JSON a Signal K server sends, to observations.
// Deltas over its WebSocket stream, the full model over HTTP, the hello and the /signalk
// endpoints document; and the subscription a client sends. Pure like the module's other
// decoders: text in, observations and one reason per rejected thing out, never an exception.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "codec/error.hpp"
#include "codec/observation.hpp"
#include "codec/result.hpp"

namespace wake::codec::signalk {

/// Bounds on what one message or document may make the parser do. A server is outside input:
/// each bound has a reason for its default beside it.
struct Limits {
    /// A WebSocket message longer than this is one too_long reject, not parsed. signalk-server
    /// 2.x sends one value per delta to a client with a subscription (streambundle.js toDelta),
    /// a few hundred bytes; a MiB is thousands of them merged under backpressure.
    std::size_t max_message_bytes = 1 << 20;
    /// The same for a full model over HTTP (parse_full_model): every vessel with every path and
    /// its sources, some 2 to 5 KB a vessel as signalk-server writes it, so 16 MiB holds
    /// several thousand AIS targets while bounding the memory a parse takes.
    std::size_t max_document_bytes = 16 << 20;
    /// Nesting deeper than this is bad_json, found while parsing without recursion (a 100 MB
    /// "[[[[..." costs no stack). The full model's deepest leaf is seven levels
    /// (root.vessels.id.navigation.position.values.source.value).
    std::size_t max_depth = 32;
    /// Updates read per delta; the rest are one bad_delta reject for the message (not one
    /// each: 10,000 junk elements would otherwise count as 10,000 lines).
    std::size_t max_updates = 64;
    /// Values read per update; the rest likewise one bad_delta reject for the update.
    std::size_t max_values = 256;
    /// Vessels read from one full model; the rest one bad_delta reject for the document. Also
    /// the number of vessels whose dimension parts the parser remembers (see Parser).
    std::size_t max_vessels = 4096;
};

/// What one message or document yields: observations handed on, and one Error per thing
/// rejected. A source counts each observation and each reject as one "line", so that lines =
/// observations + rejects holds. Things the parser recognises and has no use for (a hello, a
/// meta-only update, paths waked does not read, a server's answers to requests) add to
/// neither.
struct Outcome {
    std::vector<Observation> observations;
    std::vector<Error> rejects;
};

/// Where a server's API lives, from GET /signalk (signalk-server 2.x interfaces/rest.js:
/// {"endpoints": {"v1": {"version", "signalk-http", "signalk-ws", "signalk-tcp"?}},
/// "server": {"id", "version"}}).
struct Endpoints {
    std::string http_url;  ///< "http://host:3000/signalk/v1/api/": the full model is GET of it
    std::string ws_url;    ///< "ws://host:3000/signalk/v1/stream"
    std::string server_id, server_version;  ///< "signalk-server-node", "2.23.0"; may be empty
    std::string api_version;                ///< endpoints.v1.version; may be empty
};

/// The endpoints document. Needs endpoints.v1 with a "signalk-http" or a "signalk-ws" string
/// (bad_delta without either, bad_json for what is not JSON, string_too_long for a URL over
/// 2048 bytes).
[[nodiscard]] Result<Endpoints> parse_endpoints(std::string_view json);

/// The server's first WebSocket message (the spec's hello.json; signalk-server index.js
/// getHello: {"name", "version", "self", "roles", "timestamp"}).
struct Hello {
    std::string self_context;  ///< "vessels.urn:mrn:imo:mmsi:211457160"; empty if not sent
    std::string name, version;
};

/// Reads one server's messages. Stateful on purpose: it holds the self vessel's context, and
/// the hull's dimension parts per vessel, because a server with a subscription sends each path
/// in a delta of its own (signalk-server's toDelta), so design.length, design.beam and the
/// antenna's sensors.ais.fromBow/fromCenter arrive as four messages; the four distances of an
/// observation are given once length and beam are known, and again as each part changes.
/// One Parser per connection; not thread-safe.
class Parser {
public:
    explicit Parser(Limits limits = {});

    /// The self vessel's context ("vessels.urn:mrn:imo:mmsi:211457160" or
    /// "vessels.urn:mrn:signalk:uuid:…"), from the hello or the full model's "self"; deltas for
    /// it (and for the literal "vessels.self", and those without a context, which the spec
    /// says are the self's) become own-ship observations. A context without the "vessels."
    /// prefix gets it (an old full model's "self" is the bare id). Until the self is known, its
    /// context reads as any other vessel's; signalk-server sends the hello first.
    void set_self(std::string context);
    [[nodiscard]] const std::string& self() const noexcept { return self_; }
    [[nodiscard]] const Limits& limits() const noexcept { return limits_; }

    /// One WebSocket text message:
    /// - a hello (an object with "roles" or "self" and no "updates"): sets self, fills `hello`
    ///   if given; yields nothing (a "self" that is not a string: one bad_delta);
    /// - a delta (an object with "updates"): each update becomes at most one observation of
    ///   the values it carries that waked uses; each value that cannot be read (not an object,
    ///   no "path", no "value", a number where an object belongs, a string for a number) is one
    ///   bad_delta reject and the rest of the update is kept; an update with nothing usable
    ///   and nothing rejected yields nothing, so that the counts say only what was used. A
    ///   "value": null (signalk-server relays it for an RMC without a fix) is no data, not a
    ///   reject. Values out of their range are dropped as a FieldDrop of the observation
    ///   (observation.hpp), so that they are counted. A context not under "vessels." is one
    ///   unsupported_context reject for the whole message;
    /// - any other JSON object (a server's answers to requests: "requestId", "state", ...):
    ///   nothing;
    /// - JSON that is not an object at the top (a number, a string, an array): one bad_delta;
    /// - not JSON, or nested deeper than max_depth: one bad_json; longer than
    ///   max_message_bytes: one too_long.
    [[nodiscard]] Outcome parse_message(std::string_view text,
                                        std::optional<Hello>* hello = nullptr);

    /// The REST full model (GET {http_url}: the document with "vessels" and "self", which sets
    /// self), or GET {http_url}vessels (the vessels object alone): one observation per vessel
    /// with anything waked uses (value objects {"value": …} per path; name, mmsi and
    /// communication at the vessel's top level, where the server merges a delta's path "").
    /// Other top-level groups (atons, aircraft, sar, sources) are not read and count nothing.
    /// Longer than max_document_bytes: one too_long.
    [[nodiscard]] Outcome parse_full_model(std::string_view json);

    /// What the parser remembers of one vessel's hull: the parts as the server last sent them
    /// (public only so that the implementation's helpers can name it).
    struct HullParts {
        std::optional<double> length_m, beam_m;
        std::optional<double> ais_from_bow_m, ais_from_center_m;  ///< the AIS antenna's
        std::optional<double> gps_from_bow_m, gps_from_center_m;  ///< a GNSS antenna's
    };

private:
    Limits limits_;
    std::string self_;
    /// Keyed by context ("" for the self vessel); at most max_vessels entries.
    std::unordered_map<std::string, HullParts> hulls_;

    [[nodiscard]] HullParts hull(const std::string& key) const;
    void store_hull(const std::string& key, const HullParts& parts);
};

/// The subscription a source sends after connecting with ?subscribe=none: context
/// "vessels.*", each of subscribed_paths() with policy "instant".
///
/// signalk-server 2.23 (subscriptionmanager.js) honours only "instant" and "fixed" (anything
/// else is an error message and "instant" without a minPeriod); "instant" without minPeriod
/// sends every value as it arrives, where "fixed" would keep only the last of each period. Its
/// context filter is a pattern on the stored context, and the self's is stored as
/// "vessels.<id>", so "vessels.*" covers the self too: no "vessels.self" row is needed.
/// The path "" (name, mmsi, callsign) has a quirk there: the server's cache lookup treats the
/// empty key as "every path", so subscribing to it sends the whole cache once, all paths of
/// every vessel; unread paths count nothing, and what is read is what a full model would say.
[[nodiscard]] std::string subscribe_message();

/// The paths subscribed to, "" among them.
[[nodiscard]] std::span<const std::string_view> subscribed_paths();

}  // namespace wake::codec::signalk
