// wake-view: the render client. Subscribes to a waked stream in births mode, keeps every
// particle on the GPU from its birth and draws the fleet and its wakes (src/render), in a
// window, or headless into a PNG for scripts and tests (--screenshot, under Xvfb where there is
// no display).
// GL's declarations are libepoxy's: it comes first, and GLFW brings none of its own.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/births_feed.hpp"
#include "render/camera.hpp"
#include "render/hud.hpp"
#include "render/particle_buffer.hpp"
#include "render/renderer.hpp"
#include "render/window.hpp"
#include "stream_reader.hpp"

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t stop_requested = 0;
void on_signal(int) {
    stop_requested = 1;
}

struct Input {
    wake::render::CameraState* camera = nullptr;
    const wake::render::BirthsFeed* feed = nullptr;
    bool plain = false;
    bool panels = true;
    bool keys = false;
    bool dragging = false;
    double last_x = 0.0;
    double last_y = 0.0;
};

void next_followed(wake::render::CameraState& camera, const wake::render::BirthsFeed& feed) {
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
            camera.mode = wake::render::CameraMode::top;
            break;
        case GLFW_KEY_2:
            camera.mode = wake::render::CameraMode::orbit;
            break;
        case GLFW_KEY_3:
            camera.mode = wake::render::CameraMode::follow;
            break;
        case GLFW_KEY_TAB:
            camera.mode = wake::render::CameraMode::follow;
            next_followed(camera, *in.feed);
            break;
        case GLFW_KEY_C:
            camera.follow_view = camera.follow_view == wake::render::FollowView::chase
                                     ? wake::render::FollowView::wing
                                     : wake::render::FollowView::chase;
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
    in.dragging = action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse;
    glfwGetCursorPos(w, &in.last_x, &in.last_y);
}

void on_cursor(GLFWwindow* w, double x, double y) {
    auto& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (!in.dragging) return;
    auto& camera = *in.camera;
    camera.yaw_deg += (x - in.last_x) * 0.3;
    camera.pitch_deg = std::clamp(camera.pitch_deg + (y - in.last_y) * 0.2, 3.0, 89.0);
    in.last_x = x;
    in.last_y = y;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Draws the fleet and its wakes from a waked stream (births mode)"};
    app.footer(std::string{"Keys:\n"} + wake::render::key_help);
    std::string uri_text = "tcp://127.0.0.1:7878";
    std::string screenshot;
    int after_frames = 30;
    std::string camera_text = "top";
    std::string size = "1280x720";
    float resolution_m = 0.02F;
    double timeout_s = 30.0;
    bool no_hud = false;
    bool plain = false;
    double top_half_m = 0.0;
    std::size_t max_particles = 16U << 20U;
    app.add_option("uri", uri_text, "the daemon's stream")->capture_default_str();
    app.add_option("--screenshot", screenshot,
                   "render headless (no window shown), write this PNG and exit");
    app.add_option("--after-frames", after_frames,
                   "with --screenshot: frames drawn once the fleet's particles arrived")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    app.add_option("--camera", camera_text, "top, orbit, follow or follow:KEY")
        ->capture_default_str();
    app.add_option("--size", size, "window or picture size, WxH")->capture_default_str();
    app.add_option("--top-half-m", top_half_m,
                   "top view: half the picture's height in metres (0: fit the fleet)");
    app.add_option("--resolution", resolution_m,
                   "births' position quantum in metres (0: exact float32 launch states)")
        ->capture_default_str();
    app.add_option("--timeout", timeout_s,
                   "with --screenshot: seconds to wait for the stream before giving up")
        ->capture_default_str();
    app.add_option("--max-particles", max_particles, "particles the GPU holds at most")
        ->capture_default_str();
    app.add_flag("--no-hud", no_hud, "no labels or panels (pictures to compare)");
    app.add_flag("--plain", plain, "every particle white (W toggles)");
    CLI11_PARSE(app, argc, argv);

    int width = 0;
    int height = 0;
    if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 ||
        width > 8192 || height > 8192) {
        std::cerr << "wake-view: --size: expected WxH between 16x16 and 8192x8192, got '" << size
                  << "'\n";
        return 2;
    }
    std::optional<wake::render::CameraState> camera = wake::render::parse_camera(camera_text);
    if (!camera) {
        std::cerr << "wake-view: --camera: expected top, orbit, follow or follow:KEY, got '"
                  << camera_text << "'\n";
        return 2;
    }
    camera->top_half_height_m = top_half_m;
    const wake::stream::ParsedStreamUri parsed = wake::stream::parse_stream_uri(uri_text);
    if (!parsed.uri) {
        std::cerr << "wake-view: " << parsed.error << '\n';
        return 2;
    }
    const bool headless = !screenshot.empty();

    std::string why;
    GLFWwindow* window = wake::render::open_gl_window(width, height, "wake-view", !headless, why);
    if (window == nullptr) {
        std::cerr << "wake-view: " << why << '\n';
        return 1;
    }
    glfwSwapInterval(headless ? 0 : 1);

    int status = 0;
    {
        wake::render::Renderer renderer;
        wake::render::ParticleBuffer particles{max_particles};
        if (!renderer.ok(&why) || !particles.ok(&why)) {
            std::cerr << "wake-view: a shader did not build: " << why << '\n';
            wake::render::close_gl_window(window);
            return 1;
        }
        std::unique_ptr<wake::render::OffscreenTarget> target;
        if (headless) target = std::make_unique<wake::render::OffscreenTarget>(width, height);

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui_ImplGlfw_InitForOpenGL(window, !headless);
        ImGui_ImplOpenGL3_Init("#version 330 core");

        wake::render::BirthsFeed feed;
        Input input{&*camera, &feed, plain, !no_hud, false};
        glfwSetWindowUserPointer(window, &input);
        if (!headless) {
            glfwSetKeyCallback(window, on_key);
            glfwSetScrollCallback(window, on_scroll);
            glfwSetMouseButtonCallback(window, on_button);
            glfwSetCursorPosCallback(window, on_cursor);
        }

        wake::view::StreamReader reader{*parsed.uri, {resolution_m, 600}};
        std::vector<wake::view::Incoming> incoming;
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
        wake::render::HudFigures figures;
        figures.source = parsed.uri->to_string();
        // What changes, one line each on stdout, for scripts and tests: the connection's state
        // and the fleet's size.
        bool said_connected = false;
        std::size_t said_vessels = 0;
        bool said_any = false;

        std::signal(SIGTERM, on_signal);
        std::signal(SIGINT, on_signal);
        while (glfwWindowShouldClose(window) == GLFW_FALSE && stop_requested == 0) {
            glfwPollEvents();
            incoming.clear();
            reader.take(incoming);
            for (wake::view::Incoming& in : incoming) {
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
                    if (outcome == wake::render::BirthsFeed::Outcome::out_of_step ||
                        outcome == wake::render::BirthsFeed::Outcome::bad_message) {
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
            wake::render::DrawOptions options;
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
            const wake::render::CameraView view =
                wake::render::camera_view(*camera, feed.vessels(), w, h);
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
                std::cout << "wake-view: " << (figures.connected ? "connected to " : "")
                          << (figures.connected ? figures.source : figures.connection) << std::endl;
                said_connected = figures.connected;
                said_any = true;
            }
            if (feed.in_step() && feed.vessels().size() != said_vessels) {
                said_vessels = feed.vessels().size();
                std::cout << "wake-view: fleet of " << said_vessels << " vessels at tick "
                          << feed.tick() << std::endl;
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
                wake::render::draw_hud(feed, particles, *camera, view, w, h, figures,
                                       {input.panels, input.keys});
                ImGui::Render();
                ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            }

            if (headless) {
                if (feed.in_step() && frames_after < 0) frames_after = 0;
                if (frames_after >= 0 && ++frames_after >= after_frames) {
                    const std::vector<std::uint8_t> rgb = target->read_rgb();
                    if (!wake::render::write_png(screenshot, rgb, width, height)) {
                        std::cerr << "wake-view: cannot write " << screenshot << '\n';
                        status = 1;
                    } else {
                        std::cout << "wake-view: wrote " << screenshot << " (" << width << 'x'
                                  << height << ", tick " << feed.tick() << ", "
                                  << feed.vessels().size() << " vessels, " << particles.size()
                                  << " particles on the GPU)" << std::endl;
                    }
                    break;
                }
                if (std::chrono::duration<double>(now - started).count() > timeout_s) {
                    std::cerr << "wake-view: no births stream from " << parsed.uri->to_string()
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
    wake::render::close_gl_window(window);
    return status;
}
