// src/codec is pure (house style): bytes in, observations out. No sockets, Asio, files,
// threads, logging or clocks, so a recorded log decodes the same anywhere. This reads every
// source of the module and rejects a forbidden include.
#include <gtest/gtest.h>

#include "module_includes.hpp"

namespace {

TEST(DecodeModulePurity, IncludesNothingForbidden) {
    wake::testing::expect_no_forbidden_includes(
        "codec",
        std::string{wake::testing::impure_includes} +
            "|toml\\+\\+/|model/|raster/|config/|ingest/|stream/|daemon/|render/",
        10);
}

}  // namespace
