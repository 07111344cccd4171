// src/metrics is pure: the tracker and the model write their families through it, so it may
// include nothing but the standard library's pure headers (no sockets, threads, clocks or
// logging). This reads every source of the module and rejects a forbidden include.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(MetricsPurity, IncludesNothingForbidden) {
    wake::testing::expect_no_forbidden_includes(
        "metrics",
        std::string{wake::testing::impure_includes} +
            "|GeographicLib/|toml\\+\\+/|nlohmann/|wake/v1/|common/|model/|codec/|track/|"
            "raster/|config/|ingest/|stream/|daemon/|render/|net/",
        2);
}

}  // namespace
