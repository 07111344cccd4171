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
