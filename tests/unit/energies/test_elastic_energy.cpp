#include <sinew/energies/elastic_energy.hpp>

#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include <sinew/common/parallel.hpp>
#include <sinew/energies/gravity.hpp>
#include <sinew/energies/nodal_forces.hpp>
#include <sinew/energies/potential.hpp>
#include <sinew/energies/spring_handles.hpp>
#include <sinew/materials/lame.hpp>

#include "support/finite_difference.hpp"
#include "support/part_sums.hpp"
#include "unit/fem/fem_fixtures.hpp"

namespace sinew::energies {
namespace {

/// A jittered block split into two material blocks with heterogeneous parameters per element.
struct Body {
    testing::SmallMesh mesh;
    std::unique_ptr<ElasticEnergy> elastic;
};

Body make_body(const std::string& model, unsigned seed)
{
    Body body;
    body.mesh = testing::jittered_block(2, 2, 1, 0.15, seed);
    const int nt = static_cast<int>(body.mesh.T.rows());
    std::vector<MaterialBlock> blocks(2);
    for (int b = 0; b < 2; ++b) {
        blocks[b].material = materials::make_material(model);
        for (int e = b; e < nt; e += 2) blocks[b].elements.push_back(e);
        const auto n = static_cast<Eigen::Index>(blocks[b].elements.size());
        blocks[b].parameters.resize(n, static_cast<Eigen::Index>(blocks[b].material->num_parameters()));
        for (Eigen::Index i = 0; i < n; ++i) {
            const auto lame = materials::lame_from_young_poisson(1e4 * (1 + b + 0.1 * double(i)), 0.3 + 0.01 * b);
            const auto row = blocks[b].material->parameters_from_lame(lame.mu, lame.lambda);
            for (std::size_t k = 0; k < row.size(); ++k) blocks[b].parameters(i, static_cast<Eigen::Index>(k)) = row[k];
        }
    }
    body.elastic = std::make_unique<ElasticEnergy>(body.mesh.X, body.mesh.T,
                                                   fem::rest_shape(body.mesh.X, body.mesh.T), std::move(blocks));
    return body;
}

/// The full symmetric matrix of an upper-triangle-stored sparse matrix.
MatX dense_symmetric(const Eigen::SparseMatrix<double>& H)
{
    return MatX(Eigen::SparseMatrix<double>(H.selfadjointView<Eigen::Upper>()));
}

VecX deformed(const testing::SmallMesh& mesh, unsigned seed, double amplitude)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    VecX x = flatten(mesh.X);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += u(rng);
    return x;
}

class ElasticEnergyFd : public ::testing::TestWithParam<std::string> {};

// The assembled gradient is the finite-difference gradient of the assembled energy, and the
// assembled (unprojected) Hessian is the finite-difference Jacobian of the gradient, for every
// material, with heterogeneous parameters and some DOFs fixed.
TEST_P(ElasticEnergyFd, GlobalGradientAndHessianMatchFiniteDifferences)
{
    Body body = make_body(GetParam(), 3);
    const int nv = static_cast<int>(body.mesh.X.rows());
    const VecX x = deformed(body.mesh, 4, 0.01);
    ASSERT_TRUE(std::isfinite(body.elastic->value(x)));

    VecX g = VecX::Zero(x.size());
    body.elastic->add_gradient(x, 1.0, g);
    const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return body.elastic->value(y); }, x, 1e-7);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-6) << GetParam();

    std::vector<bool> fixed(x.size(), false);
    fixed[0] = fixed[1] = fixed[2] = fixed[7] = true;
    const fem::DofMap dofs(fixed);
    const fem::HessianPattern pattern(body.mesh.T, nv, dofs);
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX g2 = VecX::Zero(x.size());
    body.elastic->add_gradient_hessian(x, 1.0, g2, pattern,
                                       std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                       PsdProjection::NONE);
    EXPECT_LT(testing::relative_error(g2, g), 1e-13);
    const MatX H_full = dense_symmetric(H);
    auto free_gradient = [&](const VecX& y_free) {
        VecX y = x;
        dofs.scatter_free(y_free, y);
        VecX gy = VecX::Zero(y.size());
        body.elastic->add_gradient(y, 1.0, gy);
        return dofs.restrict_to_free(gy);
    };
    const MatX H_fd = testing::fd_jacobian(free_gradient, dofs.restrict_to_free(x), 1e-7);
    EXPECT_LT(testing::relative_error(H_full, H_fd), 1e-6) << GetParam();
}

TEST_P(ElasticEnergyFd, ProjectedHessianIsPositiveSemidefinite)
{
    Body body = make_body(GetParam(), 5);
    const int nv = static_cast<int>(body.mesh.X.rows());
    const VecX x = deformed(body.mesh, 6, 0.03);
    const fem::HessianPattern pattern(body.mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX g = VecX::Zero(x.size());
    body.elastic->add_gradient_hessian(x, 1.0, g, pattern,
                                       std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                       PsdProjection::CLAMP);
    const MatX dense = dense_symmetric(H);
    const double min_eigenvalue = Eigen::SelfAdjointEigenSolver<MatX>(dense).eigenvalues().minCoeff();
    EXPECT_GT(min_eigenvalue, -1e-9 * dense.norm()) << GetParam();
}

TEST_P(ElasticEnergyFd, SameBitsWithOneAndTwoThreads)
{
    Body body = make_body(GetParam(), 7);
    const int nv = static_cast<int>(body.mesh.X.rows());
    const VecX x = deformed(body.mesh, 8, 0.01);
    const fem::HessianPattern pattern(body.mesh.T, nv, fem::DofMap(std::vector<bool>(x.size(), false)));
    auto evaluate = [&](std::size_t threads) {
        ThreadLimit limit(threads);
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        VecX g = VecX::Zero(x.size());
        body.elastic->add_gradient_hessian(x, 1.0, g, pattern,
                                           std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                           PsdProjection::CLAMP);
        return std::make_tuple(body.elastic->value(x), g, VecX(Eigen::Map<VecX>(H.valuePtr(), H.nonZeros())));
    };
    const auto [E1, g1, H1] = evaluate(1);
    const auto [E2, g2, H2] = evaluate(2);
    EXPECT_EQ(E1, E2);
    EXPECT_TRUE(g1 == g2);
    EXPECT_TRUE(H1 == H2);
}

INSTANTIATE_TEST_SUITE_P(EveryMaterial, ElasticEnergyFd, ::testing::ValuesIn(materials::available_materials()),
                         [](const auto& test_info) { return test_info.param; });

TEST(ElasticEnergy, RigidMotionCostsNothingAndInversionIsInfinite)
{
    Body body = make_body("neo_hookean", 9);
    const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    Points moved = (body.mesh.X * R.transpose()).rowwise() + Eigen::RowVector3d(1, -2, 3);
    EXPECT_NEAR(body.elastic->value(flatten(moved)), 0.0, 1e-9);
    Points mirrored = body.mesh.X;
    mirrored.col(0) *= -1;  // every tet inverted
    EXPECT_EQ(body.elastic->value(flatten(mirrored)), std::numeric_limits<double>::infinity());
}

TEST(ElasticEnergy, EveryTetNeedsExactlyOneMaterial)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0, 1);
    std::vector<MaterialBlock> blocks(1);
    blocks[0].material = materials::make_material("stvk");
    blocks[0].elements = {0, 1, 2, 3, 4};  // tet 5 missing
    blocks[0].parameters = ParameterRows::Constant(5, 2, 1000.0);
    EXPECT_THROW(ElasticEnergy(mesh.X, mesh.T, fem::rest_shape(mesh.X, mesh.T), blocks), Error);
    blocks[0].elements.push_back(0);  // tet 0 twice
    blocks[0].parameters = ParameterRows::Constant(6, 2, 1000.0);
    EXPECT_THROW(ElasticEnergy(mesh.X, mesh.T, fem::rest_shape(mesh.X, mesh.T), blocks), Error);
}

// A Hessian pattern of other elements (a distributed rank's share, or the element-free pattern
// of a model built without the whole body's Hessian) would scatter into wrong entries: refused.
TEST(ElasticEnergy, AHessianPatternOfOtherElementsIsRefused)
{
    Body body = make_body("neo_hookean", 4);
    const int n = static_cast<int>(body.mesh.X.rows());
    const fem::DofMap dofs(std::vector<bool>(static_cast<std::size_t>(3 * n), false));
    fem::HessianShare share{{0, 1}, std::vector<char>(static_cast<std::size_t>(n), 1)};
    for (const fem::HessianPattern& pattern :
         {fem::HessianPattern(body.mesh.T, n, dofs, share), fem::HessianPattern(Tets(), n, dofs)}) {
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        VecX g = VecX::Zero(3 * n);
        EXPECT_THROW(body.elastic->add_gradient_hessian(flatten(body.mesh.X), 1.0, g, pattern,
                                                        std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                                        materials::PsdProjection::CLAMP),
                     Error);
    }
}

TEST(ExternalPotentials, GradientsAndHessiansMatchFiniteDifferences)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0.1, 2);
    const int nv = static_cast<int>(mesh.X.rows());
    Potential potential;
    potential.add(std::make_unique<Gravity>(VecX::LinSpaced(nv, 1, 2), Vec3(0.5, -9.81, 1)));
    auto& forces = potential.add(std::make_unique<NodalForces>(nv));
    forces.add_force(3, Vec3(1, 2, 3));
    auto& springs = potential.add(std::make_unique<SpringHandles>(nv));
    const int id = springs.attach(5, Vec3(0.3, 0.4, 0.5), 250.0);
    springs.attach(2, Vec3(-1, 0, 0), 10.0);
    springs.move(id, Vec3(0.2, 0.4, 0.6));
    const VecX x = deformed(mesh, 3, 0.05);

    VecX g = VecX::Zero(x.size());
    potential.add_gradient(x, 1.0, g);
    const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return potential.value(y); }, x, 1e-6);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-8);

    const fem::DofMap dofs(std::vector<bool>(x.size(), false));
    const fem::HessianPattern pattern(mesh.T, nv, dofs);
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX g2 = VecX::Zero(x.size());
    potential.add_gradient_hessian(x, 1.0, g2, pattern,
                                   std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                   PsdProjection::NONE);
    const MatX H_fd = testing::fd_jacobian(
        [&](const VecX& y) {
            VecX gy = VecX::Zero(y.size());
            potential.add_gradient(y, 1.0, gy);
            return gy;
        },
        x, 1e-6);
    EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-8);

    springs.release(id);
    EXPECT_EQ(springs.handles().size(), 1u);
    EXPECT_THROW(springs.release(id), Error);
    EXPECT_THROW(springs.attach(nv, Vec3::Zero(), 1.0), Error);
    EXPECT_THROW(springs.attach(0, Vec3::Zero(), -1.0), Error);
}

// Gravity, nodal forces and springs on two processes: each counts the vertices it owns, and the
// two parts sum to the whole term with nothing counted twice or left out. The part touches
// only its vertices' gradient entries and Hessian blocks.
// Only the loaded vertices are stored: the force of one never loaded is zero, repeated loads
// add up, and the whole 3#V vector is made on request.
TEST(NodalForces, HoldsTheLoadedVerticesAloneAndRefusesOneOutOfRange)
{
    const int nv = 10;
    NodalForces forces(nv);
    const Vec3 a(1, 2, 3), b(-4, 0.5, 2), c(0.25, -1, 0);
    forces.add_force(7, a);
    forces.add_force(2, b);
    forces.add_force(7, c);
    EXPECT_EQ(forces.force(7), a + c);
    EXPECT_EQ(forces.force(2), b);
    EXPECT_EQ(forces.force(0), Vec3::Zero());
    VecX expected = VecX::Zero(3 * nv);
    expected.segment<3>(6) = b;
    expected.segment<3>(21) = a + c;
    EXPECT_EQ(forces.forces(), expected);

    const VecX x = VecX::LinSpaced(3 * nv, -1, 2);
    EXPECT_DOUBLE_EQ(forces.value(x), -expected.dot(x));
    VecX g = VecX::Ones(3 * nv);
    forces.add_gradient(x, 2.0, g);
    EXPECT_EQ(g, (VecX::Ones(3 * nv) - 2.0 * expected).eval());
    forces.set_scale(0.5);
    EXPECT_DOUBLE_EQ(forces.value(x), -0.5 * expected.dot(x));

    // A process counting vertex 2 alone.
    forces.count_only({0, 1, 2, 3});
    EXPECT_DOUBLE_EQ(forces.value(x), -0.5 * b.dot(x.segment<3>(6)));
    g = VecX::Zero(3 * nv);
    forces.add_gradient(x, 1.0, g);
    VecX counted = VecX::Zero(3 * nv);
    counted.segment<3>(6) = -0.5 * b;
    EXPECT_EQ(g, counted);

    EXPECT_THROW(forces.add_force(nv, a), Error);
    EXPECT_THROW(forces.add_force(-1, a), Error);
}

TEST(VertexTerms, PartsOnDisjointVerticesSumToTheWholeTerm)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0.1, 2);
    const int nv = static_cast<int>(mesh.X.rows());
    const VecX x = deformed(mesh, 3, 0.05);
    const fem::DofMap dofs(std::vector<bool>(x.size(), false));
    const fem::HessianPattern pattern(mesh.T, nv, dofs);
    std::vector<int> even, odd;
    for (int v = 0; v < nv; ++v) (v % 2 == 0 ? even : odd).push_back(v);

    struct Evaluation {
        std::vector<double> terms;
        VecX gradient;
        MatX H;
    };
    // Springs on vertices 2 (even) and 5 (odd, two of them), forces on 3 (odd) and 4 (even).
    const auto evaluate = [&](const std::vector<int>* counted) {
        Potential potential;
        std::vector<VertexTerm*> terms;
        terms.push_back(&potential.add(std::make_unique<Gravity>(VecX::LinSpaced(nv, 1, 2), Vec3(0.5, -9.81, 1))));
        auto& forces = potential.add(std::make_unique<NodalForces>(nv));
        forces.add_force(3, Vec3(1, 2, 3));
        forces.add_force(4, Vec3(-2, 0.5, 1));
        terms.push_back(&forces);
        auto& springs = potential.add(std::make_unique<SpringHandles>(nv));
        springs.attach(5, Vec3(0.3, 0.4, 0.5), 250.0);
        springs.attach(2, Vec3(-1, 0, 0), 10.0);
        springs.attach(5, Vec3(0, 1, 0), 40.0);
        terms.push_back(&springs);
        if (counted != nullptr)
            for (VertexTerm* term : terms) term->count_only(*counted);
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        Evaluation e{potential.term_values(x), VecX::Zero(x.size()), {}};
        potential.add_gradient_hessian(x, 0.5, e.gradient, pattern,
                                       std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                       PsdProjection::NONE);
        VecX g = VecX::Zero(x.size());
        potential.add_gradient(x, 0.5, g);
        EXPECT_EQ(g, e.gradient);
        e.H = dense_symmetric(H);
        return e;
    };
    const Evaluation whole = evaluate(nullptr), of_even = evaluate(&even), of_odd = evaluate(&odd);
    for (std::size_t t = 0; t < whole.terms.size(); ++t) {
        EXPECT_NE(of_even.terms[t], 0.0) << t;
        EXPECT_NE(of_odd.terms[t], 0.0) << t;
        EXPECT_NEAR(of_even.terms[t] + of_odd.terms[t], whole.terms[t], 1e-13 * std::abs(whole.terms[t])) << t;
    }
    EXPECT_LT((of_even.gradient + of_odd.gradient - whole.gradient).norm(), 1e-14 * whole.gradient.norm());
    EXPECT_LT((of_even.H + of_odd.H - whole.H).norm(), 1e-14 * whole.H.norm());
    for (int v = 0; v < nv; ++v) {
        const Evaluation& other = v % 2 == 0 ? of_odd : of_even;
        EXPECT_TRUE(other.gradient.segment<3>(3 * v).isZero(0)) << "vertex " << v;
        EXPECT_TRUE((other.H.block<3, 3>(3 * v, 3 * v).isZero(0))) << "vertex " << v;
    }

    Gravity gravity(VecX::Ones(nv), Vec3(0, -9.81, 0));
    EXPECT_THROW(gravity.count_only({0, 2, 1}), Error);
    EXPECT_THROW(gravity.count_only({0, 1, 1}), Error);
    EXPECT_THROW(gravity.count_only({0, nv}), Error);
    EXPECT_THROW(gravity.count_only({-1}), Error);
    EXPECT_EQ(gravity.counted_vertices(), nullptr);
    gravity.count_only({});
    EXPECT_EQ(gravity.value(x), 0.0);
}

using testing::CopiesOfOnePart;

// A potential whose terms are a process's parts sums each evaluation once, all terms together
// (one exchange, whatever the number of terms), and adds the sum to what the gradient held;
// the Hessian stays the process's part (the linear solver sums the matrices).
TEST(Potential, APotentialOfPartsSumsEachEvaluationOnceForAllItsTerms)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0.1, 2);
    const int nv = static_cast<int>(mesh.X.rows());
    Potential potential;
    potential.add(std::make_unique<Gravity>(VecX::LinSpaced(nv, 1, 2), Vec3(0.5, -9.81, 1)));
    potential.add(std::make_unique<SpringHandles>(nv)).attach(5, Vec3(0.3, 0.4, 0.5), 250.0);
    potential.add(std::make_unique<NodalForces>(nv)).add_force(3, Vec3(1, 2, 3));
    const VecX x = deformed(mesh, 3, 0.05), dx = deformed(mesh, 4, 0.05);
    const fem::DofMap dofs(std::vector<bool>(x.size(), false));
    const fem::HessianPattern pattern(mesh.T, nv, dofs);
    const VecX held = VecX::LinSpaced(x.size(), -1, 1);  // what the gradient holds before

    struct Evaluation {
        double value;
        std::vector<double> terms;
        VecX gradient, gradient_of_hessian_call;
        Eigen::SparseMatrix<double> H;
        double bound;
    };
    const auto evaluate = [&] {
        Evaluation e{potential.value(x), potential.term_values(x), held, held, pattern.make_matrix(),
                     potential.max_step_size(x, dx)};
        potential.add_gradient(x, 0.5, e.gradient);
        potential.add_gradient_hessian(x, 0.5, e.gradient_of_hessian_call, pattern,
                                       std::span<double>(e.H.valuePtr(), static_cast<std::size_t>(e.H.nonZeros())),
                                       PsdProjection::NONE);
        return e;
    };
    const Evaluation whole = evaluate();
    EXPECT_EQ(whole.bound, 1.0);

    const CopiesOfOnePart three(3, 0.25);
    potential.sum_parts_with(&three);
    EXPECT_EQ(potential.part_sums(), &three);
    const Evaluation parts = evaluate();
    EXPECT_EQ(three.exchanges, 5);  // value, term values, gradient, gradient with Hessian, bound
    EXPECT_NEAR(parts.value, 3 * whole.value, 1e-12 * std::abs(whole.value));
    ASSERT_EQ(parts.terms.size(), 3u);
    for (std::size_t t = 0; t < 3; ++t) EXPECT_DOUBLE_EQ(parts.terms[t], 3 * whole.terms[t]);
    EXPECT_LT(testing::relative_error(VecX(parts.gradient - held), VecX(3 * (whole.gradient - held))), 1e-14);
    EXPECT_LT(testing::relative_error(VecX(parts.gradient_of_hessian_call - held),
                                      VecX(3 * (whole.gradient_of_hessian_call - held))),
              1e-14);
    EXPECT_EQ(dense_symmetric(parts.H), dense_symmetric(whole.H));
    EXPECT_EQ(parts.bound, 0.25);
}

}  // namespace
}  // namespace sinew::energies
