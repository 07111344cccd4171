// The viewer's loop; see viewer.hpp.
#include "render/viewer.hpp"

// GL's declarations are libepoxy's: it comes first, and GLFW brings none of its own.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "raster/image.hpp"
#include "render/births_feed.hpp"
#include "render/hud.hpp"
#include "render/particle_buffer.hpp"
#include "render/renderer.hpp"
#include "render/window.hpp"

namespace wake::render {

void MessageQueue::push(v1::ServerMessage message) {
    const std::lock_guard lock{mutex_};
    if (queue_.size() >= max_queued_) {
        // The viewer is too far behind: it starts again, from a live set.
        queue_.clear();
        ++connection_;
        live_set_wanted_ = true;
        ++overflows_;
        return;
    }
    bytes_ += message.ByteSizeLong();
    queue_.push_back({connection_, std::chrono::steady_clock::now(), std::move(message)});
}

bool MessageQueue::take_live_set_request() {
    const std::lock_guard lock{mutex_};
    return std::exchange(live_set_wanted_, false);
}

void MessageQueue::take(std::vector<Incoming>& out) {
    const std::lock_guard lock{mutex_};
    for (Incoming& in : queue_) out.push_back(std::move(in));
    queue_.clear();
}

namespace {

using Clock = std::chrono::steady_clock;

struct Input {
    CameraState* camera = nullptr;
    const BirthsFeed* feed = nullptr;
    bool plain = false;
    bool panels = true;
    bool keys = false;
    bool dragging = false;
    double last_x = 0.0;
    double last_y = 0.0;
};

void next_followed(CameraState& camera, const BirthsFeed& feed) {
    const auto& vessels = feed.vessels();
    std::size_t at = 0;
    for (std::size_t i = 0; i < vessels.size(); ++i) {
        if (vessels[i].key == camera.follow_key) at = i + 1;
    }
    for (std::size_t k = 0; k < vessels.size(); ++k) {
        const auto& v = vessels[(at + k) % vessels.size()];
        if (v.has_position) {
            camera.follow_key = v.key;
            return;
        }
    }
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    auto& camera = *in.camera;
    switch (key) {
        case GLFW_KEY_1:
            camera.mode = CameraMode::top;
            break;
        case GLFW_KEY_2:
            camera.mode = CameraMode::orbit;
            break;
        case GLFW_KEY_3:
            camera.mode = CameraMode::follow;
            break;
        case GLFW_KEY_TAB:
            camera.mode = CameraMode::follow;
            next_followed(camera, *in.feed);
            break;
        case GLFW_KEY_C:
            camera.follow_view =
                camera.follow_view == FollowView::chase ? FollowView::wing : FollowView::chase;
            break;
        case GLFW_KEY_W:
            in.plain = !in.plain;
            break;
        case GLFW_KEY_H:
            in.panels = !in.panels;
            break;
        case GLFW_KEY_K:
            in.keys = !in.keys;
            break;
        case GLFW_KEY_Q:
        case GLFW_KEY_ESCAPE:
            glfwSetWindowShouldClose(w, GLFW_TRUE);
            break;
        default:
            break;
    }
}

void on_scroll(GLFWwindow* w, double, double dy) {
    if (ImGui::GetIO().WantCaptureMouse) return;
    auto& camera = *static_cast<Input*>(glfwGetWindowUserPointer(w))->camera;
    const double f = std::pow(0.85, dy);
    camera.distance_m = std::clamp(camera.distance_m * f, 20.0, 20000.0);
    if (camera.top_half_height_m <= 0.0) camera.top_half_height_m = 400.0;
    camera.top_half_height_m = std::clamp(camera.top_half_height_m * f, 10.0, 20000.0);
}

void on_button(GLFWwindow* w, int button, int action, int) {
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    // The drag starts where the last cursor event put the pointer: asking GLFW for the pointer
    // now would give where it is after every event of this poll (a quick drag would be lost).
    in.dragging = action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse;
}

void on_cursor(GLFWwindow* w, double x, double y) {
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (in.dragging) {
        auto& camera = *in.camera;
        camera.yaw_deg += (x - in.last_x) * 0.3;
        camera.pitch_deg = std::clamp(camera.pitch_deg + (y - in.last_y) * 0.2, 3.0, 89.0);
    }
    in.last_x = x;
    in.last_y = y;
}

}  // namespace

int run_viewer(const ViewerOptions& o, MessageSource& reader, const std::atomic<bool>* stop) {
    const int width = o.width;
    const int height = o.height;
    const bool headless = !o.screenshot.empty();
    const std::string& screenshot = o.screenshot;
    const int after_frames = o.after_frames;
    const double timeout_s = o.timeout_s;
    const bool no_hud = o.no_hud;
    const bool plain = o.plain;
    const std::size_t max_particles = o.max_particles;
    CameraState camera_state = o.camera;
    CameraState* camera = &camera_state;
    const common::SetupResult<GLFWwindow*> opened =
        open_gl_window(width, height, o.name.c_str(), !headless);
    if (!opened) {
        std::cerr << o.name << ": " << opened.error().message << '\n';
        return 1;
    }
    GLFWwindow* window = *opened;
    glfwSwapInterval(headless ? 0 : 1);

    int status = 0;
    {
        Renderer renderer;
        ParticleBuffer particles{max_particles};
        common::SetupResult<> ready = renderer.ready();
        if (ready) ready = particles.ready();
        if (!ready) {
            std::cerr << o.name << ": a shader did not build: " << ready.error().message << '\n';
            close_gl_window(window);
            return 1;
        }
        std::unique_ptr<OffscreenTarget> target;
        if (headless) target = std::make_unique<OffscreenTarget>(width, height);

        BirthsFeed feed;
        Input input{&*camera, &feed, plain, !no_hud, false};
        glfwSetWindowUserPointer(window, &input);
        if (!headless) {
            // Before ImGui's backend, which installs its own and calls these after them.
            glfwSetKeyCallback(window, on_key);
            glfwSetScrollCallback(window, on_scroll);
            glfwSetMouseButtonCallback(window, on_button);
            glfwSetCursorPosCallback(window, on_cursor);
        }
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui_ImplGlfw_InitForOpenGL(window, !headless);
        ImGui_ImplOpenGL3_Init("#version 330 core");

        std::vector<Incoming> incoming;
        std::uint64_t connection = 0;
        Clock::time_point newest_arrival{};
        std::uint64_t frames_taken = 0;
        std::uint64_t dropped = 0;
        int frames_after = -1;  // headless: frames drawn since the particles arrived
        const Clock::time_point started = Clock::now();
        Clock::time_point last_frame = started;
        double fps = 0.0;
        double frame_ms = 0.0;
        std::uint64_t bytes_then = 0;
        Clock::time_point rate_then = started;
        double bytes_per_s = 0.0;
        HudFigures figures;
        figures.source = o.source_label;
        // What changes, one line each on stdout, for scripts and tests: the connection's state
        // and the fleet's size.
        bool said_connected = false;
        std::size_t said_vessels = 0;
        bool said_any = false;
        std::string said_camera;

        while (glfwWindowShouldClose(window) == GLFW_FALSE && !(stop != nullptr && stop->load())) {
            glfwPollEvents();
            incoming.clear();
            reader.take(incoming);
            for (Incoming& in : incoming) {
                if (in.connection != connection) {
                    // A new connection: what the old one drew goes; its first births frame is
                    // a live set.
                    feed.reset();
                    connection = in.connection;
                    said_vessels = 0;
                }
                if (in.message.has_fleet()) feed.take(in.message.fleet());
                if (in.message.has_births()) {
                    const auto outcome = feed.take(in.message.births());
                    if (outcome == BirthsFeed::Outcome::out_of_step ||
                        outcome == BirthsFeed::Outcome::bad_message) {
                        ++dropped;
                    } else {
                        ++frames_taken;
                        newest_arrival = in.arrived;
                    }
                }
            }
            const auto tick = static_cast<std::uint32_t>(feed.tick());
            if (feed.generations_changed()) {
                particles.set_generations(feed.generations());
                feed.clear_generations_changed();
            }
            const auto live = feed.live();
            particles.append(feed.pending(), tick, live[0] + live[1] + live[2]);
            feed.pending().clear();

            const Clock::time_point now = Clock::now();
            DrawOptions options;
            options.tick = tick;
            options.step_s = static_cast<float>(feed.step_s());
            options.plain_spray = input.plain;
            if (!headless && frames_taken > 0) {
                // Between ticks, particles move on with the clock (up to one tick ahead).
                const double since = std::chrono::duration<double>(now - newest_arrival).count();
                options.frac = static_cast<float>(std::clamp(since / feed.step_s(), 0.0, 0.999));
            }
            int w = width;
            int h = height;
            if (!headless) glfwGetFramebufferSize(window, &w, &h);
            const CameraView view = camera_view(*camera, feed.vessels(), w, h);
            if (target) target->bind();
            renderer.draw(feed.vessels(), particles, view, w, h, options);

            const double dt = std::chrono::duration<double>(now - last_frame).count();
            last_frame = now;
            if (dt > 0.0) {
                frame_ms = frame_ms == 0.0 ? dt * 1000.0 : 0.9 * frame_ms + 0.1 * dt * 1000.0;
                fps = 1000.0 / frame_ms;
            }
            if (now - rate_then >= std::chrono::seconds{1}) {
                const std::uint64_t b = reader.bytes_received();
                bytes_per_s = static_cast<double>(b - bytes_then) /
                              std::chrono::duration<double>(now - rate_then).count();
                bytes_then = b;
                rate_then = now;
            }
            figures.connected = reader.connected();
            figures.connection = reader.state();
            if (!said_any || figures.connected != said_connected) {
                std::cout << o.name << ": " << (figures.connected ? "connected to " : "")
                          << (figures.connected ? figures.source : figures.connection) << std::endl;
                said_connected = figures.connected;
                said_any = true;
            }
            if (feed.in_step() && feed.vessels().size() != said_vessels) {
                said_vessels = feed.vessels().size();
                std::cout << o.name << ": fleet of " << said_vessels << " vessels at tick "
                          << feed.tick() << std::endl;
            }
            // Said once a drag is over, not at every step of it.
            if (const std::string c = camera_description(*camera, view);
                c != said_camera && !input.dragging) {
                said_camera = c;
                std::cout << o.name << ": camera " << c << std::endl;
            }
            figures.fps = fps;
            figures.frame_ms = frame_ms;
            figures.bytes_per_s = bytes_per_s;
            figures.latency_ms =
                frames_taken > 0
                    ? std::chrono::duration<double, std::milli>(now - newest_arrival).count()
                    : 0.0;
            figures.frames = frames_taken;
            figures.dropped = dropped + reader.overflows();
            if (!no_hud) {
                ImGui_ImplOpenGL3_NewFrame();
                ImGui_ImplGlfw_NewFrame();
                ImGui::GetIO().DisplaySize = {static_cast<float>(w), static_cast<float>(h)};
                ImGui::NewFrame();
                draw_hud(feed, particles, *camera, view, w, h, figures, {input.panels, input.keys});
                ImGui::Render();
                ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            }

            if (headless) {
                if (feed.in_step() && frames_after < 0) frames_after = 0;
                if (frames_after >= 0 && ++frames_after >= after_frames) {
                    const std::vector<std::uint8_t> rgb = target->read_rgb();
                    if (!raster::write_rgb_png(screenshot, rgb, width, height)) {
                        std::cerr << o.name << ": cannot write " << screenshot << '\n';
                        status = 1;
                    } else {
                        std::cout << o.name << ": wrote " << screenshot << " (" << width << 'x'
                                  << height << ", tick " << feed.tick() << ", "
                                  << feed.vessels().size() << " vessels, " << particles.size()
                                  << " particles on the GPU)" << std::endl;
                    }
                    break;
                }
                if (std::chrono::duration<double>(now - started).count() > timeout_s) {
                    std::cerr << o.name << ": no births stream from " << o.source_label
                              << " within " << timeout_s << " s (" << reader.state() << ")\n";
                    status = 1;
                    break;
                }
            } else {
                glfwSwapBuffers(window);
            }
        }
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    close_gl_window(window);
    return status;
}

}  // namespace wake::render
