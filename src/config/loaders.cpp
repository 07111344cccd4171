// Vessel-class and scenario loaders; see loaders.hpp.
#include "config/loaders.hpp"

#include <algorithm>
#include <numbers>

#include "config/toml_reader.hpp"

namespace wake::config {
namespace {

using model::deg_to_rad;

SetupResult<> read_ship_wave(const toml::table& t, const std::string& file, const std::string& path,
                             model::ShipWaveParams& p) {
    TableReader r{t, file, path};
    if (SetupResult<> done =
            r.number("theta_min_deg", p.theta_min_rad, 0.0, 90.0, deg_to_rad)
                .number("theta_max_deg", p.theta_max_rad, 0.0, 90.0, deg_to_rad)
                .number("jitter_vertical_m", p.jitter_vertical_m, 0.0, 10.0)
                .number("c1_elevation_max_deg", p.elevation_max_rad, 0.0, 90.0, deg_to_rad)
                .number("c2_azimuth_max_deg", p.azimuth_max_rad, 0.0, 180.0, deg_to_rad)
                .number("rate_per_s", p.rate_per_s, 0.0, 1e8)
                .number("max_life_s", p.max_life_s, 0.0, 3600.0)
                .count("capacity", p.capacity, 0, 1U << 24U)
                .number("kelvin_time_s", p.kelvin_time_s, 0.1, 600.0)
                .number("jitter_horizontal_m", p.jitter_horizontal_m, 0.0, 100.0)
                .number("s_speed_mps", p.speed_mps, 0.0, 100.0)
                .number("extent_stern_lengths", p.extent_stern_lengths, 0.0, 100.0)
                .number("extent_min_wavelengths", p.extent_min_wavelengths, 0.0, 100.0)
                .number("jitter_beam_factor", p.jitter_beam_factor, 0.0, 10.0)
                .number("s_speed_ratio", p.s_speed_ratio, 0.0, 10.0)
                .number("narrowing_froude", p.narrowing_froude, 0.01, 100.0)
                .number("envelope_fraction", p.envelope_fraction, 0.0, 1.0)
                .finish();
        !done) {
        return done;
    }
    if (p.theta_min_rad >= p.theta_max_rad) {
        return r.fail("theta_min_deg", "must be below theta_max_deg");
    }
    return {};
}

SetupResult<> read_bow(const toml::table& t, const std::string& file, const std::string& path,
                       model::BowParams& p) {
    TableReader r{t, file, path};
    if (SetupResult<> done =
            r.number("radius_beam_factor", p.radius_beam_factor, 0.01, 10.0)
                .number("sector_inner_deg", p.sector_inner_rad, 0.0, 180.0, deg_to_rad)
                .number("sector_outer_deg", p.sector_outer_rad, 0.0, 180.0, deg_to_rad)
                .number("rate_per_s", p.rate_per_s, 0.0, 1e8)
                .number("max_life_s", p.max_life_s, 0.0, 3600.0)
                .count("capacity", p.capacity, 0, 1U << 24U)
                .number("v_max_mps", p.v_max_mps, 0.0, 100.0)
                .number("a_max_mps2", p.a_max_mps2, 0.0, 100.0)
                .number("v_max_speed_ratio", p.v_max_speed_ratio, 0.0, 10.0)
                .number("carry_ratio", p.carry_ratio, 0.0, 1.0)
                .finish();
        !done) {
        return done;
    }
    if (p.sector_inner_rad > p.sector_outer_rad) {
        return r.fail("sector_inner_deg", "must not exceed sector_outer_deg");
    }
    return {};
}

SetupResult<> read_stern(const toml::table& t, const std::string& file, const std::string& path,
                         model::SternParams& p) {
    TableReader r{t, file, path};
    if (SetupResult<> done =
            r.number("length_factor", p.length_factor, 0.01, 100.0)
                .number("alpha_max_deg", p.alpha_max_rad, 0.1, 89.0, deg_to_rad)
                .number("beta_max_deg", p.beta_max_rad, 0.0, 90.0, deg_to_rad)
                .number("rate_per_s", p.rate_per_s, 0.0, 1e8)
                .number("max_life_s", p.max_life_s, 0.0, 3600.0)
                .count("capacity", p.capacity, 0, 1U << 24U)
                .number("front_half_width_beam_factor", p.front_half_width_beam_factor, 0.001, 10.0)
                .number("v_max_mps", p.v_max_mps, 0.0, 100.0)
                .number("a_max_mps2", p.a_max_mps2, 0.0, 100.0)
                .number("a_min_mps2", p.a_min_mps2, 0.0, 100.0)
                .number("transom_beam_factor", p.transom_beam_factor, 0.01, 2.0)
                .number("spray_fraction", p.spray_fraction, 0.0, 1.0)
                .number("v_max_speed_ratio", p.v_max_speed_ratio, 0.0, 10.0)
                .number("foam_speed_ratio", p.foam_speed_ratio, 0.0, 10.0)
                .number("foam_height_m", p.foam_height_m, 0.001, 10.0)
                .number("foam_life_s", p.foam_life_s, 0.0, 3600.0)
                .finish();
        !done) {
        return done;
    }
    if (p.a_min_mps2 > p.a_max_mps2) return r.fail("a_min_mps2", "must not exceed a_max_mps2");
    return {};
}

SetupResult<> read_class(const toml::table& t, const std::string& file, const std::string& path,
                         model::VesselClass& c) {
    TableReader r{t, file, path};
    if (SetupResult<> done =
            r.choice("crest_mode", {"physical", "paper"},
                     [&](std::size_t i) { c.crest_mode = static_cast<model::CrestMode>(i); })
                .number("default_length_m", c.default_length_m, 1.0, 500.0)
                .number("default_beam_m", c.default_beam_m, 0.5, 100.0)
                .number("reference_speed_kn", c.reference_speed_kn, 0.1, 80.0)
                .number("max_speed_factor", c.max_speed_factor, 0.0, 100.0)
                .number("min_wake_speed_kn", c.min_wake_speed_kn, 0.0, 80.0)
                .number("stale_after_s", c.stale_after_s, 0.0, 86400.0)
                .number("remove_after_s", c.remove_after_s, 0.0, 86400.0)
                .number("capacity_speed_kn", c.capacity_speed_kn, 0.1, 100.0)
                .number("froude_reference", c.froude_reference, 0.01, 10.0)
                .number("max_intensity", c.max_intensity, 0.0, 100.0)
                .number("pattern_response_s", c.pattern_response_s, 0.01, 600.0)
                .number("decay_s", c.decay_s, 0.01, 600.0)
                .table("ship_wave",
                       [&](const toml::table& s, const std::string& p) {
                           return read_ship_wave(s, file, p, c.ship_wave);
                       })
                .table("bow", [&](const toml::table& s,
                                  const std::string& p) { return read_bow(s, file, p, c.bow); })
                .table("stern",
                       [&](const toml::table& s, const std::string& p) {
                           return read_stern(s, file, p, c.stern);
                       })
                .finish();
        !done) {
        return done;
    }
    if (c.remove_after_s < c.stale_after_s) {
        return r.fail("remove_after_s", "must not be below stale_after_s");
    }
    return {};
}

SetupResult<> apply_classes(const toml::table& doc, const std::string& file,
                            std::vector<model::VesselClass>& classes) {
    TableReader top{doc, file, ""};
    top.table("class", [&](const toml::table& all, const std::string& path) -> SetupResult<> {
        for (const auto& [name, node] : all) {
            const toml::table* t = node.as_table();
            if (t == nullptr) {
                return config_error(file, node.source().begin.line, path + "." + std::string{name},
                                    "expected a table");
            }
            // Captured through a reference of its own: clang 14 (the fuzz preset's compiler)
            // cannot capture a structured binding, which only C++20 allows.
            const auto& class_name = name;
            auto it =
                std::find_if(classes.begin(), classes.end(),
                             [&](const model::VesselClass& c) { return c.name == class_name; });
            if (it == classes.end()) {
                model::VesselClass fresh = classes.front();
                fresh.name = std::string{name};
                classes.push_back(fresh);
                it = classes.end() - 1;
            }
            if (SetupResult<> read = read_class(*t, file, path + "." + std::string{name}, *it);
                !read) {
                return read;
            }
        }
        return {};
    });
    return top.status();
}

SetupResult<model::Scenario> read_scenario(const toml::table& doc, const std::string& file,
                                           const std::vector<model::VesselClass>& classes) {
    model::Scenario sc;
    TableReader top{doc, file, ""};
    if (SetupResult<> done = top.text("name", sc.name)
                                 .table("origin",
                                        [&](const toml::table& t, const std::string& path) {
                                            return TableReader{t, file, path}
                                                .number("lat", sc.origin_lat_deg, -89.0, 89.0)
                                                .number("lon", sc.origin_lon_deg, -180.0, 180.0)
                                                .finish();
                                        })
                                 .known("vessel")
                                 .known("manoeuvre")
                                 .finish();
        !done) {
        return std::move(done).error();
    }
    if (!top.has("origin")) return top.fail("origin", "missing (a table with lat and lon)");

    const auto array_of_tables =
        [&](std::string_view key,
            const std::function<SetupResult<>(const toml::table&, const std::string&)>& read)
        -> SetupResult<> {
        const toml::node* n = doc.get(key);
        if (n == nullptr) return {};
        const toml::array* a = n->as_array();
        if (a == nullptr) return top.fail(key, "expected [[" + std::string{key} + "]] tables");
        std::size_t i = 0;
        for (const toml::node& e : *a) {
            const toml::table* t = e.as_table();
            const std::string path = std::string{key} + "[" + std::to_string(i++) + "]";
            if (t == nullptr)
                return config_error(file, e.source().begin.line, path, "expected a table");
            if (SetupResult<> done = read(*t, path); !done) return done;
        }
        return {};
    };

    const SetupResult<> vessels = array_of_tables(
        "vessel", [&](const toml::table& t, const std::string& path) -> SetupResult<> {
            model::ScenarioVessel v;
            double mmsi = 0.0;
            TableReader r{t, file, path};
            if (SetupResult<> done = r.text("id", v.id)
                                         .text("name", v.name)
                                         .text("class", v.vessel_class)
                                         .number("mmsi", mmsi, 0.0, 999999999.0)
                                         .number("length_m", v.length_m, 1.0, 500.0)
                                         .number("beam_m", v.beam_m, 0.5, 100.0)
                                         .number("lat", v.lat_deg, -90.0, 90.0)
                                         .number("lon", v.lon_deg, -180.0, 180.0)
                                         .number("heading_deg", v.heading_deg, 0.0, 360.0)
                                         .number("speed_kn", v.speed_kn, 0.0, 80.0)
                                         .finish();
                !done) {
                return done;
            }
            v.mmsi = static_cast<std::uint32_t>(mmsi);
            if (v.id.empty()) return r.fail("id", "missing");
            if (!r.has("lat") || !r.has("lon")) return r.fail("lat", "lat and lon are required");
            if (!v.vessel_class.empty() &&
                std::none_of(classes.begin(), classes.end(), [&](const model::VesselClass& c) {
                    return c.name == v.vessel_class;
                })) {
                return r.fail("class", "unknown vessel class \"" + v.vessel_class + "\"");
            }
            for (const auto& other : sc.vessels) {
                if (other.id == v.id) return r.fail("id", "duplicate id \"" + v.id + "\"");
            }
            if (v.name.empty()) v.name = v.id;
            sc.vessels.push_back(std::move(v));
            return {};
        });
    if (!vessels) return vessels.error();

    const SetupResult<> manoeuvres = array_of_tables(
        "manoeuvre", [&](const toml::table& t, const std::string& path) -> SetupResult<> {
            model::Manoeuvre m;
            double turn = 0.0;
            double speed = 0.0;
            TableReader r{t, file, path};
            if (SetupResult<> done =
                    r.number("at_s", m.at_s, 0.0, 1e7)
                        .text("vessel", m.vessel)
                        .number("turn_to_deg", turn, 0.0, 360.0)
                        .number("rate_deg_s", m.rate_deg_s, 0.01, 90.0)
                        .choice("direction", {"port", "shorter", "starboard"},
                                [&](std::size_t i) { m.direction = static_cast<int>(i) - 1; })
                        .number("speed_kn", speed, 0.0, 80.0)
                        .number("accel_kn_s", m.accel_kn_s, 0.0, 100.0)
                        .finish();
                !done) {
                return done;
            }
            if (r.has("turn_to_deg")) m.turn_to_deg = turn;
            if (r.has("speed_kn")) m.speed_kn = speed;
            if (!m.turn_to_deg && !m.speed_kn)
                return r.fail("at_s", "needs turn_to_deg or speed_kn");
            if (std::none_of(sc.vessels.begin(), sc.vessels.end(),
                             [&](const model::ScenarioVessel& v) { return v.id == m.vessel; })) {
                return r.fail("vessel", "no vessel with id \"" + m.vessel + "\"");
            }
            sc.manoeuvres.push_back(std::move(m));
            return {};
        });
    if (!manoeuvres) return manoeuvres.error();
    std::stable_sort(
        sc.manoeuvres.begin(), sc.manoeuvres.end(),
        [](const model::Manoeuvre& a, const model::Manoeuvre& b) { return a.at_s < b.at_s; });
    if (sc.vessels.empty()) return top.fail("vessel", "a scenario needs at least one [[vessel]]");
    return sc;
}

}  // namespace

SetupResult<> apply_vessel_classes(const toml::table& doc, const std::string& file,
                                   std::vector<model::VesselClass>& classes) {
    return apply_classes(doc, file, classes);
}

SetupResult<std::vector<model::VesselClass>> load_vessel_classes(const std::string& file) {
    const SetupResult<toml::table> doc = parse_file(file);
    if (!doc) return doc.error();
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    if (SetupResult<> read = apply_classes(*doc, file, classes); !read) {
        return std::move(read).error();
    }
    if (SetupResult<> rest = TableReader{*doc, file, ""}.known("class").finish(); !rest) {
        return std::move(rest).error();
    }
    return classes;
}

SetupResult<model::Scenario> load_scenario(const std::string& file,
                                           const std::vector<model::VesselClass>& classes) {
    const SetupResult<toml::table> doc = parse_file(file);
    if (!doc) return doc.error();
    return read_scenario(*doc, file, classes);
}

SetupResult<ClassesAndScenario> load_classes_and_scenario(const std::string& classes_file,
                                                          const std::string& scenario_file) {
    ClassesAndScenario out;
    if (classes_file.empty()) {
        out.classes = model::builtin_vessel_classes();
    } else {
        SetupResult<std::vector<model::VesselClass>> classes = load_vessel_classes(classes_file);
        if (!classes) return std::move(classes).error();
        out.classes = std::move(classes).value();
    }
    SetupResult<model::Scenario> scenario = load_scenario(scenario_file, out.classes);
    if (!scenario) return std::move(scenario).error();
    out.scenario = std::move(scenario).value();
    return out;
}

}  // namespace wake::config
