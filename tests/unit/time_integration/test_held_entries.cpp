// A process of a body spread over processes holds the entries of its elements' vertices
// alone (MechanicalSystem::held_free_dofs): a solve's other entries are marked NaN, and the
// tests of a step's result read the vertices the processes count, never the others. One
// process here, whose parts are the whole (its sums add nothing), counting some vertices.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <sinew/energies/potential.hpp>
#include <sinew/time_integration/mechanical_system.hpp>
#include <sinew/time_integration/state.hpp>

namespace sinew::time_integration {
namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// The sums over one process: its part is the whole.
class OneProcess final : public energies::PartSums {
public:
    void sum(std::span<double> /*values*/) const override {}
    void add(const VecX& part, VecX& total) const override { total += part; }
    double min(double value) const override { return value; }
};

// Six vertices; the process counts (owns) vertices 1 and 4 and holds 0, 1, 3 and 4 (its
// elements' vertices), and every DOF is free.
struct SpreadBody {
    OneProcess sums;
    energies::Potential potential;
    VecX rest = VecX::LinSpaced(18, 0.0, 1.7);
    std::vector<int> counted_vertices = {1, 4};
    std::vector<int> counted_free_dofs = {3, 4, 5, 12, 13, 14};
    std::vector<int> held_free_dofs = {0, 1, 2, 3, 4, 5, 9, 10, 11, 12, 13, 14};
    MechanicalSystem system;

    SpreadBody()
    {
        potential.sum_parts_with(&sums);
        system.potential = &potential;
        system.rest_positions = &rest;
        system.counted_vertices = &counted_vertices;
        system.counted_free_dofs = &counted_free_dofs;
        system.held_free_dofs = &held_free_dofs;
    }
};

TEST(HeldEntries, ASolveForgetsTheEntriesItsProcessDoesNotHold)
{
    SpreadBody body;
    VecX x = VecX::LinSpaced(18, 1.0, 18.0);
    const VecX before = x;
    forget_unheld(body.system, x);
    std::vector<bool> held(18, false);
    for (int k : body.held_free_dofs) held[static_cast<std::size_t>(k)] = true;
    for (Eigen::Index k = 0; k < x.size(); ++k) {
        if (held[static_cast<std::size_t>(k)]) {
            EXPECT_EQ(x[k], before[k]) << "held entry " << k;
        } else {
            EXPECT_TRUE(std::isnan(x[k])) << "unheld entry " << k;
        }
    }
    // A process that holds every entry keeps them all.
    MechanicalSystem whole = body.system;
    whole.held_free_dofs = nullptr;
    VecX y = before;
    forget_unheld(whole, y);
    EXPECT_EQ(y, before);
}

TEST(HeldEntries, AStepsResultIsTestedOnTheCountedVerticesAlone)
{
    SpreadBody body;
    const double limit = 10.0;
    State s{body.rest, VecX::Zero(18), 0.0};
    // The vertices the process does not count, held or not, are another's to test.
    for (int vertex : {0, 2, 3, 5}) s.q.segment<3>(3 * vertex).setConstant(NaN);
    s.v[6] = NaN;
    EXPECT_TRUE(state_within(body.system, s.q, s.v, limit));
    EXPECT_TRUE(free_all_finite(body.system, s.q)) << "the counted free DOFs are finite";
    // On a counted vertex: a non-finite position or velocity, or one run away.
    State bad = s;
    bad.q[13] = NaN;
    EXPECT_FALSE(state_within(body.system, bad.q, bad.v, limit));
    EXPECT_FALSE(free_all_finite(body.system, bad.q));
    bad = s;
    bad.v[5] = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(state_within(body.system, bad.q, bad.v, limit));
    bad = s;
    bad.q[3] += 1.01 * limit;
    EXPECT_FALSE(state_within(body.system, bad.q, bad.v, limit));
    EXPECT_TRUE(state_within(body.system, bad.q, bad.v, 2 * limit));

    // The whole body is tested everywhere.
    MechanicalSystem whole = body.system;
    energies::Potential whole_potential;
    whole.potential = &whole_potential;
    EXPECT_FALSE(state_within(whole, s.q, s.v, limit));
    EXPECT_TRUE(state_within(whole, body.rest, VecX::Zero(18), limit));
}

TEST(HeldEntries, TheRmsOfAVectorCountsEachVertexOnce)
{
    SpreadBody body;
    VecX a = VecX::LinSpaced(18, -2.0, 3.1);
    const double counted = a.segment<3>(3).squaredNorm() + a.segment<3>(12).squaredNorm();
    a[0] = NaN;  // not counted here
    EXPECT_DOUBLE_EQ(full_rms(body.system, a), std::sqrt(counted / 18.0));
    // The whole body's, bit for bit as before.
    MechanicalSystem whole = body.system;
    energies::Potential whole_potential;
    whole.potential = &whole_potential;
    const VecX b = VecX::LinSpaced(18, -2.0, 3.1);
    EXPECT_EQ(full_rms(whole, b), std::sqrt(b.squaredNorm() / static_cast<double>(b.size())));
}

TEST(HeldEntries, AStateIsItsOwnCopyBitForBitWithNaNsInIt)
{
    State a{VecX::LinSpaced(6, 0.0, 1.0), VecX::Zero(6), 0.5};
    a.q[2] = NaN;
    const State copy = a;
    EXPECT_FALSE(copy.q == a.q) << "== finds no NaN equal";
    EXPECT_TRUE(same_bits(copy, a));
    State other = a;
    other.v[1] = -0.0;
    EXPECT_FALSE(same_bits(other, a));
    other = a;
    other.t = 0.25;
    EXPECT_FALSE(same_bits(other, a));
    other = a;
    other.q.resize(3);
    EXPECT_FALSE(same_bits(other, a));
}

}  // namespace
}  // namespace sinew::time_integration
