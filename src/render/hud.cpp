// The viewer's labels and panels; see hud.hpp.
#include "render/hud.hpp"

#include <imgui.h>

#include <cmath>
#include <cstdio>

namespace wake::render {

const char* const key_help =
    "1  top view\n"
    "2  orbit (drag: turn, scroll: zoom)\n"
    "3  follow a vessel (Tab: the next one)\n"
    "C  follow: chase or bridge wing\n"
    "W  plain white spray\n"
    "H  hide or show the panels\n"
    "K  this list\n"
    "Q or Esc  quit";

namespace {

const char* emitter_names[] = {"ship waves", "bow spray", "stern wash"};

void labels(const BirthsFeed& feed, const CameraView& view, int width, int height) {
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    for (const ViewVessel& v : feed.vessels()) {
        if (!v.has_position) continue;
        const auto at =
            project(view, {v.east_m, v.north_m, std::max(v.length_m * 0.08, 4.0)}, width, height);
        if (!at || at->x < -100.0F || at->y < -40.0F ||
            at->x > static_cast<float>(width) + 100.0F ||
            at->y > static_cast<float>(height) + 40.0F) {
            continue;
        }
        char readout[96];
        if (v.has_speed && v.has_heading) {
            std::snprintf(readout, sizeof readout, "%.1f kn  %03.0f°%s", v.speed_kn, v.heading_deg,
                          v.stale ? "  stale" : "");
        } else {
            std::snprintf(readout, sizeof readout, "%s", v.stale ? "stale" : "");
        }
        const std::string name = v.label();
        const ImU32 color = v.stale ? IM_COL32(190, 190, 190, 255) : IM_COL32(255, 255, 255, 255);
        const ImVec2 p{at->x + 6.0F, at->y - 30.0F};
        draw->AddText({p.x + 1.0F, p.y + 1.0F}, IM_COL32(0, 0, 0, 160), name.c_str());
        draw->AddText(p, color, name.c_str());
        draw->AddText({p.x + 1.0F, p.y + 15.0F}, IM_COL32(0, 0, 0, 160), readout);
        draw->AddText({p.x, p.y + 14.0F}, color, readout);
    }
}

}  // namespace

std::string camera_description(const CameraState& camera, const CameraView& view) {
    std::string s = camera.mode == CameraMode::top            ? "top"
                    : camera.mode == CameraMode::orbit        ? "orbit"
                    : camera.follow_view == FollowView::chase ? "follow, chase"
                                                              : "follow, bridge wing";
    if (view.followed != nullptr) s += ": " + view.followed->label();
    char detail[96] = "";
    if (camera.mode == CameraMode::orbit && view.followed == nullptr) {
        std::snprintf(detail, sizeof detail, ", yaw %.0f°, pitch %.0f°, %.0f m",
                      std::fmod(std::fmod(camera.yaw_deg, 360.0) + 360.0, 360.0), camera.pitch_deg,
                      camera.distance_m);
    } else if (camera.mode == CameraMode::top && camera.top_half_height_m > 0.0) {
        std::snprintf(detail, sizeof detail, ", %.0f m to the top edge", camera.top_half_height_m);
    }
    return s + detail;
}

void draw_hud(const BirthsFeed& feed, const ParticleBuffer& particles, const CameraState& camera,
              const CameraView& view, int width, int height, const HudFigures& f,
              const HudOptions& options) {
    labels(feed, view, width, height);
    if (!f.connected) {
        const char* text = f.connection.empty() ? "connecting…" : f.connection.c_str();
        const ImVec2 size = ImGui::CalcTextSize(text);
        ImGui::GetForegroundDrawList()->AddText(
            {(static_cast<float>(width) - size.x) * 0.5F, static_cast<float>(height) * 0.5F},
            IM_COL32(255, 255, 255, 255), text);
    }
    if (!options.panels) return;
    ImGui::SetNextWindowPos({10.0F, 10.0F}, ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.55F);
    ImGui::Begin("wake", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                     ImGuiWindowFlags_NoNav);
    ImGui::Text("%s  %s", f.source.c_str(), f.connected ? "connected" : f.connection.c_str());
    ImGui::Text("%.1f fps  %.1f ms a frame", f.fps, f.frame_ms);
    ImGui::Text("stream %.2f MB/s, latency %.1f ms, %llu frames, %llu dropped", f.bytes_per_s / 1e6,
                f.latency_ms, static_cast<unsigned long long>(f.frames),
                static_cast<unsigned long long>(f.dropped));
    const auto live = feed.live();
    for (int e = 0; e < client::emitter_count; ++e) {
        ImGui::Text("%-11s %9llu", emitter_names[e],
                    static_cast<unsigned long long>(live[static_cast<std::size_t>(e)]));
    }
    ImGui::Text("on the GPU %zu of %zu", particles.size(), particles.capacity());
    ImGui::Text("camera %s", camera_description(camera, view).c_str());
    ImGui::Separator();
    ImGui::Text("%zu vessels", feed.vessels().size());
    if (ImGui::BeginTable("vessels", 4, ImGuiTableFlags_SizingFixedFit)) {
        std::size_t shown = 0;
        for (const ViewVessel& v : feed.vessels()) {
            if (++shown > 12) break;
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(v.label().c_str());
            ImGui::TableNextColumn();
            if (v.has_speed) {
                ImGui::Text("%.1f kn", v.speed_kn);
            } else {
                ImGui::TextUnformatted("-");
            }
            ImGui::TableNextColumn();
            if (v.has_heading) {
                ImGui::Text("%03.0f°", v.heading_deg);
            } else {
                ImGui::TextUnformatted("-");
            }
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(v.stale ? "stale" : v.emitting ? "under way" : "no wake");
        }
        ImGui::EndTable();
    }
    if (options.keys) {
        ImGui::Separator();
        ImGui::TextUnformatted(key_help);
    } else {
        ImGui::TextDisabled("K: keys");
    }
    ImGui::End();
}

}  // namespace wake::render
