// Loading vessel classes and scenarios from TOML, and the exact `file:line: key: problem`
// messages for bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "config/config_error.hpp"
#include "config/loaders.hpp"

namespace wake::config {
namespace {

const std::string source_dir = WAKE_SOURCE_DIR;

std::string temp_prefix() {
    return "wake-config-test-" + std::to_string(::getpid()) + "-";
}

std::string write_temp(const std::string& name, const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / (temp_prefix() + name);
    std::ofstream{path} << text;
    return path.string();
}

// The files write_temp made go once every test has run.
class RemoveTempFiles final : public ::testing::Environment {
public:
    void TearDown() override {
        std::error_code ec;
        for (const auto& entry :
             std::filesystem::directory_iterator{std::filesystem::temp_directory_path(), ec}) {
            if (entry.path().filename().string().starts_with(temp_prefix())) {
                std::filesystem::remove(entry.path(), ec);
            }
        }
    }
};
[[maybe_unused]] ::testing::Environment* const remove_temp_files =
    ::testing::AddGlobalTestEnvironment(new RemoveTempFiles);

TEST(Config, ShippedVesselClassesRestateTheBuiltIns) {
    const auto result = load_vessel_classes(source_dir + "/config/vessel-classes.toml");
    ASSERT_TRUE(result) << result.error().message;
    const auto& loaded = *result;
    const auto builtin = model::builtin_vessel_classes();
    ASSERT_EQ(loaded.size(), builtin.size());
    for (std::size_t i = 0; i < loaded.size(); ++i) {
        SCOPED_TRACE(builtin[i].name);
        EXPECT_EQ(loaded[i].name, builtin[i].name);
        EXPECT_DOUBLE_EQ(loaded[i].default_length_m, builtin[i].default_length_m);
        EXPECT_NEAR(loaded[i].ship_wave.elevation_max_rad, builtin[i].ship_wave.elevation_max_rad,
                    1e-12);
        EXPECT_DOUBLE_EQ(loaded[i].ship_wave.rate_per_s, builtin[i].ship_wave.rate_per_s);
        EXPECT_EQ(loaded[i].ship_wave.capacity, builtin[i].ship_wave.capacity);
        EXPECT_DOUBLE_EQ(loaded[i].bow.rate_per_s, builtin[i].bow.rate_per_s);
        EXPECT_NEAR(loaded[i].stern.alpha_max_rad, builtin[i].stern.alpha_max_rad, 1e-12);
        EXPECT_DOUBLE_EQ(loaded[i].stern.rate_per_s, builtin[i].stern.rate_per_s);
        EXPECT_EQ(loaded[i].stern.capacity, builtin[i].stern.capacity);
        EXPECT_EQ(loaded[i].crest_mode, builtin[i].crest_mode);
        EXPECT_DOUBLE_EQ(loaded[i].stern.max_life_s, builtin[i].stern.max_life_s);
        EXPECT_DOUBLE_EQ(loaded[i].ship_wave.s_speed_ratio, builtin[i].ship_wave.s_speed_ratio);
        EXPECT_DOUBLE_EQ(loaded[i].bow.v_max_speed_ratio, builtin[i].bow.v_max_speed_ratio);
        EXPECT_DOUBLE_EQ(loaded[i].stern.spray_fraction, builtin[i].stern.spray_fraction);
    }
}

TEST(Config, PaperModeFilePutsEveryBuiltInClassInThePapersMode) {
    const auto result = load_vessel_classes(source_dir + "/config/paper-mode.toml");
    ASSERT_TRUE(result) << result.error().message;
    const auto& loaded = *result;
    ASSERT_EQ(loaded.size(), model::builtin_vessel_classes().size());
    for (const auto& c : loaded) {
        SCOPED_TRACE(c.name);
        EXPECT_EQ(c.crest_mode, model::CrestMode::paper);
        EXPECT_GT(c.ship_wave.rate_per_s, model::VesselClass{}.ship_wave.rate_per_s * 0.3);
    }
}

TEST(Config, OverridesAndNewClasses) {
    const std::string f = write_temp("classes.toml", R"(
[class.tug.bow]
v_max_mps = 7.5
sector_outer_deg = 70

[class.pilot]
default_length_m = 18
crest_mode = "paper"
[class.pilot.ship_wave]
extent_stern_lengths = 4
)");
    const auto result = load_vessel_classes(f);
    ASSERT_TRUE(result) << result.error().message;
    const auto& classes = *result;
    const auto find = [&](const char* n) {
        for (const auto& c : classes) {
            if (c.name == n) return c;
        }
        ADD_FAILURE() << n;
        return model::VesselClass{};
    };
    EXPECT_DOUBLE_EQ(find("tug").bow.v_max_mps, 7.5);
    EXPECT_NEAR(find("tug").bow.sector_outer_rad, 70.0 * model::deg_to_rad, 1e-12);
    EXPECT_DOUBLE_EQ(find("tug").default_length_m, 30.0) << "untouched keys keep the built-in";
    EXPECT_DOUBLE_EQ(find("pilot").default_length_m, 18.0);
    EXPECT_EQ(find("pilot").crest_mode, model::CrestMode::paper);
    EXPECT_EQ(find("tug").crest_mode, model::CrestMode::physical) << "the default";
    EXPECT_DOUBLE_EQ(find("pilot").ship_wave.extent_stern_lengths, 4.0);
}

struct RejectCase {
    const char* legend;
    const char* text;
    const char* message_tail;  // after "<file>:"
};

TEST(Config, RejectsBadVesselClassFiles) {
    const RejectCase cases[] = {
        {"unknown key", "[class.tug]\nspeeed = 3\n", "2: class.tug.speeed: unknown key"},
        {"out of range", "[class.tug.bow]\n\nv_max_mps = -1\n",
         "3: class.tug.bow.v_max_mps: value -1 outside [0, 100]"},
        {"wrong type", "[class.tug.stern]\nrate_per_s = \"fast\"\n",
         "2: class.tug.stern.rate_per_s: expected a number"},
        {"bad choice", "[class.tug]\ncrest_mode = \"kelvin\"\n",
         "2: class.tug.crest_mode: \"kelvin\" is not one of physical, paper"},
        {"capacity not integer", "[class.tug.bow]\ncapacity = 1.5\n",
         "2: class.tug.bow.capacity: expected an integer"},
        {"inverted range", "[class.tug]\nstale_after_s = 10\nremove_after_s = 5\n",
         "3: class.tug.remove_after_s: must not be below stale_after_s"},
        {"unknown top-level", "colour = 1\n", "1: colour: unknown key"},
    };
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string f = write_temp("bad.toml", c.text);
        const auto result = load_vessel_classes(f);
        ASSERT_FALSE(result) << "accepted";
        EXPECT_EQ(result.error().message, f + ":" + c.message_tail);
        EXPECT_EQ(result.error().kind, SetupError::Kind::invalid);
    }
}

TEST(Config, SyntaxErrorsNameTheLine) {
    const std::string f = write_temp("syntax.toml", "[class.tug]\nbeam = = 3\n");
    const auto result = load_vessel_classes(f);
    ASSERT_FALSE(result) << "accepted";
    EXPECT_EQ(result.error().kind, SetupError::Kind::syntax);
    EXPECT_EQ(result.error().message.rfind(f + ":2: (syntax): ", 0), 0U) << result.error().message;
}

TEST(Config, AMissingFileIsUnreadable) {
    const std::string f = source_dir + "/config/no-such-classes.toml";
    const auto result = load_vessel_classes(f);
    ASSERT_FALSE(result) << "accepted";
    EXPECT_EQ(result.error().kind, SetupError::Kind::unreadable);
    EXPECT_EQ(result.error().message, f + ":0: (file): cannot be read: No such file or directory");
}

TEST(Config, LoadsTheHarbourScenario) {
    const auto classes = model::builtin_vessel_classes();
    const auto result = load_scenario(source_dir + "/config/scenarios/harbour.toml", classes);
    ASSERT_TRUE(result) << result.error().message;
    const model::Scenario& sc = *result;
    EXPECT_EQ(sc.name, "harbour");
    ASSERT_EQ(sc.vessels.size(), 3U);
    EXPECT_EQ(sc.vessels[0].id, "container");
    EXPECT_DOUBLE_EQ(sc.vessels[0].length_m, 200.0);
    EXPECT_DOUBLE_EQ(sc.vessels[0].speed_kn, 18.0);
    EXPECT_EQ(sc.vessels[0].mmsi, 244123000U);
    EXPECT_DOUBLE_EQ(sc.vessels[1].length_m, 60.0);
    EXPECT_DOUBLE_EQ(sc.vessels[2].length_m, 30.0);
    EXPECT_DOUBLE_EQ(sc.vessels[2].speed_kn, 8.0);
    ASSERT_EQ(sc.manoeuvres.size(), 2U);
    EXPECT_EQ(sc.manoeuvres[0].vessel, "ferry");
    ASSERT_TRUE(sc.manoeuvres[0].turn_to_deg.has_value());
    EXPECT_DOUBLE_EQ(*sc.manoeuvres[0].turn_to_deg, 90.0);
}

TEST(Config, RejectsBadScenarios) {
    const char* vessel = "[[vessel]]\nid = \"a\"\nlat = 1\nlon = 2\n";
    const RejectCase cases[] = {
        {"no origin", vessel, "1: origin: missing (a table with lat and lon)"},
        {"no vessel", "[origin]\nlat = 1\nlon = 2\n",
         "1: vessel: a scenario needs at least one [[vessel]]"},
        {"unknown class",
         "[origin]\nlat = 1\nlon = 2\n[[vessel]]\nid = \"a\"\nclass = \"yacht\"\nlat = 1\nlon = "
         "2\n",
         "6: vessel[0].class: unknown vessel class \"yacht\""},
        {"manoeuvre for nobody",
         "[origin]\nlat = 1\nlon = 2\n[[vessel]]\nid = \"a\"\nlat = 1\nlon = 2\n"
         "[[manoeuvre]]\nvessel = \"b\"\nspeed_kn = 3\n",
         "9: manoeuvre[0].vessel: no vessel with id \"b\""},
        {"heading out of range",
         "[origin]\nlat = 1\nlon = 2\n[[vessel]]\nid = \"a\"\nlat = 1\nlon = 2\nheading_deg = "
         "361\n",
         "8: vessel[0].heading_deg: value 361 outside [0, 360]"},
        {"duplicate id",
         "[origin]\nlat = 1\nlon = 2\n[[vessel]]\nid = \"a\"\nlat = 1\nlon = 2\n[[vessel]]\nid = "
         "\"a\"\nlat = 1\nlon = 2\n",
         "9: vessel[1].id: duplicate id \"a\""},
    };
    const auto classes = model::builtin_vessel_classes();
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string f = write_temp("bad-scenario.toml", c.text);
        const auto result = load_scenario(f, classes);
        ASSERT_FALSE(result) << "accepted";
        EXPECT_EQ(result.error().message, f + ":" + c.message_tail);
    }
}

}  // namespace
}  // namespace wake::config
