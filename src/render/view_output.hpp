// The daemon's own view as an output (`view:`): each tick's FleetState and BirthsFrame (FLOAT32
// launch states), as a births subscriber would get them, into the queue the view draws from on
// the main thread, without a socket. Nothing goes to it before the world frame has its origin.
#pragma once

#include <atomic>

#include "render/viewer.hpp"
#include "stream/output_kind.hpp"

namespace wake::render {

/// `view:`, the kind waked registers when it opens its view: its outputs push into `queue`
/// until `closed` is set (the window gone), from the tick's thread.
class ViewOutputKind final : public stream::OutputKind {
public:
    ViewOutputKind(MessageQueue& queue, const std::atomic<bool>& closed)
        : queue_(queue), closed_(closed) {}
    [[nodiscard]] std::string_view scheme() const noexcept override { return "view"; }
    [[nodiscard]] std::string_view form() const noexcept override { return "view:"; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override;
    [[nodiscard]] common::SetupResult<std::shared_ptr<const stream::OutputOptions>> read_options(
        config::TableReader* table) const override;
    [[nodiscard]] std::unique_ptr<stream::Output> make(
        const std::string& uri, const stream::OutputOptions& options,
        stream::OutputContext context) const override;

private:
    MessageQueue& queue_;
    const std::atomic<bool>& closed_;
};

}  // namespace wake::render
