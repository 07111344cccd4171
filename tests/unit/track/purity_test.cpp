// src/track is pure (house style): observations in, vessel state out. No sockets, Asio,
// protobuf, files, threads, logging or clocks (time comes in with each observation), so a
// replay tracks the same as the daemon. This reads every source of the module and rejects a
// forbidden include.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(TrackPurity, IncludesNothingForbidden) {
    wake::testing::expect_no_forbidden_includes(
        "track",
        std::string{wake::testing::impure_includes} +
            "|toml\\+\\+/|nlohmann/|raster/|config/|ingest/|stream/|daemon/|render/|wake/v1/",
        2);
}

}  // namespace
