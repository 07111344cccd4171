// The part every source shares; see source_base.hpp.
#include "ingest/source_base.hpp"

#include <cassert>

namespace wake::ingest {

SourceBase::SourceBase(std::string uri, ObservationSink sink, Clock clock)
    : uri_(std::move(uri)), sink_(std::move(sink)), clock_(std::move(clock)) {}

void SourceBase::hand_on(codec::Observation&& obs, double time_s) {
    counters_.add_observation(obs);
    sink_(std::move(obs), time_s);
}

void SourceBase::set_state(SourceState s, std::string reason) {
    assert(s != SourceState::live && "live goes through set_live()");
    state_.set(s, std::move(reason));
}

void SourceBase::set_live() {
    if (was_live_ && state_.state() == SourceState::reconnecting) counters_.add_reconnect();
    was_live_ = true;
    state_.set(SourceState::live, {});
}

}  // namespace wake::ingest
