// src/net sits below every server (stream, daemon, the viewer's HTTP next), so it may include
// Asio and the standard library alone: no other module of the project and no other library.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(NetPurity, IncludesAsioAndTheStandardLibraryAlone) {
    wake::testing::expect_no_forbidden_includes(
        "net",
        "boost/|google/protobuf|GL/|GLFW/|epoxy/|spdlog/|fmt/|systemd/|GeographicLib/|"
        "toml\\+\\+/|nlohmann/|wake/v1/|common/|uri/|version/|model/|codec/|track/|raster/|"
        "config/|ingest/|stream/|daemon/|render/",
        3);
}

}  // namespace
