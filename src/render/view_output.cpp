// The daemon's own view as an output; see view_output.hpp.
#include "render/view_output.hpp"

#include "stream/births_encoder.hpp"
#include "stream/encoder.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::render {

namespace {

class ViewOutput final : public stream::Output {
public:
    ViewOutput(std::string uri, MessageQueue& queue, const std::atomic<bool>& closed)
        : uri_(std::move(uri)), queue_(queue), closed_(closed) {}
    [[nodiscard]] common::SetupResult<> start() override { return {}; }
    void stop() noexcept override { stopped_ = true; }
    [[nodiscard]] std::string bound_uri() const override { return uri_; }
    [[nodiscard]] bool active() const noexcept override {
        return !stopped_ && !closed_.load(std::memory_order_relaxed);
    }
    [[nodiscard]] stream::SnapshotContent publish_fleet(const stream::Snapshot& snap) override {
        // Births every tick, and a live set when the view starts or lost some (its queue
        // overflowed); nothing at all before the origin, or once the window is gone.
        taking_ = active() && snap.has_fleet_parts;
        live_set_ = taking_ && queue_.take_live_set_request();
        return {.positions = false,
                .births = taking_,
                .live_sets = live_set_,
                .births_encodings = {},
                .live_set_every = 0,
                .live_parts = false};
    }
    void publish_particles(const stream::Snapshot& snap) override {
        if (!taking_) return;
        v1::ServerMessage fleet;
        v1::ServerMessage births;
        stream::encode_fleet_state(snap, {}, *fleet.mutable_fleet());
        stream::encode_births_frame(snap, {}, {stream::Encoding::float32, 0.0F}, live_set_,
                                    *births.mutable_births());
        queue_.push(std::move(fleet));
        queue_.push(std::move(births));
    }

private:
    std::string uri_;
    MessageQueue& queue_;
    const std::atomic<bool>& closed_;
    bool stopped_ = false;
    bool taking_ = false;    // this tick's
    bool live_set_ = false;  // this tick's births are a live set
};

}  // namespace

common::SetupResult<> ViewOutputKind::check_uri(std::string_view uri) const {
    if (uri != "view:") return common::SetupError{"expected view:"};
    return {};
}

common::SetupResult<std::shared_ptr<const stream::OutputOptions>> ViewOutputKind::read_options(
    config::TableReader* /*table*/) const {
    // The view's options are waked's --view-* flags.
    return std::shared_ptr<const stream::OutputOptions>{std::make_shared<stream::OutputOptions>()};
}

std::unique_ptr<stream::Output> ViewOutputKind::make(const std::string& uri,
                                                     const stream::OutputOptions& /*options*/,
                                                     stream::OutputContext /*context*/) const {
    return std::make_unique<ViewOutput>(uri, queue_, closed_);
}

}  // namespace wake::render
