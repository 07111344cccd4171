// `dis://HOST:PORT?exercise=N`: a distributed simulation's Entity State PDUs (IEEE 1278.1 DIS 6
// and 7) on UDP, as VR-Forces, naval trainers and open-source simulators broadcast them (port
// 3000 by custom). HOST is the address the PDUs come to: a broadcast address (bound, so that
// only broadcasts to it arrive), a multicast group (joined) or a unicast one; the port is shared
// with the other simulators on the host (SO_REUSEADDR).
//
// Surface platforms (kind 1, domain 3) of the exercise become vessels keyed "dis:SITE:APP:ENT",
// sized by the entity-type table (`[dis.entity_type."PATTERN"]`, then the defaults of
// codec/dis_entity_types.hpp); other entities and exercises are counted and ignored. Between
// PDUs (a DIS entity sends one on a change beyond its threshold, or every heartbeat, 5 s by
// default) each entity is dead-reckoned by its PDU's own algorithm and handed on every
// `dead_reckon_interval_ms`; it is removed on a Remove Entity PDU naming it, on a PDU that marks
// it deactivated, or once nothing of it has come for `timeout_s`.
//
// Everything runs on the executor's thread, as udp_source.hpp says of its kind.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <asio/any_io_executor.hpp>
#include <asio/steady_timer.hpp>

#include "codec/dis.hpp"
#include "codec/dis_entity_types.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"
#include "ingest/udp_receiver.hpp"

namespace wake::ingest {

struct DisSourceOptions {
    std::string uri;
    std::string host;
    std::uint16_t port = codec::dis::default_port;
    /// The exercise taken; none: every exercise.
    std::optional<std::uint8_t> exercise;
    int receive_buffer_bytes = 0;
    /// IEEE 1278.1-2012 §6.2.33 and Annex E: an entity not heard of for its heartbeat (5 s)
    /// times the timeout multiplier (2.4) is gone: 12 s.
    double timeout_s = 12.0;
    double dead_reckon_interval_s = 0.2;
    /// Entities dead-reckoned at once; beyond, newcomers are handed on as they come but not
    /// reckoned between PDUs (a flood of entity ids cannot grow the source without bound).
    std::size_t max_entities = 4096;
    /// The configuration's classes first, then the defaults.
    std::vector<codec::dis::EntityClass> entity_classes;
};

/// The `dis` kind.
[[nodiscard]] const SourceKind& dis_source_kind();
/// A `dis://` URI's parts; the problem if it is not one.
[[nodiscard]] common::SetupResult<DisSourceOptions> parse_dis_uri(std::string_view uri);

class DisSource final : public SourceBase {
public:
    DisSource(DisSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
              Clock clock);
    ~DisSource() override;
    [[nodiscard]] common::SetupResult<> start() override;
    void stop() noexcept override;
    [[nodiscard]] std::string bound_uri() const override;

private:
    struct Entity {
        codec::dis::EntityState state;
        double arrived_s = 0.0;
        const codec::dis::EntityClass* entity_class = nullptr;  ///< state.type's, or none
    };
    void handle(std::string_view datagram);
    void entity_state(codec::dis::EntityState&& pdu, double now);
    void remove_entity(const codec::dis::RemoveEntity& pdu, double now);
    [[nodiscard]] const codec::dis::EntityClass* class_of(const codec::dis::EntityType& type) const;
    /// The PDU's observation, sized by its entity class `c` (none: unsized).
    [[nodiscard]] static codec::Observation observation_of(const codec::dis::EntityState& s,
                                                           const codec::dis::EntityClass* c);
    [[nodiscard]] static codec::Observation removal(const codec::dis::EntityId& id);
    void schedule();
    void reckon();

    DisSourceOptions options_;
    UdpReceiver receiver_;
    asio::steady_timer timer_;
    std::map<codec::dis::EntityId, Entity> entities_;
    std::string bound_uri_;
    bool running_ = false;
};

}  // namespace wake::ingest
