#include <sinew/contact/contact_potential.hpp>

#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <sinew/contact/barrier.hpp>
#include <sinew/contact/friction_potential.hpp>
#include <sinew/fem/hessian_pattern.hpp>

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
            ASSERT_LE(s, 1);
            // Before the time of impact the point is outside; at it, on the surface.
            for (double f : {0.0, 0.25, 0.5, 0.9, 0.99}) {
                Proximity q;
                o->proximity(p + f * s * dp, 10.0, q);
                ASSERT_GT(q.distance, -1e-12) << o->kind() << " s = " << s << " f = " << f;
            }
            if (s < 1) {
                Proximity q;
                o->proximity(p + s * dp, 10.0, q);
                EXPECT_NEAR(q.distance, 0, 1e-9) << o->kind();
                ++hits;
            }
        }
    }
    EXPECT_GT(hits, 20);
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
    // Only vertices clearly outside every obstacle take part (the fixture overlaps some).
    std::vector<int> vertices;
    for (int v = 0; v < nv; ++v) {
        bool outside = true;
        for (const auto& o : obstacles) {
            Proximity near;
            if (o->proximity(mesh.X.row(v).transpose(), 10.0, near) && near.distance < 0.005) outside = false;
        }
        if (outside) vertices.push_back(v);
    }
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
