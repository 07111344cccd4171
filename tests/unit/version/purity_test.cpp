// src/version is pure: every executable links it, the client tools among them, so it may
// include nothing but the standard library's pure headers. This reads every source of the
// module and rejects a forbidden include.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(VersionPurity, IncludesNothingForbidden) {
    wake::testing::expect_no_forbidden_includes(
        "version",
        std::string{wake::testing::impure_includes} +
            "|GeographicLib/|toml\\+\\+/|nlohmann/|CLI/|wake/v1/|common/|model/|codec/|track/|"
            "raster/|config/|ingest/|stream/|daemon/|render/",
        2);
}

}  // namespace
