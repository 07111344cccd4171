// wake-model-replay: the golden check of the model itself. Plays a scenario through the model
// exactly as wake-snapshot does (wake::snapshot::run: the scenario's ground truth fed to the
// fleet every tick) and, at each checkpoint, writes what every vessel and emitter holds as
// plain text lines, so any change to the model's output shows up as a readable golden diff.
//
//   wake-model-replay SCENARIO.toml [--classes FILE] [--seed N] [--rate HZ] [--at T1,T2,...]
//                     [--golden FILE.chk | --regold FILE.chk]
//
// Without --golden or --regold the text goes to stdout. Exit status: 0 the same (or written),
// 1 different from the golden (the new text is left in FILE.chk.actual), 2 nothing to compare
// (bad command line, a scenario or class file that does not load, a golden that cannot be read
// or written). docs/replay.md, "The model's goldens", says what is pinned and how to regold.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "model/fleet.hpp"
#include "model/vessel_class.hpp"
#include "snapshot.hpp"

namespace {

constexpr int exit_different = 1;
constexpr int exit_unusable = 2;

/// `value` with `decimals` places, "%.*f" but never "-0.00": a particle a hair either side of
/// zero must not flip the golden.
std::string fixed(double value, int decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    std::string s{text};
    if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
    return s;
}

/// min / mean / max of one coordinate over a store's live particles.
struct Spread {
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
    double sum = 0.0;

    void add(double v) noexcept {
        min = std::min(min, v);
        max = std::max(max, v);
        sum += v;
    }
};

void append_line(std::string& out, const std::string& line) {
    out += line;
    out += '\n';
}

/// One checkpoint: the tick, then per vessel its pose and, per emitter, its counters and where
/// its live particles are in the vessel's current frame (along = x forward, lateral = y port).
std::string checkpoint_text(const wake::model::Fleet& fleet) {
    namespace model = wake::model;
    std::string out;
    append_line(out,
                "t=" + fixed(fleet.time_s(), 3) + " tick=" + std::to_string(fleet.tick_count()));
    const double dt_s = fleet.clock().dt_s();
    for (const auto& wv : fleet.vessels()) {
        const model::Vessel& v = wv->vessel();
        const model::Pose& pose = v.pose();
        const std::string& key = v.key();
        append_line(out, key + " pose east=" + fixed(pose.east_m, 3) +
                             " north=" + fixed(pose.north_m, 3) +
                             " heading_deg=" + fixed(pose.heading_rad / model::deg_to_rad, 3) +
                             " speed_kn=" + fixed(v.speed_mps() / model::knot_mps, 3));
        for (int e = 0; e < model::emitter_count; ++e) {
            const auto emitter = static_cast<model::Emitter>(e);
            const model::ParticleStore& s = wv->store(emitter);
            Spread along;
            Spread lateral;
            Spread z;
            double age_sum_s = 0.0;
            std::uint64_t count = 0;
            const std::uint32_t tick = fleet.tick_count();
            s.for_each_live(tick, [&](const model::Particle& p) {
                const model::Particle::Position at = p.at(tick, static_cast<float>(dt_s));
                const model::BodyVec b =
                    pose.to_body({static_cast<double>(at.x), static_cast<double>(at.y),
                                  static_cast<double>(at.z)});
                along.add(b.x);
                lateral.add(b.y);
                z.add(b.z);
                age_sum_s += static_cast<double>(tick - p.birth_tick) * dt_s;
                ++count;
            });
            const auto n = static_cast<double>(count);
            const std::string prefix = key + " " + model::emitter_name(emitter);
            append_line(out, prefix + " live=" + std::to_string(s.live()) +
                                 " spawned=" + std::to_string(s.spawned()) +
                                 " refused=" + std::to_string(s.refused()) + " age_mean_s=" +
                                 (count == 0 ? std::string{"-"} : fixed(age_sum_s / n, 2)));
            const auto spread_line = [&](const char* axis, const Spread& a) {
                append_line(out, prefix + " " + axis +
                                     (count == 0 ? std::string{" min=- mean=- max=-"}
                                                 : " min=" + fixed(a.min, 2) +
                                                       " mean=" + fixed(a.sum / n, 2) +
                                                       " max=" + fixed(a.max, 2)));
            };
            spread_line("along  ", along);
            spread_line("lateral", lateral);
            spread_line("z      ", z);
        }
    }
    return out;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in{text};
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// The first line (1-based) where the texts differ, with both versions; nullopt if equal.
struct Difference {
    std::size_t line = 0;
    std::optional<std::string> golden;
    std::optional<std::string> now;
};
std::optional<Difference> first_difference(const std::string& golden, const std::string& now) {
    if (golden == now) return std::nullopt;
    const auto g = lines_of(golden);
    const auto a = lines_of(now);
    std::size_t i = 0;
    while (i < g.size() && i < a.size() && g[i] == a[i]) ++i;
    Difference d{i + 1, std::nullopt, std::nullopt};
    if (i < g.size()) d.golden = g[i];
    if (i < a.size()) d.now = a[i];
    if (!d.golden && !d.now) d.now = "(the same lines; only the final newline differs)";
    return d;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Plays a scenario through the wake model and prints, compares or rewrites the "
        "golden text of its checkpoints"};
    std::string scenario_file;
    std::string classes_file;
    std::uint64_t seed = 1;
    double rate_hz = 60.0;
    // The scenario format holds no checkpoints (its loader rejects unknown keys), so they come
    // from the command line: tests/replay/CMakeLists.txt gives each scenario its own.
    std::vector<double> at_s{1.0, 5.0, 10.0};
    std::string golden;
    std::string regold;
    app.add_option("scenario", scenario_file, "scenario TOML")->required();
    app.add_option("--classes", classes_file, "vessel-class TOML overriding the built-in classes");
    app.add_option("--seed", seed, "RNG seed")->capture_default_str();
    app.add_option("--rate", rate_hz, "fixed tick rate in Hz")
        ->check(CLI::Range(1.0, 1000.0))
        ->capture_default_str();
    app.add_option("--at", at_s, "checkpoints in simulated seconds, increasing: T1,T2,...")
        ->delimiter(',')
        ->check(CLI::Range(0.0, 86400.0))
        ->capture_default_str();
    auto* golden_opt = app.add_option("--golden", golden, "compare with this .chk");
    app.add_option("--regold", regold, "rewrite this .chk")->excludes(golden_opt);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : exit_unusable;
    }

    // Each checkpoint is a whole tick, after it; two that round to the same tick are a typo.
    std::vector<std::uint32_t> at_ticks;
    for (const double t : at_s) {
        const long long tick = std::llround(t * rate_hz);
        if (tick < 1 || (!at_ticks.empty() && tick <= at_ticks.back())) {
            std::cerr << "wake-model-replay: --at: checkpoints must be at least one tick and "
                         "increasing, tick by tick (at "
                      << rate_hz << " Hz)\n";
            return exit_unusable;
        }
        at_ticks.push_back(static_cast<std::uint32_t>(tick));
    }

    auto loaded = wake::config::load_classes_and_scenario(classes_file, scenario_file);
    if (!loaded) {
        std::cerr << loaded.error().message << '\n';
        return exit_unusable;
    }
    const std::vector<wake::model::VesselClass>& classes = loaded->classes;
    const wake::model::Scenario& scenario = loaded->scenario;

    // The header names everything the text depends on besides the model, so a golden made
    // with other arguments differs on line 1 and says why. Paths are left out: they differ
    // from tree to tree.
    std::string text =
        "# wake-model-replay: scenario " + scenario.name + ", classes " +
        (classes_file.empty() ? std::string{"built-in"}
                              : std::filesystem::path{classes_file}.filename().string()) +
        ", seed " + std::to_string(seed) + ", " + fixed(rate_hz, 3) + " Hz\n# checkpoints at";
    for (std::size_t i = 0; i < at_ticks.size(); ++i) {
        text += (i == 0 ? " " : ", ") + fixed(static_cast<double>(at_ticks[i]) / rate_hz, 3);
    }
    text += " s\n";
    std::size_t next = 0;
    const wake::snapshot::TickObserver on_tick = [&](const wake::model::Fleet& fleet) {
        if (next < at_ticks.size() && fleet.tick_count() == at_ticks[next]) {
            text += '\n';
            text += checkpoint_text(fleet);
            ++next;
        }
    };
    const double seconds = static_cast<double>(at_ticks.back()) / rate_hz;
    (void)wake::snapshot::run(scenario, classes, seconds, seed, wake::model::SimClock{rate_hz},
                              on_tick);
    if (next != at_ticks.size()) {
        std::cerr << "wake-model-replay: the run ended before checkpoint tick " << at_ticks[next]
                  << "\n";
        return exit_unusable;
    }

    if (!regold.empty()) {
        std::ofstream out{regold, std::ios::binary};
        out << text;
        if (!out.flush()) {
            std::cerr << "wake-model-replay: cannot write " << regold << "\n";
            return exit_unusable;
        }
        std::cout << "rewrote " << regold << "\n";
        return 0;
    }
    if (golden.empty()) {
        std::cout << text;
        return 0;
    }
    std::ifstream in{golden, std::ios::binary};
    if (!in) {
        std::cerr << "wake-model-replay: cannot read " << golden
                  << " (a new scenario? build the regold-model target)\n";
        return exit_unusable;
    }
    const std::string expected{std::istreambuf_iterator<char>{in}, {}};
    const std::string actual_file = golden + ".actual";
    const auto difference = first_difference(expected, text);
    if (!difference) {
        std::error_code ignored;
        std::filesystem::remove(actual_file, ignored);  // a stale one from an earlier failure
        std::cout << scenario_file << ": the model matches " << golden << "\n";
        return 0;
    }
    std::ofstream{actual_file, std::ios::binary} << text;
    std::cerr << golden << ":" << difference->line << ": the model's output differs\n"
              << "  golden: " << difference->golden.value_or("(end of file)") << "\n"
              << "  now:    " << difference->now.value_or("(end of output)") << "\n"
              << "all of the new output is in " << actual_file
              << " (if the change is intended, build the regold-model target and say in the "
                 "commit why the golden changed)\n";
    return exit_different;
}
