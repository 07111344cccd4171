// src/common is header-only and pure: everything that frames bytes includes it, the codec and
// the render client's library among them, so it may include nothing but the standard library's
// pure headers. This reads every source of the module and rejects a forbidden include.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(CommonPurity, IncludesNothingForbidden) {
    wake::testing::expect_no_forbidden_includes(
        "common",
        std::string{wake::testing::impure_includes} +
            "|GeographicLib/|toml\\+\\+/|nlohmann/|wake/v1/|model/|codec/|track/|raster/|"
            "config/|ingest/|stream/|daemon/|render/",
        2);
}

}  // namespace
