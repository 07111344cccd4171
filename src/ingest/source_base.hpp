// What every kind of source has, written once: the URI it was made for, its state with the
// reason, its counters, and the sink and clock its observations go through.
//
// A kind derives from SourceBase and writes only what is its own: start(), stop(), interrupt()
// where it blocks, bound_uri() where it listens elsewhere than its URI says (an ephemeral
// port), steppable()/advance_to() for a log; then one line in source_kinds() (source_kind.cpp).
#pragma once

#include <string>

#include "codec/observation.hpp"
#include "ingest/source.hpp"

namespace wake::ingest {

class SourceBase : public Source {
public:
    [[nodiscard]] const std::string& name() const noexcept final { return uri_; }
    /// The configured URI; a kind that learns where it really listens overrides this.
    [[nodiscard]] std::string bound_uri() const override { return uri_; }
    /// Acquire (StateCell): a reader that sees a state sees all the source did before setting
    /// it, as everything a log queued once it is `stopped` at its end.
    [[nodiscard]] SourceState state() const noexcept final { return state_.state(); }
    [[nodiscard]] std::string state_reason() const final { return state_.reason(); }
    [[nodiscard]] SourceStats stats() const final { return counters_.snapshot(); }
    /// As of the decoder's last report (SourceCounters::set_ais); zero for a feed without AIS.
    [[nodiscard]] codec::ais::AssemblerStats ais_stats() const noexcept final {
        return counters_.ais();
    }

protected:
    SourceBase(std::string uri, ObservationSink sink, Clock clock);

    [[nodiscard]] const std::string& uri() const noexcept { return uri_; }
    /// The source's own thread only, but for the snapshots that Source hands out.
    [[nodiscard]] SourceCounters& counters() noexcept { return counters_; }
    /// The daemon's simulation clock, now.
    [[nodiscard]] double now_s() const { return clock_(); }
    /// `obs` counted (by its sentence, with the fields it dropped) and handed to the sink as
    /// arrived at `time_s`. The sink may throw (allocation): `obs` has been counted then.
    void hand_on(codec::Observation&& obs, double time_s);
    /// Handed to the sink without being counted: what the source says itself (a Modbus
    /// slave's vessels gone stale), not what arrived, so that SourceStats' sum holds.
    void hand_on_uncounted(codec::Observation&& obs, double time_s) {
        sink_(std::move(obs), time_s);
    }
    /// Stopped, reconnecting or failed, with why ("interface can0 is down"; empty for none).
    /// Live goes through set_live().
    void set_state(SourceState s, std::string reason = {});
    /// Live, with no reason. Back from reconnecting after having been live once, it counts a
    /// reconnect (SourceStats::reconnects), before the state changes: a reader that sees it
    /// live again sees the count.
    void set_live();

private:
    std::string uri_;
    ObservationSink sink_;
    Clock clock_;
    StateCell state_;
    SourceCounters counters_;
    bool was_live_ = false;  // the source's own thread only
};

}  // namespace wake::ingest
