// wake-snapshot end to end: the real binary on the harbour scenario. Checks that need no
// golden image: every vessel shows bow spray, stern wash and the ship-wave V in the top view,
// the wake lies behind each vessel, the CSV matches the summary, runs are reproducible, and
// the measured V half-angle is the Kelvin angle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <stb_image.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const std::string snapshot_bin = WAKE_SNAPSHOT_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;

fs::path work_dir() {
    const fs::path d =
        fs::temp_directory_path() / ("wake-snapshot-test-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

// The pictures and tables go once every test has run, unless WAKE_KEEP_TEST_FILES is set (to
// look at them).
class RemoveWorkDir final : public ::testing::Environment {
public:
    void TearDown() override {
        if (std::getenv("WAKE_KEEP_TEST_FILES") != nullptr) return;
        std::error_code ec;
        fs::remove_all(
            fs::temp_directory_path() / ("wake-snapshot-test-" + std::to_string(::getpid())), ec);
    }
};
[[maybe_unused]] ::testing::Environment* const remove_work_dir =
    ::testing::AddGlobalTestEnvironment(new RemoveWorkDir);

std::string slurp(const fs::path& p) {
    std::ifstream in{p, std::ios::binary};
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

struct SnapshotRun {
    int status = -1;
    nlohmann::json summary;
    fs::path png, side_png, csv;
};

SnapshotRun run_snapshot(const std::string& tag, std::uint64_t seed, double seconds = 40.0) {
    const fs::path dir = work_dir();
    SnapshotRun r;
    r.png = dir / (tag + ".png");
    r.side_png = dir / (tag + "-side.png");
    r.csv = dir / (tag + ".csv");
    const fs::path out = dir / (tag + ".json");
    const std::string cmd = "'" + snapshot_bin + "' --scenario '" + source_dir +
                            "/config/scenarios/harbour.toml' --seconds " + std::to_string(seconds) +
                            " --seed " + std::to_string(seed) + " --png '" + r.png.string() +
                            "' --side-png '" + r.side_png.string() + "' --dump '" + r.csv.string() +
                            "' --size 1600x1000 > '" + out.string() + "'";
    r.status = std::system(cmd.c_str());
    if (r.status == 0) r.summary = nlohmann::json::parse(slurp(out));
    return r;
}

const SnapshotRun& harbour() {
    static const SnapshotRun r = run_snapshot("harbour", 1);
    return r;
}

TEST(Snapshot, SummaryCountsEveryEmitterOfEveryVessel) {
    const SnapshotRun& r = harbour();
    ASSERT_EQ(r.status, 0);
    const auto& vessels = r.summary.at("vessels");
    ASSERT_EQ(vessels.size(), 3U);
    std::uint64_t total = 0;
    for (const auto& v : vessels) {
        SCOPED_TRACE(v.at("id").get<std::string>());
        for (const char* e : {"ship_wave", "bow", "stern"}) {
            EXPECT_GT(v.at("particles").at(e).get<int>(), 500) << e;
            total += v.at("particles").at(e).get<std::uint64_t>();
        }
        // The measured half-angle of the V: the Kelvin angle, 19.47°, within the spray's spread.
        EXPECT_NEAR(v.at("v_half_angle_deg").get<double>(), 19.47, 1.5);
    }
    EXPECT_EQ(total, r.summary.at("live_particles").get<std::uint64_t>());
    EXPECT_EQ(r.summary.at("ticks").get<int>(), 2400);
    // The ferry's 90° turn to starboard is over by 40 s; the container kept its course.
    EXPECT_NEAR(vessels[1].at("heading_deg").get<double>(), 90.0, 1e-6);
    EXPECT_NEAR(vessels[0].at("heading_deg").get<double>(), 90.0, 1e-6);
}

TEST(Snapshot, CsvHasOneRowPerLiveParticleBehindItsVessel) {
    const SnapshotRun& r = harbour();
    ASSERT_EQ(r.status, 0);
    std::map<std::string, nlohmann::json> by_id;
    for (const auto& v : r.summary.at("vessels")) by_id[v.at("id")] = v;
    std::ifstream in{r.csv};
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "vessel,emitter,x_m,y_m,z_m,age_s");
    std::uint64_t rows = 0;
    std::map<std::string, std::pair<double, std::uint64_t>> aft_sum;  // vessel → (Σ aft, n)
    while (std::getline(in, line)) {
        ++rows;
        std::istringstream ls{line};
        std::string id, emitter, f;
        std::getline(ls, id, ',');
        std::getline(ls, emitter, ',');
        double x = 0, y = 0, z = 0, age = 0;
        std::getline(ls, f, ',');
        x = std::stod(f);
        std::getline(ls, f, ',');
        y = std::stod(f);
        std::getline(ls, f, ',');
        z = std::stod(f);
        std::getline(ls, f, ',');
        age = std::stod(f);
        ASSERT_TRUE(by_id.count(id)) << line;
        ASSERT_GE(z, 0.0) << line;  // printed to 0.1 mm: spray just above the sea reads 0
        ASSERT_GE(age, 0.0) << line;
        if (emitter == "bow") continue;
        const auto& v = by_id[id];
        const double h = v.at("heading_deg").get<double>() * M_PI / 180.0;
        const double de = x - v.at("east_m").get<double>();
        const double dn = y - v.at("north_m").get<double>();
        const double forward = de * std::sin(h) + dn * std::cos(h);
        // Spawns are jittered ±0.06 × beam around their crest point (docs/model.md §2).
        ASSERT_LT(forward,
                  0.5 * v.at("length_m").get<double>() + 0.06 * v.at("beam_m").get<double>() + 0.5)
            << "ahead of the stem: " << line;
        aft_sum[id].first += -forward;
        aft_sum[id].second += 1;
    }
    EXPECT_EQ(rows, r.summary.at("live_particles").get<std::uint64_t>());
    ASSERT_EQ(aft_sum.size(), 3U);
    for (const auto& [id, s] : aft_sum) {
        EXPECT_GT(s.first / static_cast<double>(s.second), 0.0)
            << id << ": wake centre not behind the ship's centre";
    }
}

// Which emitter colour a pixel shows, if any: the direction of its difference from the sea.
int classify(const unsigned char* px) {
    const int sea[3] = {16, 48, 82};
    const int colours[3][3] = {{235, 245, 255}, {255, 200, 60}, {90, 235, 150}};
    int d[3];
    double norm = 0;
    for (int c = 0; c < 3; ++c) {
        d[c] = px[c] - sea[c];
        norm += d[c] * d[c];
    }
    if (norm < 40.0 * 40.0) return -1;
    int best = -1;
    double best_cos = 0.97;
    for (int k = 0; k < 3; ++k) {
        double dot = 0, nk = 0;
        for (int c = 0; c < 3; ++c) {
            const int dk = colours[k][c] - sea[c];
            dot += d[c] * dk;
            nk += dk * dk;
        }
        const double cosine = dot / std::sqrt(norm * nk);
        if (cosine > best_cos) {
            best_cos = cosine;
            best = k;
        }
    }
    return best;
}

TEST(Snapshot, TopViewShowsBowSternAndShipWavesOfEveryVessel) {
    const SnapshotRun& r = harbour();
    ASSERT_EQ(r.status, 0);
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(r.png.c_str(), &w, &h, &n, 3);
    ASSERT_NE(img, nullptr);
    ASSERT_EQ(w, 1600);
    ASSERT_EQ(h, 1000);
    // Locate each vessel's neighbourhood from the CSV extent of its own particles, and count
    // pixels of each emitter colour there.
    std::map<std::string, std::array<double, 4>> box;  // min_e, min_n, max_e, max_n
    {
        std::ifstream in{r.csv};
        std::string line;
        std::getline(in, line);
        while (std::getline(in, line)) {
            std::istringstream ls{line};
            std::string id, e, fx, fy;
            std::getline(ls, id, ',');
            std::getline(ls, e, ',');
            std::getline(ls, fx, ',');
            std::getline(ls, fy, ',');
            const double x = std::stod(fx), y = std::stod(fy);
            auto [it, fresh] = box.try_emplace(id, std::array<double, 4>{x, y, x, y});
            auto& b = it->second;
            b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
        }
    }
    // The view box is the tool's fit: recompute it as the tool does (all particles and hulls,
    // 6 % margin, widened to the aspect) from the summary and the CSV extent.
    double min_e = 1e300, min_n = 1e300, max_e = -1e300, max_n = -1e300;
    for (const auto& [id, b] : box) {
        min_e = std::min(min_e, b[0]);
        min_n = std::min(min_n, b[1]);
        max_e = std::max(max_e, b[2]);
        max_n = std::max(max_n, b[3]);
    }
    for (const auto& v : r.summary.at("vessels")) {
        const double reach = 0.5 * v.at("length_m").get<double>() + v.at("beam_m").get<double>();
        min_e = std::min(min_e, v.at("east_m").get<double>() - reach);
        max_e = std::max(max_e, v.at("east_m").get<double>() + reach);
        min_n = std::min(min_n, v.at("north_m").get<double>() - reach);
        max_n = std::max(max_n, v.at("north_m").get<double>() + reach);
    }
    const double ce = 0.5 * (min_e + max_e), cn = 0.5 * (min_n + max_n);
    double se = (max_e - min_e) * 1.12, sn = (max_n - min_n) * 1.12;
    if (se / sn < 1.6)
        se = sn * 1.6;
    else
        sn = se / 1.6;
    for (const auto& [id, b] : box) {
        SCOPED_TRACE(id);
        int counts[3] = {0, 0, 0};
        const int x0 = std::max(0, static_cast<int>((b[0] - (ce - se / 2)) / se * w) - 4);
        const int x1 = std::min(w - 1, static_cast<int>((b[2] - (ce - se / 2)) / se * w) + 4);
        const int y0 = std::max(0, static_cast<int>(((cn + sn / 2) - b[3]) / sn * h) - 4);
        const int y1 = std::min(h - 1, static_cast<int>(((cn + sn / 2) - b[1]) / sn * h) + 4);
        ASSERT_LT(x0, x1);
        ASSERT_LT(y0, y1);
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                const int k = classify(img + (static_cast<std::size_t>(y) * w + x) * 3);
                if (k >= 0) ++counts[k];
            }
        }
        EXPECT_GT(counts[0], 200) << "ship-wave V not visible";
        EXPECT_GT(counts[1], 20) << "bow spray not visible";
        EXPECT_GT(counts[2], 20) << "stern wash not visible";
    }
    stbi_image_free(img);
    // The side view exists and is half the height.
    unsigned char* side = stbi_load(r.side_png.c_str(), &w, &h, &n, 3);
    ASSERT_NE(side, nullptr);
    EXPECT_EQ(w, 1600);
    EXPECT_EQ(h, 500);
    stbi_image_free(side);
}

TEST(Snapshot, SameSeedSameDumpOtherSeedOtherDump) {
    const SnapshotRun a = run_snapshot("seed-a", 77, 5.0);
    const SnapshotRun b = run_snapshot("seed-b", 77, 5.0);
    const SnapshotRun c = run_snapshot("seed-c", 78, 5.0);
    ASSERT_EQ(a.status, 0);
    ASSERT_EQ(b.status, 0);
    ASSERT_EQ(c.status, 0);
    const std::string da = slurp(a.csv);
    EXPECT_GT(da.size(), 100000U);
    EXPECT_EQ(da, slurp(b.csv));
    EXPECT_NE(da, slurp(c.csv));
    EXPECT_EQ(slurp(a.png), slurp(b.png));
}

TEST(Snapshot, BadScenarioFileExitsTwoWithFileLineKey) {
    const fs::path bad = work_dir() / "bad.toml";
    std::ofstream{bad} << "name = \"x\"\n[origin]\nlat = 1\nlon = 2\n[[vessel]]\nid = \"a\"\nlat = "
                          "1\nlon = 2\nspeed_kn = 99\n";
    const fs::path err = work_dir() / "bad.err";
    const std::string cmd =
        "'" + snapshot_bin + "' --scenario '" + bad.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_EQ(slurp(err), bad.string() + ":9: vessel[0].speed_kn: value 99 outside [0, 80]\n");
}

}  // namespace
