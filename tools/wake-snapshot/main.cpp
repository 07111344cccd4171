// wake-snapshot: runs a scenario headless through the wake model and writes what it made:
// a top-view PNG (the analogue of the paper's Fig. 7), a side view, a CSV of every live
// particle, and one JSON summary line on stdout.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "common/picture_size.hpp"
#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "raster/views.hpp"
#include "snapshot.hpp"
#include "version/version.hpp"

/// The largest side of a picture the CPU rasteriser draws (its memory: 16384² × 3 bytes).
constexpr int max_picture_side = 16384;

int main(int argc, char** argv) {
    CLI::App app{
        "Runs a wake scenario headless and writes pictures, a particle dump and a summary"};
    app.set_version_flag("--version", wake::version::line("wake-snapshot"));
    std::string scenario_file;
    std::string classes_file;
    double seconds = 30.0;
    std::uint64_t seed = 1;
    double rate_hz = 60.0;
    std::string png;
    std::string side_png;
    std::string dump;
    std::string size = "1600x1000";
    app.add_option("--scenario", scenario_file, "scenario TOML (config/scenarios/)")->required();
    app.add_option("--classes", classes_file, "vessel-class TOML overriding the built-in classes");
    app.add_option("--seconds", seconds, "simulated seconds to run")
        ->check(CLI::Range(0.0, 86400.0));
    app.add_option("--seed", seed, "RNG seed; the same seed gives identical particles");
    app.add_option("--rate", rate_hz, "fixed tick rate in Hz")->check(CLI::Range(1.0, 1000.0));
    app.add_option("--png", png, "top-view PNG to write");
    app.add_option("--side-png", side_png, "side-view PNG to write");
    app.add_option("--dump", dump, "CSV of live particles: vessel,emitter,x_m,y_m,z_m,age_s");
    app.add_option("--size", size, "picture size WxH")->check([](const std::string& s) {
        return wake::common::picture_size_problem(s, max_picture_side);
    });
    CLI11_PARSE(app, argc, argv);
    const auto [width, height] = *wake::common::parse_picture_size(size, max_picture_side);

    auto loaded = wake::config::load_classes_and_scenario(classes_file, scenario_file);
    if (!loaded) {
        std::cerr << loaded.error().message << '\n';
        return 2;
    }
    const std::vector<wake::model::VesselClass>& classes = loaded->classes;
    const wake::model::Scenario& scenario = loaded->scenario;

    const wake::model::Fleet fleet =
        wake::snapshot::run(scenario, classes, seconds, seed, wake::model::SimClock{rate_hz});

    if (!png.empty() || !side_png.empty()) {
        const wake::raster::Scene scene = wake::snapshot::scene_of(fleet);
        const wake::raster::ViewBox box = wake::raster::fit_view(scene, width, height);
        if (!png.empty() &&
            !wake::raster::render_top_view(scene, width, height, box).write_png(png)) {
            std::cerr << "wake-snapshot: cannot write " << png << '\n';
            return 1;
        }
        if (!side_png.empty() &&
            !wake::raster::render_side_view(scene, width, height / 2, box).write_png(side_png)) {
            std::cerr << "wake-snapshot: cannot write " << side_png << '\n';
            return 1;
        }
    }
    if (!dump.empty()) {
        std::ofstream out{dump, std::ios::binary};
        wake::snapshot::write_csv(fleet, out);
        if (!out) {
            std::cerr << "wake-snapshot: cannot write " << dump << '\n';
            return 1;
        }
    }
    std::cout << wake::snapshot::summary_json(scenario, fleet, seed) << '\n';
    return 0;
}
