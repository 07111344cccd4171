// Comparing two ParticleFrames particle by particle: a frame rebuilt from births against the
// full frame of the same tick. Shared by the stream's unit tests and waked's integration tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stream/client/positions.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::testing {

/// Every particle of `got` within `tol` metres of `want`'s, on every axis, vessel by vessel
/// with the same runs (emitter, count, age).
inline ::testing::AssertionResult same_particles(const v1::ParticleFrame& got,
                                                 const v1::ParticleFrame& want, float tol) {
    if (got.vessels_size() != want.vessels_size()) {
        return ::testing::AssertionFailure() << got.vessels_size() << " vessels vs "
                                             << want.vessels_size() << " at " << want.tick();
    }
    std::vector<float> g;
    std::vector<float> w;
    for (int i = 0; i < want.vessels_size(); ++i) {
        const auto& gv = got.vessels(i);
        const auto& wv = want.vessels(i);
        if (gv.key() != wv.key()) {
            return ::testing::AssertionFailure() << gv.key() << " vs " << wv.key();
        }
        if (gv.runs_size() != wv.runs_size()) {
            return ::testing::AssertionFailure()
                   << wv.key() << ": " << gv.runs_size() << " runs vs " << wv.runs_size()
                   << " at tick " << want.tick();
        }
        for (int r = 0; r < wv.runs_size(); ++r) {
            if (gv.runs(r).emitter() != wv.runs(r).emitter() ||
                gv.runs(r).count() != wv.runs(r).count() ||
                gv.runs(r).age_s() != wv.runs(r).age_s()) {
                return ::testing::AssertionFailure() << wv.key() << ": run " << r << " differs";
            }
        }
        if (client::decode_positions(gv, g) != client::PositionsError::none ||
            client::decode_positions(wv, w) != client::PositionsError::none ||
            g.size() != w.size()) {
            return ::testing::AssertionFailure() << wv.key() << ": positions do not decode";
        }
        for (std::size_t j = 0; j < w.size(); ++j) {
            if (!(std::fabs(g[j] - w[j]) <= tol)) {
                return ::testing::AssertionFailure()
                       << wv.key() << ": particle " << j / 3 << " axis " << j % 3 << " at " << g[j]
                       << ", frame " << w[j] << " (tolerance " << tol << ") at tick "
                       << want.tick();
            }
        }
    }
    return ::testing::AssertionSuccess();
}

}  // namespace wake::testing
