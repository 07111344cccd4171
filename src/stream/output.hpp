// One place the tick's wakes go: the stream server (tcp://), the daemon's own view, and the
// outputs still to come (dds://, http://). The tick hands every output the same snapshot in
// two halves and asks each what to fill; an output that blocks (a window, a DDS writer) does
// so on a thread of its own, never on the tick's.
#pragma once

#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "common/setup_error.hpp"
#include "stream/encoder.hpp"
#include "stream/frame_build.hpp"
#include "stream/snapshot.hpp"

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::stream {

class Output {
public:
    virtual ~Output() = default;
    /// Opens what it serves on (a listener). Failure here is a start-up error; later faults
    /// only end what they touch (a client).
    [[nodiscard]] virtual common::SetupResult<> start() = 0;
    /// Closes everything it opened; after it, the tick hands it nothing.
    virtual void stop() noexcept = 0;
    /// Where it really is (the port a tcp://…:0 got), for the readiness line.
    [[nodiscard]] virtual std::string bound_uri() const = 0;
    /// Whether anything would take this tick (a connected client, an open view): when no
    /// output would, the tick gathers nothing for them.
    [[nodiscard]] virtual bool active() const noexcept = 0;

    /// The tick's first half, its snapshot's kinematics filled (fill_fleet; `has_fleet_parts`
    /// false when the world has no origin yet or no output is active): the FleetStates go out
    /// at once. What the second half must fill for this output.
    [[nodiscard]] virtual SnapshotContent publish_fleet(const Snapshot& snap) = 0;
    /// The second half, the same snapshot with what the first asked for filled (births, live
    /// sets). Every publish_fleet is followed by one publish_particles before the next.
    virtual void publish_particles(const Snapshot& snap) = 0;

    /// Full frames, for an output whose clients ask for whole particle sets: the frames the
    /// last publish_fleet's clients wait for, handed out once; the tick builds them over as
    /// many ticks as they take and brings them back through deliver_frames().
    [[nodiscard]] virtual std::vector<FrameRequest> take_frame_requests() { return {}; }
    virtual void deliver_frames(const std::vector<FrameRequest>& /*requests*/,
                                const std::vector<SharedBytes>& /*frames*/) {}

    /// Its metric families and their collector, once started.
    virtual void add_metrics(metrics::Registry& /*registry*/) const {}
};

}  // namespace wake::stream
