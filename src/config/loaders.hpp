// Loading the model's inputs from TOML: vessel classes (config/vessel-classes.toml) and
// scenarios (config/scenarios/*.toml). The formats are documented in those files' comments
// and in docs/model.md §6. Each returns its result or the SetupError `file:line: key: problem`.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "config/config_error.hpp"
#include "model/scenario.hpp"
#include "model/vessel_class.hpp"

namespace wake::config {

/// The built-in classes with the file's overrides applied; a class the file names that is
/// not built in starts from "default".
[[nodiscard]] SetupResult<std::vector<model::VesselClass>> load_vessel_classes(
    const std::string& file);
/// Applies the `[class.NAME]` tables of an already parsed document to `classes` (left partly
/// applied on an error).
[[nodiscard]] SetupResult<> apply_vessel_classes(const toml::table& doc, const std::string& file,
                                                 std::vector<model::VesselClass>& classes);

/// A scenario; vessel classes named in it must be in `classes`.
[[nodiscard]] SetupResult<model::Scenario> load_scenario(
    const std::string& file, const std::vector<model::VesselClass>& classes);

/// What the tools run: vessel classes (the built-ins, or `classes_file`'s when it is not empty)
/// and a scenario of them.
struct ClassesAndScenario {
    std::vector<model::VesselClass> classes;
    model::Scenario scenario;
};
[[nodiscard]] SetupResult<ClassesAndScenario> load_classes_and_scenario(
    const std::string& classes_file, const std::string& scenario_file);

}  // namespace wake::config
