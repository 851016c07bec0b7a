// The patch test: with the boundary displaced by an affine map x = A X + b, the equilibrium of
// a homogeneous body is that affine map for every hyperelastic model, so every element of an
// irregular mesh must have exactly F = A. A wrong shape-function gradient, a wrong element
// force or a wrong assembly would break it.

#include <random>

#include <gtest/gtest.h>

#include <sinew/energies/elastic_energy.hpp>
#include <sinew/fem/element_kinematics.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/optimization/minimizer.hpp>
#include <sinew/time_integration/static_potential.hpp>

#include "support/paths.hpp"

namespace sinew {
namespace {

void patch_test(const mesh::TetMesh& mesh, const std::string& model)
{
    const int nv = mesh.num_vertices();
    fem::RestShape rest = fem::rest_shape(mesh.X, mesh.T);
    const VecX volume = rest.volume;
    energies::MaterialBlock block;
    block.material = materials::make_material(model);
    for (int e = 0; e < mesh.num_tets(); ++e) block.elements.push_back(e);
    const auto lame = materials::lame_from_young_poisson(1e5, 0.35);
    const std::vector<double> row = block.material->parameters_from_lame(lame.mu, lame.lambda);
    block.parameters.resize(mesh.num_tets(), static_cast<Eigen::Index>(row.size()));
    for (Eigen::Index i = 0; i < block.parameters.rows(); ++i)
        for (std::size_t k = 0; k < row.size(); ++k) block.parameters(i, static_cast<Eigen::Index>(k)) = row[k];

    energies::Potential potential;
    potential.add(std::make_unique<energies::ElasticEnergy>(mesh.X, mesh.T, std::move(rest), std::vector{block}));
    const fem::Mass mass(mesh.T, nv, volume, VecX::Constant(mesh.num_tets(), 1000), fem::MassLumping::LUMPED);

    Mat3 A;
    A << 1.08, 0.05, -0.02, 0.03, 0.95, 0.04, -0.01, 0.02, 1.03;
    const Vec3 b(0.1, -0.2, 0.05);
    std::vector<bool> fixed(3 * nv, false);
    const VecXi boundary = mesh::boundary_vertices(mesh.T);
    for (int v : boundary) fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = true;
    const fem::HessianPattern pattern(mesh.T, nv, fem::DofMap(fixed));
    ASSERT_GT(pattern.dofs().num_free(), 0) << "the patch needs interior vertices";

    VecX q = flatten(mesh.X);
    const VecX rest_positions = q;
    for (int v : boundary) q.segment<3>(3 * v) = A * mesh.X.row(v).transpose() + b;

    time_integration::MechanicalSystem system;
    system.potential = &potential;
    system.mass = &mass;
    system.pattern = &pattern;
    system.rest_positions = &rest_positions;
    system.length_scale = (mesh.X.colwise().maxCoeff() - mesh.X.colwise().minCoeff()).norm();
    system.stiffness_scale = lame.lambda + 2 * lame.mu;
    system.density_scale = 1000;
    time_integration::StaticPotential objective(system, q);
    optimization::OptimizerSettings settings;
    settings.tolerance = 1e-13;
    optimization::Minimizer minimizer(settings);
    // The interior starts at its rest shape, translated: ~8% strain away from the answer.
    VecX x = pattern.dofs().restrict_to_free(q);
    for (int k = 0; k < x.size(); ++k) x[k] += b[pattern.dofs().full_index(k) % 3];
    const optimization::MinimizeReport report = minimizer.minimize(objective, x);
    ASSERT_TRUE(report.converged()) << model << ": " << report.message;

    const VecX solved = objective.positions(x);
    const auto& elastic = static_cast<const energies::ElasticEnergy&>(*potential.terms()[0]);
    double worst = 0;
    for (const Mat3& F : elastic.deformation_gradients(solved)) worst = std::max(worst, (F - A).norm());
    EXPECT_LT(worst, 1e-9) << model << ": max ‖F − A‖ over the elements";
}

TEST(PatchTest, AffineBoundaryGivesExactConstantStrainOnAnIrregularMeshForEveryMaterial)
{
    // A 4×4×4 box mesh with every vertex moved randomly by up to 30% of the cell size.
    mesh::TetMesh mesh = mesh::box_mesh(Vec3::Zero(), Vec3(1, 1, 1), Vec3i(4, 4, 4));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.3 * 0.25, 0.3 * 0.25);
    for (Eigen::Index i = 0; i < mesh.X.size(); ++i) mesh.X.data()[i] += u(rng);
    for (const std::string& model : materials::available_materials()) patch_test(mesh, model);
}

TEST(PatchTest, AffineBoundaryGivesExactConstantStrainOnTheSharedBunny)
{
    SINEW_REQUIRE_SHARED_MESH(path, "csc417_coarser_bunny.mesh");
    patch_test(mesh::read_mesh(path), "stable_neo_hookean");
}

}  // namespace
}  // namespace sinew
