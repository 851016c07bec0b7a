// The failure diagnostic names the elements a failed step broke: the inverted ones first by
// J = det F, the ones with an infinite or largest energy density first by ψ, and counts what is
// inverted or non-finite — checked against the geometry computed here independently.

#include <sinew/simulation/failure_diagnostic.hpp>

#include <cmath>
#include <set>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

const char* kScene = R"({
    "mesh": {"box": {"min": [0, 0, 0], "max": [0.3, 0.1, 0.1], "cells": [3, 1, 1]}},
    "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4}]
})";

double signed_volume_ratio(const simulation::Model& model, const VecX& q, int e)
{
    const auto& T = model.mesh().T;
    const VecX& X = model.rest_positions();
    auto edges = [&](const VecX& x) {
        Mat3 D;
        for (int k = 0; k < 3; ++k) D.col(k) = x.segment<3>(3 * T(e, k + 1)) - x.segment<3>(3 * T(e, 0));
        return D;
    };
    return edges(q).determinant() / edges(X).determinant();
}

TEST(FailureDiagnostic, AtRestNothingIsInvertedAndEveryJIsOne)
{
    const auto sim = simulation_from_text(kScene);
    const simulation::FailureDiagnostic d = diagnose_elements(sim->model(), sim->model().rest_positions(), 3);
    EXPECT_EQ(d.inverted_elements, 0);
    EXPECT_EQ(d.non_finite_elements, 0);
    EXPECT_EQ(d.non_finite_vertices, 0);
    ASSERT_EQ(d.smallest_volume_ratio.size(), 3u);
    for (const auto& r : d.smallest_volume_ratio) {
        EXPECT_NEAR(r.volume_ratio, 1.0, 1e-12);
        EXPECT_NEAR(r.energy_density, 0.0, 1e-9);
    }
}

TEST(FailureDiagnostic, NamesTheElementsAVertexPushedThroughItsNeighboursInverts)
{
    const auto sim = simulation_from_text(kScene);
    const simulation::Model& model = sim->model();
    VecX q = model.rest_positions();
    // Vertex 5 is the box's corner (0.1, 0.1, 0) between the first two cells; moved 0.25 m
    // along −x, past the x = 0 side, it flips tets of the cells around it.
    const int v = 5;
    q.segment<3>(3 * v) += Vec3(-0.25, 0.02, 0.01);
    const int nt = model.mesh().num_tets();
    int inverted = 0;
    double min_J = HUGE_VAL;
    int argmin = -1;
    for (int e = 0; e < nt; ++e) {
        const double J = signed_volume_ratio(model, q, e);
        if (J <= 0) ++inverted;
        if (J < min_J) { min_J = J; argmin = e; }
    }
    ASSERT_GT(inverted, 0) << "the test's deformation should invert something";

    const simulation::FailureDiagnostic d = diagnose_elements(model, q, 4);
    EXPECT_EQ(d.inverted_elements, inverted);
    ASSERT_FALSE(d.smallest_volume_ratio.empty());
    EXPECT_EQ(d.smallest_volume_ratio.front().element, argmin);
    EXPECT_NEAR(d.smallest_volume_ratio.front().volume_ratio, min_J, 1e-12);
    for (std::size_t i = 1; i < d.smallest_volume_ratio.size(); ++i)
        EXPECT_LE(d.smallest_volume_ratio[i - 1].volume_ratio, d.smallest_volume_ratio[i].volume_ratio);
    // Neo-Hookean forbids J ≤ 0: the largest energy densities are the inverted tets' +∞, and
    // every one listed contains the moved vertex.
    for (const auto& r : d.largest_energy_density) {
        if (std::isfinite(r.energy_density)) break;
        EXPECT_LE(r.volume_ratio, 0);
        std::set<int> vertices(model.mesh().T.row(r.element).data(), model.mesh().T.row(r.element).data() + 4);
        EXPECT_TRUE(vertices.count(v)) << "tet " << r.element;
    }
    EXPECT_FALSE(std::isfinite(d.largest_energy_density.front().energy_density));
    EXPECT_GE(d.non_finite_elements, 1);
    // Its location is where the tet lies at rest.
    const auto& worst = d.smallest_volume_ratio.front();
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) c += model.rest_positions().segment<3>(3 * model.mesh().T(worst.element, k)) / 4;
    EXPECT_TRUE(worst.rest_centroid.isApprox(c, 1e-14));
}

TEST(FailureDiagnostic, NonFinitePositionsAreCountedAndListedFirstWithoutThrowing)
{
    const auto sim = simulation_from_text(kScene);
    const simulation::Model& model = sim->model();
    VecX q = model.rest_positions();
    q[3 * 2 + 1] = std::nan("");
    simulation::FailureDiagnostic d;
    ASSERT_NO_THROW(d = diagnose_elements(model, q, 2));
    EXPECT_EQ(d.non_finite_vertices, 1);
    int touching = 0;
    for (int e = 0; e < model.mesh().num_tets(); ++e)
        for (int k = 0; k < 4; ++k)
            if (model.mesh().T(e, k) == 2) { ++touching; break; }
    EXPECT_EQ(d.non_finite_elements, touching);
    ASSERT_EQ(d.smallest_volume_ratio.size(), 2u);
    EXPECT_TRUE(std::isnan(d.smallest_volume_ratio.front().volume_ratio));
    const nlohmann::json j = to_json(d);
    EXPECT_EQ(j["smallest_volume_ratio"][0]["volume_ratio"], "nan");
    EXPECT_EQ(j["non_finite_vertices"], 1);
    EXPECT_NE(describe(d).find("1 non-finite vertices"), std::string::npos) << describe(d);
}

}  // namespace
}  // namespace sinew::testing
