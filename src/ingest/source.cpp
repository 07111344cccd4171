// Source counters; see source.hpp.
#include "ingest/source.hpp"

namespace wake::ingest {

void SourceCounters::add_observation(const codec::Observation& observation) {
    for (const codec::FieldDrop& d : observation.dropped) {
        fields_dropped_[field_drop_index(d.field, d.reason)].fetch_add(1,
                                                                       std::memory_order_relaxed);
    }
    const std::string_view sentence = observation.sentence;
    observations_.fetch_add(1, std::memory_order_relaxed);
    // Only this thread changes the map, so it may look up without the lock.
    if (const auto it = by_sentence_.find(sentence); it != by_sentence_.end()) {
        it->second.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    const std::lock_guard lock{sentence_mutex_};
    if (by_sentence_.size() < max_sentence_kinds) by_sentence_.emplace(std::string{sentence}, 1);
}

SourceStats SourceCounters::snapshot() const {
    SourceStats s;
    // The two that publish the others first (see the class comment).
    s.datagrams = datagrams_.load(std::memory_order_acquire);
    s.lines = lines_.load(std::memory_order_acquire);
    s.bytes = bytes_.load(std::memory_order_relaxed);
    s.observations = observations_.load(std::memory_order_relaxed);
    s.fragments_buffered = fragments_buffered_.load(std::memory_order_relaxed);
    s.fast_packet_frames_buffered = fast_packet_frames_buffered_.load(std::memory_order_relaxed);
    for (std::size_t i = 0; i < fields_dropped_.size(); ++i) {
        s.fields_dropped[i] = fields_dropped_[i].load(std::memory_order_relaxed);
    }
    s.fast_packets.completed = fast_packets_completed_.load(std::memory_order_relaxed);
    s.fast_packets.late = fast_packets_late_.load(std::memory_order_relaxed);
    for (std::size_t i = 0; i < fast_packets_dropped_.size(); ++i) {
        s.fast_packets.dropped[i] = fast_packets_dropped_[i].load(std::memory_order_relaxed);
    }
    s.receive_errors = receive_errors_.load(std::memory_order_relaxed);
    s.reconnects = reconnects_.load(std::memory_order_relaxed);
    s.kernel_drops = kernel_drops_.load(std::memory_order_relaxed);
    for (std::size_t r = 0; r < rejects_.size(); ++r) {
        s.rejects[r] = rejects_[r].load(std::memory_order_relaxed);
    }
    if (has_modbus_.load(std::memory_order_relaxed)) {
        ModbusStats& m = s.modbus.emplace();
        using E = ModbusEvent;
        const auto get = [&](E e) {
            return modbus_[static_cast<std::size_t>(e)].load(std::memory_order_relaxed);
        };
        m.polls = get(E::poll);
        m.requests = get(E::request);
        m.timeouts = get(E::timeout);
        m.crc_errors = get(E::crc_error);
        m.link_errors = get(E::link_error);
        m.responses = modbus_responses_.load(std::memory_order_relaxed);
        m.response_ns_sum = modbus_response_ns_.load(std::memory_order_relaxed);
        for (std::size_t r = 0; r < m.bad_responses.size(); ++r) {
            m.bad_responses[r] = modbus_bad_[r].load(std::memory_order_relaxed);
        }
        for (std::size_t c = 0; c < m.exceptions.size(); ++c) {
            m.exceptions[c] = modbus_exceptions_[c].load(std::memory_order_relaxed);
        }
    }
    if (has_log_clock_.load(std::memory_order_relaxed)) {
        s.log_clock = LogClockStats{clock_jumps_forward_.load(std::memory_order_relaxed),
                                    clock_jumps_backward_.load(std::memory_order_relaxed)};
    }
    const std::lock_guard lock{sentence_mutex_};
    for (const auto& [kind, n] : by_sentence_) {
        s.by_sentence.emplace(kind, n.load(std::memory_order_relaxed));
    }
    return s;
}

void key_own_ship_by_address(codec::Observation& observation) {
    if (observation.identity == codec::Identity::own_ship && observation.can_source) {
        observation.tag_source = std::to_string(*observation.can_source);
    }
}

}  // namespace wake::ingest
