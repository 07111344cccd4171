// The viewer's loop, shared by wake-view (the stream over TCP) and waked --view (the daemon's
// own ticks, in-process): messages in, the fleet and its wakes drawn, in a window or into a PNG.
//
// Messages come from a MessageSource, taken once a frame: the FleetState and BirthsFrame of each
// tick, as the stream carries them, so both programs draw through the same BirthsFeed and
// ParticleBuffer. A source says when it starts a new connection (the feed starts afresh: its
// first births frame is a live set).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::render {

struct Incoming {
    std::uint64_t connection = 0;  ///< changes with each new connection
    std::chrono::steady_clock::time_point arrived;
    v1::ServerMessage message;
};

class MessageSource {
public:
    virtual ~MessageSource() = default;
    /// Moves what arrived since the last call onto the end of `out`.
    virtual void take(std::vector<Incoming>& out) = 0;
    [[nodiscard]] virtual bool connected() const = 0;
    /// "connected", "connecting… (why)", …
    [[nodiscard]] virtual std::string state() const = 0;
    [[nodiscard]] virtual std::uint64_t bytes_received() const = 0;
    /// Times the source dropped what it held because the viewer fell behind.
    [[nodiscard]] virtual std::uint64_t overflows() const = 0;
};

/// A source fed from another thread of the same process (the daemon's tick), bounded: past
/// `max_queued` messages it drops them all and starts a new connection, and asks for a live
/// set (wants_live_set) so that the viewer can start again.
class MessageQueue : public MessageSource {
public:
    explicit MessageQueue(std::size_t max_queued = 600) : max_queued_(max_queued) {}
    void push(v1::ServerMessage message);
    /// True once after an overflow (and at first): the next births should be a live set.
    [[nodiscard]] bool take_live_set_request();

    void take(std::vector<Incoming>& out) override;
    [[nodiscard]] bool connected() const override { return true; }
    [[nodiscard]] std::string state() const override { return "in-process"; }
    [[nodiscard]] std::uint64_t bytes_received() const override { return bytes_.load(); }
    [[nodiscard]] std::uint64_t overflows() const override { return overflows_.load(); }

private:
    std::size_t max_queued_;
    mutable std::mutex mutex_;
    std::deque<Incoming> queue_;
    std::uint64_t connection_ = 1;
    bool live_set_wanted_ = true;
    std::atomic<std::uint64_t> bytes_{0};
    std::atomic<std::uint64_t> overflows_{0};
};

struct ViewerOptions {
    std::string name = "wake-view";  ///< window title and the prefix of its lines on stdout
    std::string source_label;        ///< what the HUD calls the source (a URI)
    int width = 1280;
    int height = 720;
    CameraState camera;
    /// Headless: no visible window; after_frames frames once the first live set arrived, the
    /// picture goes to this PNG and the viewer returns (0, or 1 if it could not be written).
    std::string screenshot;
    int after_frames = 30;
    double timeout_s = 30.0;  ///< headless: returns 1 if no live set came by then
    bool no_hud = false;
    bool plain = false;
    std::size_t max_particles = 16U << 20U;
};

/// Runs until the window is closed, Q or Esc, `stop` is set (checked every frame), or the
/// screenshot is written. Returns 0, or 1 when there is no display, no GL 3.3 context, a
/// shader does not build, or (headless) no stream or an unwritable PNG; says why on stderr.
/// Status lines on stdout: NAME: connected to …, NAME: connecting…, NAME: fleet of N vessels
/// at tick T, NAME: wrote FILE (…).
int run_viewer(const ViewerOptions& options, MessageSource& source,
               const std::atomic<bool>* stop = nullptr);

}  // namespace wake::render
