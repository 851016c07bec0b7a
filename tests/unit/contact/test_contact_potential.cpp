#include <sinew/contact/contact_potential.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/contact/barrier.hpp>
#include <sinew/contact/friction_potential.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/time_integration/implicit_midpoint.hpp>

#include "support/finite_difference.hpp"
#include "unit/fem/fem_fixtures.hpp"

namespace sinew::contact {
namespace {

TEST(Barrier, DerivativesMatchFiniteDifferencesAndVanishAtDhat)
{
    const double dhat = 0.01;
    for (double d : {1e-4, 1e-3, 5e-3, 9e-3, 0.0099}) {
        const double h = 1e-8 * dhat;
        EXPECT_NEAR(barrier_first_derivative(d, dhat), (barrier(d + h, dhat) - barrier(d - h, dhat)) / (2 * h),
                    1e-6 * std::abs(barrier_first_derivative(d, dhat)) + 1e-12);
        EXPECT_NEAR(barrier_second_derivative(d, dhat),
                    (barrier_first_derivative(d + h, dhat) - barrier_first_derivative(d - h, dhat)) / (2 * h),
                    1e-5 * barrier_second_derivative(d, dhat));
        EXPECT_GT(barrier(d, dhat), 0);
        EXPECT_LT(barrier_first_derivative(d, dhat), 0);
        EXPECT_GT(barrier_second_derivative(d, dhat), 0);
    }
    EXPECT_EQ(barrier(dhat, dhat), 0);
    EXPECT_EQ(barrier(0, dhat), std::numeric_limits<double>::infinity());
    EXPECT_NEAR(barrier_first_derivative(dhat * (1 - 1e-9), dhat), 0, 1e-12);  // C¹ at d̂
}

/// The obstacles of the tests, posed off their own frame to exercise the pose transform.
std::vector<std::unique_ptr<Obstacle>> test_obstacles()
{
    std::vector<std::unique_ptr<Obstacle>> list;
    list.push_back(make_half_space(Vec3(0, -0.01, 0), Vec3(0.1, 1, 0.2)));
    list.push_back(make_sphere(Vec3(0.5, 0.3, 0.2), 0.15));
    list.push_back(make_box(Vec3(-0.2, 0.1, -0.1), Vec3(-0.05, 0.3, 0.3)));
    Points V(4, 3);
    V << 0, 0.5, 0, 1, 0.55, 0, 0, 0.52, 1, 1, 0.6, 1;
    Triangles F(2, 3);
    F << 0, 1, 2, 1, 3, 2;
    list.push_back(make_triangle_mesh(V, F));
    Pose pose;
    pose.R = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    pose.t = Vec3(0.02, -0.01, 0.03);
    for (auto& o : list) o->set_pose(pose);
    return list;
}

/// The vertices clearly outside every test obstacle (the fixtures overlap some): those that
/// take part in the contact tests.
std::vector<int> clear_of_obstacles(const Points& X)
{
    const auto obstacles = test_obstacles();
    std::vector<int> vertices;
    for (int v = 0; v < static_cast<int>(X.rows()); ++v) {
        bool outside = true;
        for (const auto& o : obstacles) {
            Proximity near;
            if (o->proximity(X.row(v).transpose(), 10.0, near) && near.distance < 0.005) outside = false;
        }
        if (outside) vertices.push_back(v);
    }
    return vertices;
}

TEST(Obstacles, DistanceDerivativesMatchFiniteDifferencesInEveryRegion)
{
    const auto obstacles = test_obstacles();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.4, 1.2);
    int checked = 0;
    for (const auto& o : obstacles) {
        for (int trial = 0; trial < 300; ++trial) {
            const Vec3 p(u(rng), u(rng) * 0.8, u(rng));
            Proximity near;
            if (!o->proximity(p, 0.25, near) || near.distance < 1e-3) continue;
            auto distance = [&](const VecX& y) {
                Proximity q;
                o->proximity(Vec3(y), 10.0, q);
                return q.distance;
            };
            const VecX g_fd = testing::fd_gradient(distance, p, 1e-7);
            ASSERT_LT(testing::relative_error(near.gradient, g_fd), 1e-5) << o->kind() << " at " << p.transpose();
            const MatX H_fd = testing::fd_jacobian(
                [&](const VecX& y) {
                    Proximity q;
                    o->proximity(Vec3(y), 10.0, q);
                    return VecX(q.gradient);
                },
                p, 1e-6);
            ASSERT_LT((near.hessian - H_fd).norm(), 1e-4 * (1 + H_fd.norm())) << o->kind() << " at " << p.transpose();
            ++checked;
        }
    }
    EXPECT_GT(checked, 150);  // of 900 random points, those inside the 0.25 band
}

TEST(Obstacles, TimeOfImpactIsTheFirstTouchAlongTheSegment)
{
    const auto obstacles = test_obstacles();
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-0.4, 1.2);
    int hits = 0;
    for (const auto& o : obstacles) {
        for (int trial = 0; trial < 400; ++trial) {
            const Vec3 p(u(rng), u(rng) * 0.8, u(rng));
            const Vec3 dp = Vec3(u(rng), u(rng), u(rng)) - p;
            Proximity start;
            if (o->proximity(p, 10.0, start) && start.distance <= 1e-6) continue;
            const double s = o->time_of_impact(p, dp);
            ASSERT_GE(s, 0);
            ASSERT_TRUE(s <= 1 || s == std::numeric_limits<double>::infinity()) << o->kind() << " s = " << s;
            // Before the time of impact the point is outside; at it, on the surface. A segment
            // that never touches stays outside to its end.
            for (double f : {0.0, 0.25, 0.5, 0.9, 0.99, 1.0}) {
                Proximity q;
                o->proximity(p + f * std::min(s, 1.0) * dp, 10.0, q);
                ASSERT_GT(q.distance, s > 1 ? 0.0 : -1e-12) << o->kind() << " s = " << s << " f = " << f;
            }
            if (s <= 1) {
                Proximity q;
                o->proximity(p + s * dp, 10.0, q);
                EXPECT_NEAR(q.distance, 0, 1e-9) << o->kind();
                ++hits;
            }
        }
    }
    EXPECT_GT(hits, 20);
}

// A segment that ends exactly on an obstacle touches it at s = 1, which is not "never": the
// contact's step bound must stop short of it (before, both were 1, the full step was allowed
// and its end evaluated to an infinite barrier).
TEST(Obstacles, ASegmentEndingOnTheSurfaceTouchesItAtItsEnd)
{
    const auto plane = make_half_space(Vec3(0, 0.25, 0), Vec3::UnitY());
    const auto sphere = make_sphere(Vec3::Zero(), 0.25);
    const auto box = make_box(Vec3(-1, -1, -1), Vec3(1, 0.25, 1));
    Points V(3, 3);
    V << -1, 0.25, -1, 1, 0.25, -1, 0, 0.25, 2;
    Triangles F(1, 3);
    F << 0, 1, 2;
    const auto mesh = make_triangle_mesh(V, F);
    const Vec3 p(0, 1, 0), dp(0, -0.75, 0);  // from y = 1 to y = 0.25, where every one begins
    for (const Obstacle* o : {plane.get(), sphere.get(), box.get(), mesh.get()}) {
        EXPECT_EQ(o->time_of_impact(p, dp), 1.0) << o->kind();
        EXPECT_EQ(o->time_of_impact(p, 0.5 * dp), std::numeric_limits<double>::infinity()) << o->kind();
    }
    ContactPotential contact({0}, 0.05, 1.0);
    contact.add_obstacle(make_half_space(Vec3(0, 0.25, 0), Vec3::UnitY()), 0);
    EXPECT_DOUBLE_EQ(contact.max_step_size(p, dp), 0.8) << "the end touches: the bound stops short of it";
    EXPECT_EQ(contact.max_step_size(p, 0.5 * dp), 1.0) << "clear to the end: no bound";
    EXPECT_EQ(contact.value(p + dp), std::numeric_limits<double>::infinity());
}

MatX dense_symmetric(const Eigen::SparseMatrix<double>& H)
{
    return MatX(Eigen::SparseMatrix<double>(H.selfadjointView<Eigen::Upper>()));
}

TEST(ContactPotential, GradientAndHessianMatchFiniteDifferencesAndStepsStayFeasible)
{
    auto mesh = testing::jittered_block(2, 2, 2, 0.1, 5);
    mesh.X.rowwise() += Eigen::RowVector3d(0.3, 0.0, 0.2);  // near all four obstacles
    const int nv = static_cast<int>(mesh.X.rows());
    auto obstacles = test_obstacles();
    const std::vector<int> vertices = clear_of_obstacles(mesh.X);
    ContactPotential contact(vertices, 0.05, 30.0);
    for (auto& o : obstacles) contact.add_obstacle(std::move(o), 0.3);
    VecX x = flatten(mesh.X);
    ASSERT_TRUE(std::isfinite(contact.value(x))) << "the fixture must start feasible";
    ASSERT_FALSE(contact.active_pairs(x).empty()) << "the fixture must have active pairs";

    VecX g = VecX::Zero(x.size());
    contact.add_gradient(x, 1.0, g);
    const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return contact.value(y); }, x, 1e-8);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-5);

    const fem::HessianPattern pattern(mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX g2 = VecX::Zero(x.size());
    contact.add_gradient_hessian(x, 1.0, g2, pattern, std::span<double>(H.valuePtr(), H.nonZeros()),
                                 PsdProjection::NONE);
    const MatX H_fd = testing::fd_jacobian(
        [&](const VecX& y) {
            VecX gy = VecX::Zero(y.size());
            contact.add_gradient(y, 1.0, gy);
            return gy;
        },
        x, 1e-8);
    EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-4);

    // Along any direction, the bounded step stays strictly feasible.
    std::mt19937 rng(6);
    std::normal_distribution<double> n(0, 0.3);
    for (int trial = 0; trial < 50; ++trial) {
        const VecX dx = VecX::NullaryExpr(x.size(), [&] { return n(rng); });
        const double alpha = contact.max_step_size(x, dx);
        ASSERT_GT(alpha, 0);
        EXPECT_GT(contact.min_distance(x + alpha * dx), 0) << "trial " << trial;
    }
}

// The implicit midpoint rule evaluates contact and friction at the step's end, 2x − qₙ, as
// functions of the midpoint x: their derivatives are the chain rule's (2∇, 4∇²), and the step
// bound keeps the end clear.
TEST(ContactPotential, AtTheStepEndOfAMidpointStepItsDerivativesAreTheChainRules)
{
    auto mesh = testing::jittered_block(2, 2, 2, 0.1, 5);
    mesh.X.rowwise() += Eigen::RowVector3d(0.3, 0.0, 0.2);  // near all four obstacles
    const int nv = static_cast<int>(mesh.X.rows());
    auto obstacles = test_obstacles();
    ContactPotential contact(clear_of_obstacles(mesh.X), 0.05, 30.0);
    for (auto& o : obstacles) contact.add_obstacle(std::move(o), 0.3);
    const VecX end = flatten(mesh.X);
    std::mt19937 rng(8);
    std::normal_distribution<double> n(0, 0.002);
    const VecX start = end - 2 * VecX::NullaryExpr(end.size(), [&] { return n(rng); });
    const VecX x = 0.5 * (start + end);  // the midpoint whose end is the fixture
    const fem::HessianPattern pattern(mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));

    FrictionPotential friction(1e-3);
    friction.lag(contact, contact.active_pairs(start), std::vector<Vec3>(contact.active_pairs(start).size(), Vec3(0.001, 0, 0)),
                 start, 0.01);
    for (const energies::PotentialTerm* term : {static_cast<const energies::PotentialTerm*>(&contact),
                                                static_cast<const energies::PotentialTerm*>(&friction)}) {
        SCOPED_TRACE(std::string(term->name()));
        ASSERT_TRUE(term->acts_on_step_end());
        const time_integration::TermAtStepEnd at_end(*term, start);
        EXPECT_NEAR(at_end.value(x), term->value(end), 1e-12 * term->value(end));
        ASSERT_GT(at_end.value(x), 0) << "the fixture must be in contact";

        VecX g = VecX::Zero(x.size());
        at_end.add_gradient(x, 1.0, g);
        const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return at_end.value(y); }, x, 1e-8);
        EXPECT_LT(testing::relative_error(g, g_fd), 1e-5);

        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        VecX g2 = VecX::Zero(x.size());
        at_end.add_gradient_hessian(x, 1.0, g2, pattern, std::span<double>(H.valuePtr(), H.nonZeros()),
                                    PsdProjection::NONE);
        EXPECT_LT(testing::relative_error(g2, g), 1e-14);
        const MatX H_fd = testing::fd_jacobian(
            [&](const VecX& y) {
                VecX gy = VecX::Zero(y.size());
                at_end.add_gradient(y, 1.0, gy);
                return gy;
            },
            x, 1e-8);
        EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-4);
    }

    const time_integration::TermAtStepEnd at_end(contact, start);
    std::normal_distribution<double> direction(0, 0.3);
    for (int trial = 0; trial < 50; ++trial) {
        const VecX dx = VecX::NullaryExpr(x.size(), [&] { return direction(rng); });
        const double alpha = at_end.max_step_size(x, dx);
        ASSERT_GT(alpha, 0);
        EXPECT_GT(contact.min_distance(2 * (x + alpha * dx) - start), 0) << "trial " << trial;
    }
}

// A distributed run gives each rank the surface vertices it owns (keep_terms_of,
// keep_pairs_of) and sums the parts (distributed/surface_share.hpp): for any split of the
// surface, the parts' values, gradients and Hessians must sum to the whole body's, each
// gradient block must come from one part alone, and the step bound must be the smallest part's;
// the per-step queries (the active pairs, the smallest gap, the obstacles' forces) are the part's,
// and the parts' together are the whole body's.
// The smallest gap is exact whether some vertex is within d̂ (where the searches are culled) or
// every vertex is far (where each search is cut off at the gap found so far, and a mesh
// obstacle's bounding box orders and skips the vertices): the minimum over every vertex and
// obstacle of an unbounded search, bit for bit, with each obstacle alone and all together.
TEST(ContactPotential, TheSmallestGapIsTheSmallestOfEveryUnboundedSearch)
{
    const auto mesh = testing::jittered_block(3, 2, 2, 0.1, 7);
    const VecX rest = flatten(mesh.X);
    std::vector<int> vertices(static_cast<std::size_t>(mesh.X.rows()));
    std::iota(vertices.begin(), vertices.end(), 0);
    const double dhat = 0.01;
    const int num_obstacles = static_cast<int>(test_obstacles().size());
    int near_cases = 0, far_cases = 0;
    for (int only = -1; only < num_obstacles; ++only) {  // -1: all of them
        ContactPotential contact(vertices, dhat, 1.0);
        auto obstacles = test_obstacles();
        for (int o = 0; o < num_obstacles; ++o)
            if (only < 0 || o == only) contact.add_obstacle(std::move(obstacles[static_cast<std::size_t>(o)]), 0.0);
        for (const Vec3& offset : {Vec3(0.3, 0.75, 0.2), Vec3(0.1, 1.5, -0.4), Vec3(2, 3, 1), Vec3(0.35, 0.02, 0.3),
                                   Vec3(-1, -2, 0.5), Vec3(0.4, 0.61, 0.5)}) {
            VecX x = rest;
            for (Eigen::Index v = 0; v < mesh.X.rows(); ++v) x.segment<3>(3 * v) += offset;
            double expected = std::numeric_limits<double>::infinity();
            for (const ContactObstacle& o : contact.obstacles())
                for (int v : vertices) {
                    Proximity near;
                    if (o.obstacle->proximity(x.segment<3>(3 * v), std::numeric_limits<double>::infinity(), near))
                        expected = std::min(expected, near.distance);
                }
            EXPECT_EQ(contact.min_distance(x), expected) << "obstacle " << only << ", offset " << offset.transpose();
            (expected < dhat ? near_cases : far_cases) += 1;
        }
    }
    EXPECT_GT(near_cases, 0);
    EXPECT_GT(far_cases, 10);
}

TEST(ContactPotential, PartsKeepingSomeVerticesSumToTheWhole)
{
    auto mesh = testing::jittered_block(2, 2, 2, 0.1, 5);
    mesh.X.rowwise() += Eigen::RowVector3d(0.3, 0.0, 0.2);  // near all four obstacles
    const int nv = static_cast<int>(mesh.X.rows());
    const std::vector<int> surface = clear_of_obstacles(mesh.X);
    const auto make_contact = [&] {
        auto contact = std::make_unique<ContactPotential>(surface, 0.05, 30.0);
        for (auto& o : test_obstacles()) contact->add_obstacle(std::move(o), 0.3);
        return contact;
    };
    const auto whole = make_contact();
    const VecX x = flatten(mesh.X);
    ASSERT_GE(whole->active_pairs(x).size(), 4u) << "the fixture must have active pairs";

    // Three parts, the vertices dealt out in turn (so each part has active ones).
    constexpr int parts = 3;
    std::vector<std::unique_ptr<ContactPotential>> part;
    std::vector<FrictionPotential> friction(parts + 1, FrictionPotential(0.01));
    std::vector<int> part_of(static_cast<std::size_t>(nv), -1);
    for (int p = 0; p < parts; ++p) {
        std::vector<int> kept;
        for (std::size_t i = static_cast<std::size_t>(p); i < surface.size(); i += parts) {
            kept.push_back(surface[i]);
            part_of[static_cast<std::size_t>(surface[i])] = p;
        }
        part.push_back(make_contact());
        part.back()->keep_terms_of(kept);
        EXPECT_FALSE(part.back()->keeps_all_terms());
        EXPECT_EQ(part.back()->term_vertices(), kept);
        EXPECT_EQ(part.back()->surface_vertices(), surface) << "what can touch is still the whole surface";
        friction[static_cast<std::size_t>(p)].keep_pairs_of([&part_of, p](int v) {
            return part_of[static_cast<std::size_t>(v)] == p;
        });
    }
    // The per-step queries cover each part's vertices: its pairs are the whole's pairs of its
    // vertices, in the same order, and the smallest of the parts' gaps is the whole's.
    const auto pairs = whole->active_pairs(x);
    std::size_t pairs_in_parts = 0;
    double smallest_gap = std::numeric_limits<double>::infinity();
    Vec3 force_sum = Vec3::Zero();
    for (int p = 0; p < parts; ++p) {
        const ContactPotential& contact = *part[static_cast<std::size_t>(p)];
        std::vector<int> expected, found;
        for (const ContactPotential::Pair& pair : pairs)
            if (part_of[static_cast<std::size_t>(pair.vertex)] == p) expected.push_back(pair.vertex);
        for (const ContactPotential::Pair& pair : contact.active_pairs(x)) found.push_back(pair.vertex);
        EXPECT_EQ(found, expected) << "part " << p;
        EXPECT_FALSE(found.empty()) << "part " << p << " must have active pairs";
        pairs_in_parts += found.size();
        smallest_gap = std::min(smallest_gap, contact.min_distance(x));
        for (const Vec3& f : contact.obstacle_forces(x)) force_sum += f;
        // Each part lags the friction pairs it finds, as a rank does (Model::begin_step).
        const auto own_pairs = contact.active_pairs(x);
        friction[static_cast<std::size_t>(p)].lag(contact, own_pairs, std::vector<Vec3>(own_pairs.size(), Vec3::Zero()),
                                                  x, 0.01);
    }
    EXPECT_EQ(pairs_in_parts, pairs.size());
    EXPECT_EQ(smallest_gap, whole->min_distance(x)) << "each gap is found by one part, exactly";
    Vec3 whole_force = Vec3::Zero();
    for (const Vec3& f : whole->obstacle_forces(x)) whole_force += f;
    EXPECT_LT((force_sum - whole_force).norm(), 1e-12 * whole_force.norm());
    FrictionPotential& whole_friction = friction.back();  // keeps every pair
    whole_friction.lag(*whole, pairs, std::vector<Vec3>(pairs.size(), Vec3::Zero()), x, 0.01);

    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2e-3, 2e-3);
    const VecX y = x + VecX::NullaryExpr(x.size(), [&] { return u(rng); });
    const fem::HessianPattern pattern(mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));
    const auto gradient_hessian = [&](const energies::PotentialTerm& term, VecX& g) {
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        g = VecX::Zero(y.size());
        term.add_gradient_hessian(y, 1.0, g, pattern, std::span<double>(H.valuePtr(), H.nonZeros()),
                                  PsdProjection::CLAMP);
        return H;
    };
    std::mt19937 direction_rng(12);
    std::normal_distribution<double> n(0, 0.3);
    const VecX dx = VecX::NullaryExpr(x.size(), [&] { return n(direction_rng); });
    for (const bool is_friction : {false, true}) {
        const energies::PotentialTerm& whole_term =
            is_friction ? static_cast<const energies::PotentialTerm&>(whole_friction) : *whole;
        VecX g_whole;
        const Eigen::SparseMatrix<double> H_whole = gradient_hessian(whole_term, g_whole);
        double value = 0, step = 1;
        VecX g_sum = VecX::Zero(y.size());
        Eigen::SparseMatrix<double> H_sum = 0 * H_whole;
        std::vector<int> blocks_from(static_cast<std::size_t>(nv), 0);
        for (int p = 0; p < parts; ++p) {
            const energies::PotentialTerm& term =
                is_friction ? static_cast<const energies::PotentialTerm&>(friction[static_cast<std::size_t>(p)])
                            : *part[static_cast<std::size_t>(p)];
            value += term.value(y);
            step = std::min(step, term.max_step_size(y, dx));
            VecX g;
            H_sum += gradient_hessian(term, g);
            g_sum += g;
            for (int v = 0; v < nv; ++v) blocks_from[static_cast<std::size_t>(v)] += g.segment<3>(3 * v) != Vec3::Zero();
        }
        const char* name = is_friction ? "friction" : "contact";
        ASSERT_GT(g_whole.norm(), 0) << name;
        EXPECT_NEAR(value, whole_term.value(y), 1e-12 * std::abs(whole_term.value(y))) << name;
        EXPECT_EQ(g_sum, g_whole) << name << ": each block is one part's, so the sum is exact";
        EXPECT_LT((dense_symmetric(H_sum) - dense_symmetric(H_whole)).norm(), 1e-12 * dense_symmetric(H_whole).norm())
            << name;
        EXPECT_EQ(step, whole_term.max_step_size(y, dx)) << name;
        EXPECT_LE(*std::max_element(blocks_from.begin(), blocks_from.end()), 1) << name;
    }
    // A bound stricter than 1 comes from the part that holds the vertex closing in.
    EXPECT_LT(whole->max_step_size(y, dx), 1.0);

    const std::vector<int> but_last(surface.begin(), surface.end() - 1);
    ContactPotential bad(but_last, 0.05, 30.0);
    EXPECT_THROW(bad.keep_terms_of({surface[0], surface[0]}), Error) << "a vertex named twice";
    EXPECT_THROW(bad.keep_terms_of({surface.back()}), Error) << "a vertex off its surface";
    EXPECT_TRUE(bad.keeps_all_terms()) << "a refused choice changes nothing";
    ContactPotential none(surface, 0.05, 30.0);
    for (auto& o : test_obstacles()) none.add_obstacle(std::move(o), 0.3);
    none.keep_terms_of({});
    EXPECT_EQ(none.value(y), 0);
    EXPECT_TRUE(none.active_pairs(y).empty());
    EXPECT_EQ(none.min_distance(y), std::numeric_limits<double>::infinity()) << "nothing of a part's to be near";
    EXPECT_EQ(none.max_step_size(y, dx), 1.0) << "a part with no vertices bounds nothing";
}

TEST(FrictionPotential, GradientAndHessianMatchFiniteDifferencesAndForceIsBounded)
{
    const double e = 1e-3;
    for (double y : {0.0, 1e-5, 5e-4, 0.999e-3, 2e-3, 1.0}) {
        if (y > 0) {
            const double h = 1e-9;
            EXPECT_NEAR(friction_f1_over_y(y, e) * y, (friction_f0(y + h, e) - friction_f0(y - h, e)) / (2 * h), 1e-5);
        }
        EXPECT_LE(friction_f1_over_y(y, e) * y, 1 + 1e-12);  // |force| ≤ μλ
    }
    EXPECT_NEAR(friction_f0(e * (1 - 1e-12), e), e, 1e-12);  // continuous at ε

    auto mesh = testing::jittered_block(1, 1, 1, 0.0, 1);
    mesh.X.rowwise() += Eigen::RowVector3d(0, 0.004, 0);  // the bottom face 4 mm above the ground
    const int nv = static_cast<int>(mesh.X.rows());
    std::vector<int> vertices(nv);
    std::iota(vertices.begin(), vertices.end(), 0);
    ContactPotential contact(vertices, 0.01, 500.0);
    contact.add_obstacle(make_half_space(Vec3::Zero(), Vec3::UnitY()), 0.5);
    const VecX x0 = flatten(mesh.X);
    FrictionPotential friction(0.01);
    const auto pairs = contact.active_pairs(x0);
    ASSERT_EQ(pairs.size(), 4u);  // the bottom face
    friction.lag(contact, pairs, std::vector<Vec3>(pairs.size(), Vec3::Zero()), x0, 0.01);
    VecX x = x0;
    // Slide some bottom vertices below and some above the sticking threshold ε_v h = 1e-4 m.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3e-4, 3e-4);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += u(rng);
    VecX g = VecX::Zero(x.size());
    friction.add_gradient(x, 1.0, g);
    const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return friction.value(y); }, x, 1e-9);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-5);
    const fem::HessianPattern pattern(mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX g2 = VecX::Zero(x.size());
    friction.add_gradient_hessian(x, 1.0, g2, pattern, std::span<double>(H.valuePtr(), H.nonZeros()),
                                  PsdProjection::NONE);
    const MatX H_fd = testing::fd_jacobian(
        [&](const VecX& y) {
            VecX gy = VecX::Zero(y.size());
            friction.add_gradient(y, 1.0, gy);
            return gy;
        },
        x, 1e-9);
    EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-4);
    // Every friction force is tangential and at most μλ.
    for (const auto& p : friction.pairs()) {
        const Vec3 f = -g.segment<3>(3 * p.vertex);
        EXPECT_LE(f.norm(), p.mu_lambda * (1 + 1e-9));
        EXPECT_NEAR(f.y(), 0, 1e-12 * (1 + p.mu_lambda));
    }
}

}  // namespace
}  // namespace sinew::contact
