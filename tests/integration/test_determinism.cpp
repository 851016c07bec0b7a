// The same scene gives the same bits with 1 and 2 threads, and across repeated runs: element
// loops run in a fixed colour order and every sum has a fixed blocking.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

VecX run_with_threads(int threads)
{
    auto sim = testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [1, 0.1, 0.1], "cells": [12, 2, 2]}}}},
      "materials": [{{"model": "stable_neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.45}},
                    {{"model": "neo_hookean", "youngs_modulus": 5e6, "poisson_ratio": 0.3,
                      "select": {{"sphere": {{"center": [0.5, 0.05, 0.05], "radius": 0.2}}}}}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "time": {{"dt": 0.02, "duration": 1}},
      "threads": {}
    }})", threads));
    for (int step = 0; step < 6; ++step) EXPECT_TRUE(sim->step().ok());
    return sim->state().q;
}

TEST(Determinism, SameBitsWithOneAndTwoThreadsAndAcrossRuns)
{
    const VecX one = run_with_threads(1);
    const VecX two = run_with_threads(2);
    const VecX again = run_with_threads(2);
    EXPECT_TRUE(one == two) << "max difference " << (one - two).cwiseAbs().maxCoeff();
    EXPECT_TRUE(two == again);
}

}  // namespace
}  // namespace sinew
