// The distributed path against the serial one: the same scene gives the same states (to the
// KSP tolerance) on one rank in this process and on two ranks under mpirun; what the path
// does not distribute yet is refused with the scene key named.

#include <algorithm>
#include <array>
#include <cctype>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/error.hpp>
#include <sinew/distributed/distributed_system.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_surface.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/optimization/linear_solver.hpp>
#include <sinew/output/obj_writer.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>
#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/static_potential.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "unit/distributed/mpirun.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path cantilever() { return testing::test_data("distributed/cantilever.json"); }

double max_difference(const Points& a, const Points& b)
{
    EXPECT_EQ(a.rows(), b.rows());
    if (a.rows() != b.rows()) return std::numeric_limits<double>::infinity();
    return (a - b).cwiseAbs().maxCoeff();
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path)
{
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> row;
        std::stringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ',')) row.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

/// The serial and the distributed run's stats.csv (in `serial` and `mpi`): `steps` rows under
/// the same header, the columns named in `exact` the same text, those named in `near` within
/// `relative` of the serial value (plus 1e-12 × `relative`).
void expect_same_stats(const fs::path& serial, const fs::path& mpi, std::size_t steps,
                       const std::vector<std::string>& exact, const std::vector<std::string>& near, double relative)
{
    const auto rows_serial = read_csv(serial / "stats.csv");
    const auto rows_mpi = read_csv(mpi / "stats.csv");
    ASSERT_EQ(rows_serial.size(), steps + 1);
    ASSERT_EQ(rows_mpi.size(), rows_serial.size());
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    const auto named = [](const std::vector<std::string>& names, const std::string& name) {
        return std::find(names.begin(), names.end(), name) != names.end();
    };
    for (std::size_t column = 0; column < header.size(); ++column) {
        const std::string& name = header[column];
        for (std::size_t k = 1; k < rows_serial.size(); ++k) {
            if (named(exact, name)) {
                EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << name << ", step " << k;
            }
            if (named(near, name)) {
                const double a = std::stod(rows_serial[k][column]);
                const double b = std::stod(rows_mpi[k][column]);
                EXPECT_NEAR(a, b, relative * (std::abs(a) + 1e-12)) << name << ", step " << k;
            }
        }
    }
}

testing::ProcessResult run_on_two_ranks(const std::vector<std::string>& arguments)
{
    return testing::run_sinew_on_ranks(2, arguments, std::chrono::seconds(60));
}

TEST(DistributedSystem, OneRankInThisProcessMatchesTheSerialRun)
{
    scene::Scene scene = scene::load_scene(cantilever());
    scene.threads = 1;
    simulation::Simulation serial(scene);
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(serial.step().ok());

    // Singleton MPI (no launcher): loopback only.
    setenv("OMPI_MCA_btl", "self,vader", 0);
    const Session session("", "");
    ASSERT_EQ(session.size(), 1);
    prepare_scene(scene, session.size());
    EXPECT_EQ(scene.integrator_options.optimizer.linear_solver, "petsc");
    BodySplit split(session, "rcb");
    simulation::Simulation distributed(scene, split.across_ranks());
    const DistributedSystem body(session, distributed.model(), split);
    // One model per split, and a system only on a model built with it.
    EXPECT_THROW(simulation::Simulation(scene, split.across_ranks()), Error);
    EXPECT_THROW(DistributedSystem(session, serial.model(), split), Error);
    EXPECT_THROW(BodySplit(session, "parmetis"), Error);
    distributed.use_system(&body.system());
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(distributed.step().ok()) << "step " << k;

    const VecX& q = distributed.state().q;
    const VecX& q_serial = serial.state().q;
    EXPECT_GT((q_serial - serial.model().rest_positions()).cwiseAbs().maxCoeff(), 1e-3) << "the beam must move";
    EXPECT_LT((q - q_serial).cwiseAbs().maxCoeff(), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_NEAR(distributed.model().elastic().value(q), serial.model().elastic().value(q_serial),
                1e-6 * serial.model().elastic().value(q_serial));
    // The directions came from PETSc.
    EXPECT_THAT(body.rank_report(), HasSubstr("rank 0: 288 elements"));
    EXPECT_THAT(body.rank_report(), ::testing::Not(HasSubstr("(0 solves")));
    EXPECT_THAT(body.rank_report(), ::testing::ContainsRegex("peak memory [1-9][0-9.]* MB once set up, [1-9][0-9.]* MB so far"));
    EXPECT_THAT(body.rank_report(), ::testing::ContainsRegex("vector exchanges: [1-9][0-9]* gradient sums"));
    EXPECT_THAT(body.rank_report(), ::testing::ContainsRegex("[0-9]+ state gathers for outputs"));
    // A PETSc failure assembling the Newton matrix (here an entry outside the preallocated
    // structure) is an error, not a failed factorization, which the minimizer would answer with
    // a diagonal shift of this rank's share alone.
    const std::unique_ptr<optimization::LinearSolver> petsc = optimization::make_linear_solver("petsc");
    const auto n = static_cast<Eigen::Index>(distributed.model().dofs().num_free());
    optimization::SparseMatrix outside(n, n);
    outside.insert(0, n - 1) = 1.0;  // the first and last free DOFs share no element
    outside.makeCompressed();
    EXPECT_THROW(petsc->factorize(outside), Error);
}

// A scene's body on the distributed path with one rank in this process (singleton MPI, no
// launcher: loopback only), as `sinew run` builds it on every rank.
struct OneRankBody {
    explicit OneRankBody(scene::Scene scene_to_run)
        : scene(std::move(scene_to_run)),
          session(loopback_session()),
          settings(prepare_scene(scene, session.size())),
          split(session, "rcb"),
          simulation(scene, split.across_ranks()),
          body(session, simulation.model(), split, settings)
    {
    }
    static Session loopback_session()
    {
        setenv("OMPI_MCA_btl", "self,vader", 0);
        return Session("", "");
    }

    scene::Scene scene;
    Session session;
    DistributedSettings settings;
    BodySplit split;
    simulation::Simulation simulation;
    DistributedSystem body;
};

TEST(DistributedSystem, AKeptPreconditionerThatServesTooSlowlyIsReplacedAndTheSolveRedone)
{
    // One rank in this process: the cantilever's Newton matrix, then the same matrix slightly
    // changed (its preconditioner is kept) and then much stiffer on half its DOFs, as a barrier
    // stiffens (the kept preconditioner needs too many iterations, so the matrix gets its own
    // and the solve is redone). Every direction solves its own matrix to KSP's tolerance.
    scene::Scene scene = scene::load_scene(cantilever());
    scene.threads = 1;
    scene.integrator_options.optimizer.reuse_factorization = true;
    const OneRankBody one(scene);
    ASSERT_TRUE(one.settings.reuse_preconditioner);
    const DistributedSystem& body = one.body;
    const simulation::Simulation& simulation = one.simulation;
    const time_integration::MechanicalSystem& system = body.system();

    const VecX& q = simulation.state().q;
    const VecX v = VecX::Zero(q.size());
    const time_integration::MassEntries mass = time_integration::mass_hessian_entries(system);
    time_integration::IncrementalPotential objective(system, q, v, scene.time.dt, 1.0, q, mass);
    VecX g;
    optimization::SparseMatrix H;
    objective.gradient_hessian(system.dofs().restrict_to_free(v), g, H);
    const VecX b = -g;
    ASSERT_GT(b.norm(), 0) << "gravity pulls";

    const std::unique_ptr<optimization::LinearSolver> petsc = optimization::make_linear_solver("petsc");
    const auto solves_its_matrix = [&](const optimization::SparseMatrix& A) {
        EXPECT_TRUE(petsc->factorize(A));
        const VecX d = petsc->solve(b);
        return (A.selfadjointView<Eigen::Upper>() * d - b).norm() / b.norm();
    };
    const auto setups = [&] {
        std::smatch match;
        const std::string report = body.rank_report();
        const std::regex counts(R"(\((\d+) solves.*preconditioner set up for (\d+) of the solves \((\d+) redone)");
        EXPECT_TRUE(std::regex_search(report, match, counts)) << report;
        return std::array<int, 3>{std::stoi(match[1]), std::stoi(match[2]), std::stoi(match[3])};
    };
    EXPECT_LT(solves_its_matrix(H), 1e-9);
    EXPECT_EQ(setups(), (std::array<int, 3>{1, 1, 0}));

    const optimization::SparseMatrix slightly_changed = 1.02 * H;
    EXPECT_LT(solves_its_matrix(slightly_changed), 1e-9);
    EXPECT_EQ(setups(), (std::array<int, 3>{2, 1, 0})) << "the preconditioner was kept";

    optimization::SparseMatrix stiffened = H;
    const double diagonal = H.diagonal().maxCoeff();
    for (Eigen::Index i = 0; i < H.rows() / 2; ++i) stiffened.coeffRef(i, i) += 1e6 * diagonal;
    EXPECT_LT(solves_its_matrix(stiffened), 1e-9);
    EXPECT_EQ(setups(), (std::array<int, 3>{3, 2, 1})) << "kept, served too slowly, replaced and redone";
}

TEST(DistributedSystem, AFreeTranslationIsTakenOutOfASolveWhoseRightHandSideHasNone)
{
    // One rank in this process: a quasi-static beam whose end faces may slide along it alone,
    // at a stretched state. Its Newton matrix leaves the translation along the beam free. A
    // solve of a right-hand side in its range returns a solution with no part along it; one
    // with a load along it keeps what CG gives.
    const fs::path tmp = testing::temp_dir("distributed_free_translation");
    std::ofstream(tmp / "scene.json") << R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [1, 0.1, 0.1], "cells": [12, 2, 2]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.45, "density": 1100}],
        "fixed": [{"select": {"side": "x_min"}, "axes": "yz"}, {"select": {"side": "x_max"}, "axes": "yz"}],
        "time": {"integrator": "quasi_static", "dt": 0.02, "duration": 0.02},
        "solver": {"project_on_demand": false}
    })";
    scene::Scene scene = scene::load_scene(tmp / "scene.json");
    scene.threads = 1;
    const OneRankBody one(scene);
    ASSERT_TRUE(one.settings.remove_free_translations);
    const DistributedSystem& body = one.body;
    const time_integration::MechanicalSystem& system = body.system();
    const fem::DofMap& dofs = system.dofs();

    VecX q = one.simulation.model().rest_positions();
    for (Eigen::Index i = 0; i < q.size(); i += 3) q[i] *= 1.01;
    time_integration::StaticPotential objective(system, q);
    VecX g;
    optimization::SparseMatrix H;
    objective.gradient_hessian(dofs.restrict_to_free(q), g, H);
    const Eigen::SparseMatrix<double> full = H.selfadjointView<Eigen::Upper>();
    const auto n = full.rows();
    VecX along_x = VecX::Zero(n);
    for (int k = 0; k < dofs.num_free(); ++k) along_x[k] = dofs.full_index(k) % 3 == 0 ? 1.0 : 0.0;
    along_x.normalize();
    ASSERT_LT((full * along_x).norm(), 1e-9 * full.diagonal().norm()) << "the translation is free";

    // In the range: b = H z, for a z with the translation in it.
    const VecX z = VecX::LinSpaced(n, -1.0, 1.0).cwiseProduct(VecX::LinSpaced(n, 0.5, 2.0)) + 3 * along_x;
    const VecX b = full * z;
    const std::unique_ptr<optimization::LinearSolver> petsc = optimization::make_linear_solver("petsc");
    ASSERT_TRUE(petsc->factorize(H));
    const VecX d = petsc->solve(b);
    ASSERT_GT(d.norm(), 0) << "CG gave no solution";
    EXPECT_LT((full * d - b).norm(), 1e-8 * b.norm());
    EXPECT_LT(std::abs(d.dot(along_x)), 1e-10 * d.norm());
    EXPECT_THAT(body.rank_report(), HasSubstr("a free rigid translation taken out of 1 solves"));

    // A load along the translation: H d = b has no solution, and nothing is taken out.
    const VecX pushed = b + 1e-3 * b.norm() * along_x;
    (void)petsc->solve(pushed);
    EXPECT_THAT(body.rank_report(), HasSubstr("a free rigid translation taken out of 1 solves"));
}

TEST(DistributedSystem, TwoRanksUnderMpirunMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_two_ranks");
    const testing::ProcessResult serial =
        testing::run_sinew({"run", cantilever().string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    EXPECT_THAT(serial.err, ::testing::Not(HasSubstr("distributed over"))) << "a plain run stays serial";

    const testing::ProcessResult mpi = run_on_two_ranks({"run", cantilever().string(), "-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 2 ranks")) << mpi.describe();

    // Rank 0 wrote what a serial run writes.
    for (const char* name : {"frames.pvd", "stats.csv", "summary.json", "frame_00000.vtu", "frame_00005.vtu"})
        EXPECT_TRUE(fs::exists(tmp / "mpi" / name)) << name;
    const mesh::TetMesh frame_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu");
    const mesh::TetMesh frame_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu");
    EXPECT_LT(max_difference(frame_serial.X, frame_mpi.X), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GT(max_difference(frame_serial.X, mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X), 1e-3);
    // Each rank computed the stresses, strains and energy densities of its own elements, and
    // rank 0 gathered them into the frame (no rank holds the others' rest shapes).
    for (const char* name : {"energy_density", "J", "von_mises", "density"})
        EXPECT_TRUE(frame_mpi.cell_data.count(name)) << name;
    EXPECT_GE(testing::expect_same_element_fields(frame_serial, frame_mpi), 6);

    // Same iterations per step and the same energies to the printed precision's tolerance.
    expect_same_stats(tmp / "serial", tmp / "mpi", 5, {"iterations", "status"},
                      {"elastic_energy", "gravity_energy", "kinetic_energy"}, 1e-7);

    // Each rank stepped with free vectors of what it holds (its owned and ghost DOFs), not the
    // whole body's: the DOFs it does not hold are fixed in its DOF map.
    const std::string log = mpi.err + mpi.out;
    const std::regex lengths(R"(rank (\d+): \d+ elements, (\d+) owned DOFs, (\d+) ghost DOFs \(free vectors of (\d+) )"
                             R"(entries, of the body's (\d+)\))");
    int ranks = 0;
    long owned_total = 0;
    for (auto it = std::sregex_iterator(log.begin(), log.end(), lengths); it != std::sregex_iterator(); ++it) {
        const std::smatch& m = *it;
        const long owned = std::stol(m[2]), ghosts = std::stol(m[3]), length = std::stol(m[4]), body = std::stol(m[5]);
        EXPECT_EQ(length, owned + ghosts) << m.str();
        EXPECT_LT(length, body) << m.str();
        owned_total += owned;
        ++ranks;
    }
    EXPECT_EQ(ranks, 2) << log;
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(tmp / "serial" / "summary.json"));
    EXPECT_EQ(owned_total, summary.value("free_dofs", -1L)) << "the ranks own every free DOF once";
}

// The gradient's sum over the ranks where more than two meet: each vertex's contributions are
// added on its owner alone and the sums sent to every rank (VertexSum), so a vertex of four
// ranks' elements must get all four, once each, and every rank the same bits (ranks that
// decided differently would hang or drift apart).
TEST(DistributedSystem, FourRanksMeetingAtAVertexMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path plate = testing::test_data("distributed/plate.json");
    // The premise: the four ranks' partition has vertices in all four's elements, and clamped
    // vertices in two ranks' (the elastic force there, the clamp's reaction, is summed too).
    const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 0.1), Vec3i(4, 4, 1));
    std::vector<bool> fixed(static_cast<std::size_t>(3 * mesh.num_vertices()), false);
    for (int v = 0; v < mesh.num_vertices(); ++v)
        for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * v + c)] = mesh.X(v, 0) == 0;
    const DofOwnership ownership =
        dof_ownership(mesh.T, mesh.num_vertices(), partition_elements(mesh.X, mesh.T, 4), fem::DofMap(fixed));
    std::vector<int> ranks_of_vertex(static_cast<std::size_t>(mesh.num_vertices()), 0);
    for (const std::vector<int>& vertices : ownership.vertices)
        for (int v : vertices) ++ranks_of_vertex[static_cast<std::size_t>(v)];
    int of_four = 0, clamped_shared = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        of_four += ranks_of_vertex[static_cast<std::size_t>(v)] == 4;
        clamped_shared += ranks_of_vertex[static_cast<std::size_t>(v)] > 1 && mesh.X(v, 0) == 0;
    }
    ASSERT_GT(of_four, 0);
    ASSERT_GT(clamped_shared, 0);

    const fs::path tmp = testing::temp_dir("distributed_four_ranks");
    const testing::ProcessResult serial =
        testing::run_sinew({"run", plate.string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi =
        testing::run_sinew_on_ranks(4, {"run", plate.string(), "-o", (tmp / "mpi").string()}, std::chrono::seconds(90));
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 4 ranks")) << mpi.describe();
    const mesh::TetMesh frame_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu");
    const mesh::TetMesh frame_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu");
    EXPECT_LT(max_difference(frame_serial.X, frame_mpi.X), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GT(max_difference(frame_serial.X, mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X), 1e-3);
    EXPECT_GE(testing::expect_same_element_fields(frame_serial, frame_mpi), 6);
}

// The replicated terms and the other integrators, serially and on two ranks: each implicit
// scene converges each step to a dimensionless residual of 1e-9 with Newton directions that
// agree to the KSP's 1e-10, as the cantilever above, so the same argument gives 1e-9·L per step
// and 1e-8 m over 5 steps with a margin of two on the 1 m beams; the contact block is 0.15 m
// across, so its bound, 1e-8 m, has a margin of more than ten. The explicit scene solves no
// Newton system: its consistent mass's M_ff is summed from the ranks' shares and solved by KSP
// to the same 1e-10, once per step, where the serial run factorizes it. What makes a replicated term
// go wrong on two ranks (a Hessian part added by both ranks or by none, ranks that decide
// differently) changes the iterates far more than that, or makes the ranks hang.
struct ReplicatedCase {
    const char* scene;
    // A stats column that is non-zero at the last step when the term acts (null: the term
    // has no column; Rayleigh damping is in every step objective of its scene).
    const char* active_column;
    friend void PrintTo(const ReplicatedCase& c, std::ostream* os) { *os << c.scene; }
};

class DistributedTerms : public ::testing::TestWithParam<ReplicatedCase> {};

TEST_P(DistributedTerms, TwoRanksUnderMpirunMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const ReplicatedCase& c = GetParam();
    const fs::path scene = testing::test_data(std::string("distributed/") + c.scene);
    const fs::path tmp = testing::temp_dir(std::string("distributed_terms_") + fs::path(c.scene).stem().string());
    const testing::ProcessResult serial =
        testing::run_sinew({"run", scene.string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", scene.string(), "-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 2 ranks")) << mpi.describe();

    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu").X;
    EXPECT_LT(max_difference(x_serial, x_mpi), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GT(max_difference(x_serial, mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X), 1e-3);

    const auto rows_serial = read_csv(tmp / "serial" / "stats.csv");
    const auto rows_mpi = read_csv(tmp / "mpi" / "stats.csv");
    ASSERT_EQ(rows_serial.size(), 6u);
    ASSERT_EQ(rows_mpi.size(), rows_serial.size());
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    bool active = c.active_column == nullptr;
    for (std::size_t column = 0; column < header.size(); ++column) {
        const std::string& name = header[column];
        if (c.active_column != nullptr && name == c.active_column) active = std::stod(rows_serial.back()[column]) != 0;
        for (std::size_t k = 1; k < rows_serial.size(); ++k) {
            if (name == "iterations" || name == "status" || name == "substeps" || name == "contact_pairs") {
                EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << name << ", step " << k;
            }
            if (name == "contact_distance") {
                // The smallest gap: each rank's smallest over the surface vertices it owns, then
                // the ranks' smallest. The gap moves with the positions.
                EXPECT_NEAR(std::stod(rows_mpi[k][column]), std::stod(rows_serial[k][column]),
                            testing::TWO_RANK_POSITION_TOLERANCE)
                    << name << ", step " << k;
            }
            if (name.ends_with("_energy") || name == "barrier_stiffness") {
                const double a = std::stod(rows_serial[k][column]);
                const double b = std::stod(rows_mpi[k][column]);
                EXPECT_NEAR(a, b, 1e-7 * std::abs(a) + 1e-12) << name << ", step " << k;
            }
            if (name == "error_estimate") {
                // BDF2's and Newmark's, over the vertices each rank owns, summed: a difference
                // of nearly equal positions, so to a looser tolerance than they agree to.
                const double a = std::stod(rows_serial[k][column]);
                const double b = std::stod(rows_mpi[k][column]);
                EXPECT_NEAR(a, b, 1e-4 * std::abs(a) + 1e-12) << name << ", step " << k;
            }
        }
    }
    EXPECT_TRUE(active) << c.active_column << " is zero at the last step: the scene does not test its term";
    {
        // Each rank holds its elements' vertices alone (the others NaN): no solve's result is
        // made whole, and the state reaches rank 0 for the whole frames alone: positions,
        // velocities and elastic forces of each of the 6.
        const std::string report = mpi.err + mpi.out;
        const std::regex gathers(R"((\d+) state gathers for outputs)");
        int ranks = 0;
        for (auto it = std::sregex_iterator(report.begin(), report.end(), gathers); it != std::sregex_iterator();
             ++it, ++ranks)
            EXPECT_EQ(std::stoi((*it)[1]), 18);
        EXPECT_EQ(ranks, 2) << report;
    }

    if (std::string(c.scene) == "explicit.json" || std::string(c.scene) == "damping.json") {
        // Each explicit step's acceleration solved M_ff over the ranks; no rank factorized the
        // whole. Newmark (damping.json) solves it at its first step alone: every later step
        // starts from the state it produced, which it recognises bit for bit though the
        // entries a rank does not hold are NaN.
        const int expected = std::string(c.scene) == "explicit.json" ? 5 : 1;
        const std::string report = mpi.err + mpi.out;
        const std::regex solves(R"(consistent mass: (\d+) acceleration solves)");
        int ranks = 0;
        for (auto it = std::sregex_iterator(report.begin(), report.end(), solves); it != std::sregex_iterator(); ++it) {
            EXPECT_EQ(std::stoi((*it)[1]), expected);
            ++ranks;
        }
        EXPECT_EQ(ranks, 2) << report;
    }
    if (std::string(c.scene) != "contact.json") return;
    // Each rank evaluated contact and friction on the surface vertices it owns, which together
    // are the surface, each once; the records of those evaluations are still the whole body's.
    const std::string report = mpi.err + mpi.out;
    const std::regex share(R"(contact and friction on (\d+) of the (\d+) surface vertices)");
    std::vector<int> own;
    int surface = 0;
    for (auto it = std::sregex_iterator(report.begin(), report.end(), share); it != std::sregex_iterator(); ++it) {
        own.push_back(std::stoi((*it)[1]));
        surface = std::stoi((*it)[2]);
    }
    ASSERT_EQ(own.size(), 2u) << report;
    EXPECT_EQ(own[0] + own[1], surface);
    EXPECT_GT(own[0], 0);
    EXPECT_GT(own[1], 0);
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(tmp / "serial" / "summary.json"));
    const nlohmann::json summary_mpi = nlohmann::json::parse(std::ifstream(tmp / "mpi" / "summary.json"));
    EXPECT_EQ(summary["contact_infeasible_evaluations"], 0) << "the collision check keeps every trial point clear";
    EXPECT_EQ(summary_mpi["contact_infeasible_evaluations"], 0);
    const double seen = summary["contact_distance_seen"], seen_mpi = summary_mpi["contact_distance_seen"];
    EXPECT_NEAR(seen_mpi, seen, 1e-6 * seen) << "the smallest gap any Newton iterate had, over both ranks' vertices";
}

INSTANTIATE_TEST_SUITE_P(TermsAndIntegrators, DistributedTerms,
                         ::testing::Values(ReplicatedCase{"contact.json", "contact_pairs"},
                                           ReplicatedCase{"contact_midpoint.json", "contact_pairs"},
                                           ReplicatedCase{"spring.json", "springs_energy"},
                                           ReplicatedCase{"damping.json", nullptr},
                                           ReplicatedCase{"explicit.json", "nodal_forces_energy"}),
                         [](const ::testing::TestParamInfo<ReplicatedCase>& test) {
                             return fs::path(test.param.scene).stem().string();
                         });

// Every example scene (examples/*/*.json), its first three steps serially and on two ranks.
// The serial run solves with the exact Hessian first (project_on_demand) and the distributed
// one with every element Hessian projected, so their Newton iterates differ and each run stops
// at the scene's tolerance on its own: the two agree to that tolerance, not to rounding. What a
// wrong sum over the ranks does is an error of the size of the motion itself; the bound, 1e-4 of
// the largest vertex motion, is far below that and above the largest difference measured
// (below 1e-5 of it).
std::vector<std::string> example_scenes()
{
    std::vector<std::string> scenes;
    const fs::path examples = testing::source_dir() / "examples";
    if (!fs::is_directory(examples)) return scenes;
    for (const auto& folder : fs::directory_iterator(examples))
        if (folder.is_directory())
            for (const auto& entry : fs::directory_iterator(folder.path()))
                if (entry.path().extension() == ".json")
                    scenes.push_back(fs::relative(entry.path(), examples).generic_string());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

class DistributedExample : public ::testing::TestWithParam<std::string> {};

TEST_P(DistributedExample, FirstStepsOnTwoRanksMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = testing::source_dir() / "examples" / GetParam();
    const fs::path tmp = testing::temp_dir("distributed_example_" + scene.parent_path().filename().string() + "_" +
                                           scene.stem().string());
    const testing::ProcessResult serial = testing::run_sinew(
        {"run", scene.string(), "-o", (tmp / "serial").string(), "-q", "--threads", "1", "--steps", "3"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi =
        run_on_two_ranks({"run", scene.string(), "-o", (tmp / "mpi").string(), "-q", "--steps", "3"});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();

    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(tmp / "serial" / "summary.json"));
    const nlohmann::json summary_mpi = nlohmann::json::parse(std::ifstream(tmp / "mpi" / "summary.json"));
    EXPECT_EQ(summary_mpi["steps"], summary["steps"]);
    ASSERT_EQ(summary_mpi["frames"], summary["frames"]);
    const std::string last = fmt::format("frame_{:05d}.vtu", summary["frames"].get<int>() - 1);
    const Points x_rest = mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X;
    const Points x_serial = mesh::read_vtu(tmp / "serial" / last).X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / last).X;
    const double motion = max_difference(x_serial, x_rest);
    if (motion == 0) GTEST_SKIP() << GetParam() << " has no loads of its own (a fit's model, moved by its probes)";
    const double difference = max_difference(x_serial, x_mpi);
    std::cout << GetParam() << ": " << last << " differs by " << difference << " m, " << difference / motion
              << " of the largest motion, " << motion << " m\n";
    EXPECT_LT(difference, 1e-4 * motion);
}

INSTANTIATE_TEST_SUITE_P(Examples, DistributedExample, ::testing::ValuesIn(example_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& test) {
                             std::string name = test.param.substr(0, test.param.size() - 5);  // no ".json"
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DistributedExample);

// A Newton step with no direction falls back to −g, which on the ranks is the gradient's
// owner sums, returned to every rank that holds the vertex as a ghost (each rank keeps its
// gradients and directions on its own elements' vertices alone, and only a solve's result is
// made whole). With every KSP solve failing (a divergence tolerance no residual meets), two
// ranks take the serial gradient descent's steps: the same iterations and backtracks, and its
// residuals to rounding. With the ghosts left holding their own rank's contribution alone the
// residuals differ from the first step.
TEST(DistributedSystem, AGradientFallbackOnTwoRanksTakesTheSerialGradientDescentSteps)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_gradient_fallback");
    nlohmann::json scene = nlohmann::json::parse(std::ifstream(cantilever()));
    scene["time"]["duration"] = 0.04;
    scene["time"]["max_splits"] = 0;
    scene["time"]["on_not_converged"] = "continue";
    scene["solver"]["max_iterations"] = 15;
    std::ofstream(tmp / "fallback.json") << scene.dump(2);
    scene["solver"]["method"] = "gradient_descent";
    std::ofstream(tmp / "descent.json") << scene.dump(2);
    const testing::ProcessResult serial = testing::run_sinew(
        {"run", (tmp / "descent.json").string(), "-o", (tmp / "serial").string(), "-q", "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", (tmp / "fallback.json").string(), "-o",
                                                         (tmp / "mpi").string(), "-q", "--petsc-options",
                                                         "-ksp_divtol 1e-300"});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("falls back to −g")) << mpi.describe();

    expect_same_stats(tmp / "serial", tmp / "mpi", 2, {"iterations", "backtracks", "status"},
                      {"residual", "initial_residual", "elastic_energy", "gravity_energy", "kinetic_energy"}, 1e-9);
    const auto rows_mpi = read_csv(tmp / "mpi" / "stats.csv");
    const auto fallbacks = std::find(rows_mpi[0].begin(), rows_mpi[0].end(), "solve_fallbacks") - rows_mpi[0].begin();
    for (std::size_t k = 1; k < rows_mpi.size(); ++k)
        EXPECT_EQ(rows_mpi[k][static_cast<std::size_t>(fallbacks)], "15") << "every Newton direction failed, step " << k;
}

// A signal to the ranks stops them after the same step with rank 0's checkpoint (the ranks
// agree on stopping after every step), and `mpirun … --resume` carries on to the serial run's
// end state. The budget of time.max_wall_seconds does the same; a budget of 1 µs stops every
// run after its first step, so five resumed runs make the five steps.
// A step that fails stops the run with a diagnosis of the worst elements; on two ranks each
// rank diagnoses its own and rank 0 gathers them, so the summary names what the serial run's
// does: a heavy pull on a soft beam that two Newton iterations cannot finish. The serial run
// projects every element Hessian, as the distributed path does, so that the two unconverged
// iterates diagnosed are the same (to the KSP's tolerance).
// A consistent mass's accelerations are solved by KSP over the ranks: a solve that gives no
// solution (a divergence tolerance no residual meets) ends the run on every rank, naming it,
// instead of stepping with zero accelerations.
TEST(DistributedSystem, AConsistentMassSolveThatBreaksDownEndsTheRunNamingIt)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_mass_breakdown");
    const testing::ProcessResult mpi =
        run_on_two_ranks({"run", testing::test_data("distributed/explicit.json").string(), "-o", (tmp / "mpi").string(),
                          "-q", "--petsc-options", "-ksp_divtol 1e-300"});
    EXPECT_NE(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("the accelerations of the consistent mass: the petsc solver gave no solution"))
        << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("did not converge on the consistent mass matrix (DIVERGED_DTOL")) << mpi.describe();
    EXPECT_THAT(mpi.err, ::testing::Not(HasSubstr("Newton"))) << mpi.describe();
    EXPECT_FALSE(fs::exists(tmp / "mpi" / "frame_00001.vtu")) << "no step taken with zero accelerations";
}

TEST(DistributedSystem, AFailedStepOnTwoRanksIsDiagnosedAsTheSerialRunIs)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_failure");
    std::ofstream(tmp / "scene.json") << R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e4, "poisson_ratio": 0.45, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "time": {"dt": 0.05, "duration": 0.5, "max_splits": 1},
        "solver": {"max_iterations": 2, "project_on_demand": false}
    })";
    const std::string scene = (tmp / "scene.json").string();
    const testing::ProcessResult serial =
        testing::run_sinew({"run", scene, "-o", (tmp / "serial").string(), "--quiet", "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 3) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", scene, "-o", (tmp / "mpi").string(), "--quiet"});
    ASSERT_EQ(mpi.exit_code, 3) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("smallest volume ratio J = det F:")) << mpi.describe();

    const auto failure = [](const fs::path& summary) {
        std::ifstream in(summary);
        return nlohmann::json::parse(in).at("failure");
    };
    const nlohmann::json a = failure(tmp / "serial" / "summary.json");
    // Written in pieces, no rank keeps the whole mesh's elements, rank 0 neither: the
    // elements' centroids come from the ranks that hold them.
    nlohmann::json in_pieces = nlohmann::json::parse(std::ifstream(tmp / "scene.json"));
    in_pieces["output"] = {{"distributed_frames", "pieces"}};
    std::ofstream(tmp / "pieces.json") << in_pieces.dump(2);
    const testing::ProcessResult pieces =
        run_on_two_ranks({"run", (tmp / "pieces.json").string(), "-o", (tmp / "pieces").string(), "--quiet"});
    ASSERT_EQ(pieces.exit_code, 3) << pieces.describe();
    std::map<int, nlohmann::json> serial_element;  // by element index
    for (const char* list : {"smallest_volume_ratio", "largest_energy_density"})
        for (const nlohmann::json& r : a.at(list)) serial_element[r.at("element").get<int>()] = r;
    const simulation::Model rest_model(scene::load_scene(tmp / "scene.json"));
    int compared = 0;
    for (const char* run : {"mpi", "pieces"}) {
        const nlohmann::json b = failure(tmp / run / "summary.json");
        SCOPED_TRACE(run);
        for (const char* count : {"inverted_elements", "non_finite_elements", "non_finite_vertices"})
            EXPECT_EQ(a.at(count), b.at(count)) << count;
        // The same worst values (the box is symmetric, so ties between elements may order
        // differently at the iterates' last digits; their J and ψ do not).
        for (const char* list : {"smallest_volume_ratio", "largest_energy_density"}) {
            ASSERT_EQ(a.at(list).size(), 5u) << list;
            ASSERT_EQ(b.at(list).size(), a.at(list).size()) << list;
            for (std::size_t i = 0; i < a.at(list).size(); ++i) {
                for (const char* value : {"volume_ratio", "energy_density"}) {
                    const double x = a.at(list)[i].at(value).get<double>();
                    EXPECT_NEAR(b.at(list)[i].at(value).get<double>(), x, 1e-6 * std::abs(x))
                        << list << "[" << i << "]." << value;
                }
                // Each element where it is: at rest, its tet's centroid; at the failed
                // iterate, where the serial run has it.
                const nlohmann::json& r = b.at(list)[i];
                const int e = r.at("element").get<int>();
                const mesh::TetMesh& mesh = rest_model.mesh();
                Vec3 centroid = Vec3::Zero();
                for (int k = 0; k < 4; ++k) centroid += mesh.X.row(mesh.T(e, k)).transpose() / 4;
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(r.at("rest_centroid")[c].get<double>(), centroid[c], 1e-12) << list << "[" << i << "]";
                const auto serial_one = serial_element.find(e);
                if (serial_one == serial_element.end()) continue;
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(r.at("centroid")[c].get<double>(), serial_one->second.at("centroid")[c].get<double>(), 1e-6)
                        << list << "[" << i << "]";
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 10);
}

// The largest distance between b's points and a's moved rigidly onto them (the best rotation
// and translation, Kabsch's).
double misfit_after_rigid_motion(const Points& a, const Points& b)
{
    const Eigen::RowVector3d centre_a = a.colwise().mean(), centre_b = b.colwise().mean();
    const Eigen::MatrixX3d A = a.rowwise() - centre_a, B = b.rowwise() - centre_b;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A.transpose() * B, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixV() * svd.matrixU().transpose();
    if (R.determinant() < 0) {
        Eigen::Matrix3d V = svd.matrixV();
        V.col(2) *= -1;
        R = V * svd.matrixU().transpose();
    }
    return ((A * R.transpose()) - B).cwiseAbs().maxCoeff();
}

// A block just above the ground, solved quasi-statically: nothing holds it sideways (no
// friction yet, whose normal forces are lagged from the step before), so its Newton matrix is
// singular. A serial factorization fails and the minimizer shifts the matrix by δ·I; CG on the
// ranks finds the matrix indefinite only while solving, and the same shifts must follow there,
// on the assembled matrix (before, the ranks fell back to −g: 37 iterations to the serial 6,
// hundreds of backtracks, and another shape). The equilibria form a family, the block slid
// and turned on the ground: CG with GAMG converges on some of the singular matrices too, to a
// direction with a component along the sliding that the residual does not see, so the ranks'
// block may stand elsewhere on the ground than the serial one (1.5 mm away here). Its shape and
// height are the serial run's.
TEST(DistributedSystem, ASingularNewtonMatrixIsShiftedOnTwoRanksAsInTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_singular");
    std::ofstream(tmp / "scene.json") << R"({
        "mesh": {"box": {"min": [-0.05, 0.0002, -0.05], "max": [0.05, 0.0402, 0.05], "cells": [5, 2, 5]}},
        "materials": [{"model": "stable_neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}],
        "contact": {"obstacles": [{"plane": {"point": [0, 0, 0], "normal": [0, 1, 0]}, "friction": 0.5}]},
        "time": {"integrator": "quasi_static", "dt": 0.01, "duration": 0.01},
        "solver": {"project_on_demand": false, "tolerance": 1e-9},
        "output": {"obj": false}
    })";
    const std::string scene = (tmp / "scene.json").string();
    const testing::ProcessResult serial =
        testing::run_sinew({"run", scene, "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", scene, "-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("DIVERGED_INDEFINITE")) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("shifted by δ·I")) << mpi.describe();
    // The run's warning that the equilibrium is not unique, from the first rank alone.
    const std::string warning = "nothing holds the body against some rigid motion";
    EXPECT_THAT(serial.err, HasSubstr(warning)) << serial.describe();
    ASSERT_NE(mpi.err.find(warning), std::string::npos) << mpi.describe();
    EXPECT_EQ(mpi.err.find(warning), mpi.err.rfind(warning)) << mpi.describe();

    const auto rows_serial = read_csv(tmp / "serial" / "stats.csv");
    const auto rows_mpi = read_csv(tmp / "mpi" / "stats.csv");
    ASSERT_EQ(rows_serial.size(), 2u);
    ASSERT_EQ(rows_mpi.size(), 2u);
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    const auto column = [&header](const std::string& name) {
        return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    ASSERT_LT(column("solve_fallbacks"), header.size());
    EXPECT_GT(std::stoi(rows_serial[1][column("solve_fallbacks")]), 0) << "the serial matrix needed no shift";
    EXPECT_EQ(rows_mpi[1][column("iterations")], rows_serial[1][column("iterations")]);
    EXPECT_EQ(rows_mpi[1][column("backtracks")], rows_serial[1][column("backtracks")]);
    EXPECT_EQ(rows_mpi[1][column("contact_pairs")], rows_serial[1][column("contact_pairs")]);
    for (const char* name : {"elastic_energy", "gravity_energy", "contact_energy"}) {
        const double a = std::stod(rows_serial[1][column(name)]), b = std::stod(rows_mpi[1][column(name)]);
        EXPECT_NEAR(b, a, 1e-7 * std::abs(a)) << name;
    }
    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00001.vtu").X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00001.vtu").X;
    const Points x_rest = mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X;
    EXPECT_LT(misfit_after_rigid_motion(x_serial, x_mpi), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GT(misfit_after_rigid_motion(x_serial, x_rest), 1e-5) << "the block did not deform";
    EXPECT_LT((x_mpi.col(1) - x_serial.col(1)).cwiseAbs().maxCoeff(), testing::TWO_RANK_POSITION_TOLERANCE)
        << "the ground holds the block's height";
    // Nothing holds it along the ground, where the serial run's shifted factorizations add no
    // motion: each rank's solve takes the free translations out of its direction, so the
    // block stands where the serial one does (1.5 mm away before they were taken out).
    EXPECT_LT(max_difference(x_serial, x_mpi), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_THAT(mpi.err, ::testing::ContainsRegex("a free rigid translation taken out of [1-9][0-9]* solves"));
}

TEST(DistributedSystem, InterruptedAndOutOfTimeRunsResumeOnTwoRanksToTheSerialResult)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_resume");
    const fs::path scene = testing::test_data("distributed/damping.json");
    const testing::ProcessResult serial =
        testing::run_sinew({"run", scene.string(), "-o", (tmp / "serial").string(), "--threads", "1", "-q"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").X;

    const testing::ProcessResult interrupted =
        run_on_two_ranks({"run", scene.string(), "-o", (tmp / "signal").string(), "--interrupt-after-steps", "2"});
    EXPECT_EQ(interrupted.exit_code, 128 + SIGINT) << interrupted.describe();
    EXPECT_THAT(interrupted.err, HasSubstr("interrupted by SIGINT at step 2")) << interrupted.describe();
    EXPECT_THAT(interrupted.err, HasSubstr("continue with: mpirun -n 2 sinew run")) << interrupted.describe();
    ASSERT_TRUE(fs::exists(tmp / "signal" / "checkpoint.bin"));
    EXPECT_FALSE(fs::exists(tmp / "signal" / "frame_00003.vtu"));
    const testing::ProcessResult resumed = run_on_two_ranks({"run", scene.string(), "--resume", (tmp / "signal").string()});
    ASSERT_EQ(resumed.exit_code, 0) << resumed.describe();
    EXPECT_THAT(resumed.err, HasSubstr("resuming")) << resumed.describe();
    EXPECT_LT(max_difference(x_serial, mesh::read_vtu(tmp / "signal" / "frame_00005.vtu").X), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_EQ(read_csv(tmp / "signal" / "stats.csv").size(), 6u);

    nlohmann::json budgeted = nlohmann::json::parse(std::ifstream(scene));
    budgeted["time"]["max_wall_seconds"] = 1e-6;
    std::ofstream(tmp / "budget.json") << budgeted.dump();
    const fs::path out = tmp / "budget";
    testing::ProcessResult run = run_on_two_ranks({"run", (tmp / "budget.json").string(), "-o", out.string()});
    int runs = 1;
    for (; run.exit_code == 4 && runs < 10; ++runs) {
        EXPECT_THAT(run.err, HasSubstr("stopped at the wall-time budget")) << run.describe();
        run = run_on_two_ranks({"run", (tmp / "budget.json").string(), "--resume", out.string()});
    }
    ASSERT_EQ(run.exit_code, 0) << run.describe();
    EXPECT_EQ(runs, 5) << "each run stops after its first step";
    EXPECT_LT(max_difference(x_serial, mesh::read_vtu(out / "frame_00005.vtu").X), testing::TWO_RANK_POSITION_TOLERANCE);
}

TEST(DistributedSystem, AnErrorOnOneRankEndsEveryRankInsteadOfHanging)
{
    // Rank 0 alone writes the gathered frames: a directory where frame 2 must go fails its
    // write while rank 1 goes on into step 3's reductions. The job must end with the error,
    // not wait for rank 0 forever.
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_rank_error");
    const fs::path out = tmp / "run";
    fs::create_directories(out / "frame_00002.vtu");
    const testing::ProcessResult run =
        testing::run_sinew_on_ranks(2, {"run", testing::test_data("distributed/cantilever.json").string(), "-o",
                                        out.string(), "-q"},
                                    std::chrono::seconds(60));
    ASSERT_FALSE(run.timed_out) << run.describe();
    EXPECT_NE(run.exit_code, 0) << run.describe();
    EXPECT_THAT(run.err, HasSubstr("frame_00002.vtu")) << run.describe();
    EXPECT_THAT(run.err, HasSubstr("on rank 0 of 2: ending every rank of the job")) << run.describe();
    EXPECT_TRUE(fs::exists(out / "frame_00001.vtu")) << "the frames before the error stay";
}

// Rank 0 reads the files the scene names and sends them to the others (from_first_rank.hpp).
// A mesh file with region tags, used by a material's selection, and a cell array, used for a
// parameter, a parameter file (the densities), a display surface and a mesh obstacle (away
// from the beam) must reach rank 1 as they are: the two-rank run then matches the serial one,
// element fields included (a region tag, cell value or density lost on the way changes rank
// 1's elements, and a file rank 1 lacked would leave it erring alone).
TEST(DistributedSystem, TheScenesFilesReachEveryRankFromTheFirst)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_mesh_from_first_rank");
    const mesh::TetMesh box = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 0.1, 0.1), Vec3i(12, 2, 2));
    output::IntField tissue{"tissue", {}};
    output::Field stiffness{"stiffness", 1, {}};
    for (int e = 0; e < box.num_tets(); ++e) {
        double x = 0;
        for (int a = 0; a < 4; ++a) x += box.X(box.T(e, a), 0) / 4;
        tissue.values.push_back(x < 0.5 ? 1 : 2);
        stiffness.values.push_back(1e6 * (1 + 2 * x));
    }
    output::write_vtu(tmp / "tagged.vtu", box.X, box.T, {}, {stiffness}, {tissue});
    {
        std::ofstream densities(tmp / "densities.csv");
        densities << "density\n";
        for (int e = 0; e < box.num_tets(); ++e) densities << 1000 + 3 * e << "\n";
    }
    const Triangles surface = mesh::boundary_faces(box.T);
    output::write_obj(tmp / "display.obj", box.X, surface);
    Points floor = box.X;
    floor.col(1).array() -= 1.0;  // a copy of the beam 1 m below it: never touched
    output::write_obj(tmp / "floor.obj", floor, surface);
    const fs::path scene = tmp / "tagged.json";
    std::ofstream(scene) << R"~({
        "mesh": {"file": "tagged.vtu", "region_array": "tissue"},
        "materials": [
            {"model": "neo_hookean", "youngs_modulus": {"cell_data": "stiffness"}, "poisson_ratio": 0.45,
             "parameter_file": "densities.csv"},
            {"select": {"regions": [2]}, "model": "stvk", "youngs_modulus": 3e5, "poisson_ratio": 0.3, "density": 900}],
        "fixed": [{"select": {"side": "x_min"}}],
        "contact": {"obstacles": [{"mesh": {"file": "floor.obj"}}]},
        "time": {"integrator": "backward_euler", "dt": 0.02, "duration": 0.1},
        "solver": {"project_on_demand": false, "tolerance": 1e-9},
        "output": {"obj": true, "pc2": true, "display": "display.obj"}
    })~";
    const testing::ProcessResult serial =
        testing::run_sinew({"run", scene.string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", scene.string(), "-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    const mesh::TetMesh frame_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu");
    const mesh::TetMesh frame_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu");
    EXPECT_GT(max_difference(frame_serial.X, box.X), 1e-3) << "the beam must move";
    EXPECT_LT(max_difference(frame_serial.X, frame_mpi.X), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GE(testing::expect_same_element_fields(frame_serial, frame_mpi), 3);
    // Both materials are there, on the elements the regions and the cell array say.
    ASSERT_TRUE(frame_mpi.cell_data.count("shear_modulus"));
    const VecX& shear = frame_mpi.cell_data.at("shear_modulus");
    EXPECT_NEAR(shear.minCoeff(), 3e5 / 2.6, 1.0) << "the stvk region";
    EXPECT_GT(shear.maxCoeff(), 1e6 / 2.9) << "the stiffness array";
    const VecX& density = frame_mpi.cell_data.at("density");
    int last_of_the_first_material = 0;
    for (int e = 0; e < box.num_tets(); ++e)
        if (tissue.values[static_cast<std::size_t>(e)] == 1) last_of_the_first_material = e;
    EXPECT_EQ(density.maxCoeff(), 1000 + 3 * last_of_the_first_material) << "the parameter file";
    EXPECT_EQ(density.minCoeff(), 900) << "the stvk region";
    // The outputs of the whole surface, from the state rank 0 gathers from the vertices' owners.
    for (const char* name : {"display_00005.obj", "surface_00005.obj"}) {
        const Points serial_points = mesh::read_surface(tmp / "serial" / name).V;
        const Points mpi_points = mesh::read_surface(tmp / "mpi" / name).V;
        ASSERT_EQ(mpi_points.rows(), serial_points.rows()) << name;
        EXPECT_LT(max_difference(serial_points, mpi_points), testing::TWO_RANK_POSITION_TOLERANCE) << name;
    }
    for (const char* name : {"display.pc2", "surface.pc2"})
        EXPECT_EQ(fs::file_size(tmp / "mpi" / name), fs::file_size(tmp / "serial" / name)) << name;
}

// A malformed mesh file is read on rank 0 alone; rank 1 learns of the error from it and both
// end with the same message, which names the file and line, instead of rank 1 waiting.
TEST(DistributedSystem, AMalformedMeshFileEndsEveryRankNamingItsLine)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_malformed_mesh");
    std::ofstream(tmp / "broken.mesh") << "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 1\nnot a number\n";
    std::ofstream(tmp / "broken.json") << R"~({
        "mesh": {"file": "broken.mesh"},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.45}],
        "time": {"dt": 0.01, "duration": 0.02}
    })~";
    const testing::ProcessResult serial =
        testing::run_sinew({"run", (tmp / "broken.json").string(), "-o", (tmp / "serial").string()});
    ASSERT_NE(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult run = run_on_two_ranks({"run", (tmp / "broken.json").string(), "-o",
                                                         (tmp / "out").string()});
    ASSERT_FALSE(run.timed_out) << run.describe();
    EXPECT_EQ(run.exit_code, serial.exit_code) << run.describe();
    // Each rank prints it: rank 0 its own error, rank 1 the one it was sent.
    const std::string expected = (tmp / "broken.mesh").string() + ":6";
    std::size_t count = 0;
    for (std::size_t at = run.err.find(expected); at != std::string::npos; at = run.err.find(expected, at + 1)) ++count;
    EXPECT_EQ(count, 2u) << run.describe();
}

TEST(DistributedSystem, PetscOptionsReachKspAndAreRefusedOnTheSerialPath)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_petsc_options");
    // On the serial path the options would be ignored: refused instead.
    const testing::ProcessResult serial = testing::run_sinew(
        {"run", cantilever().string(), "-o", (tmp / "serial").string(), "--petsc-options", "-ksp_type cg"});
    EXPECT_NE(serial.exit_code, 0) << serial.describe();
    EXPECT_THAT(serial.err, HasSubstr("--petsc-options applies to the distributed path only"));

    // On one rank (the scene asks for PETSc) a bad option value stops the run, naming PETSc's call.
    std::ofstream(tmp / "petsc.json") << R"({"mesh": {"box": {"min": [0, 0, 0], "max": [1, 0.1, 0.1], "cells": [4, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.45, "density": 1100}],
        "fixed": [{"select": {"side": "x_min"}}], "time": {"dt": 0.02, "duration": 0.02},
        "solver": {"linear_solver": "petsc", "petsc_options": "-ksp_type cg"}})";
    const testing::ProcessResult good =
        testing::run_sinew({"run", (tmp / "petsc.json").string(), "-o", (tmp / "good").string()});
    EXPECT_EQ(good.exit_code, 0) << good.describe();
    EXPECT_THAT(good.err, HasSubstr("distributed over 1 rank")) << good.describe();
    const testing::ProcessResult bad = testing::run_sinew(
        {"run", (tmp / "petsc.json").string(), "-o", (tmp / "bad").string(), "--petsc-options", "-ksp_type bogus"});
    EXPECT_NE(bad.exit_code, 0) << bad.describe();
    EXPECT_THAT(bad.err, HasSubstr("KSPSetFromOptions")) << bad.describe();
}

// The issue's other preconditioner, Hypre's BoomerAMG (Debian's PETSc has Hypre), chosen by a
// PETSc option: CG still converges to the KSP tolerance each solve, so the run is the serial
// one to the same bound as with GAMG.
TEST(DistributedSystem, BoomerAmgChosenByAPetscOptionMatchesTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_boomeramg");
    const testing::ProcessResult serial =
        testing::run_sinew({"run", cantilever().string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = run_on_two_ranks({"run", cantilever().string(), "-o", (tmp / "mpi").string(),
                                                         "--steps", "2", "--petsc-options", "-pc_type hypre -ksp_view"});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.out + mpi.err, HasSubstr("HYPRE BoomerAMG preconditioning")) << "-ksp_view shows the preconditioner";
    EXPECT_THAT(mpi.out + mpi.err, ::testing::Not(HasSubstr("did not converge"))) << mpi.describe();
    EXPECT_LT(max_difference(mesh::read_vtu(tmp / "serial" / "frame_00002.vtu").X,
                             mesh::read_vtu(tmp / "mpi" / "frame_00002.vtu").X),
              testing::TWO_RANK_POSITION_TOLERANCE);
}

TEST(DistributedSystem, PetscOptionsReadOnlyAtStartAreStartedOrRefusedNamingWhereTheyWork)
{
    // PETSc reads -log_view, -info and the like while it initializes, before Sinew hands it the
    // scene's and the command line's options. -log_view is started afterwards (before, it made
    // PetscFinalize fail and the job end with status 1 after a complete run); the others would
    // do nothing, so they are refused, naming where they came from and where they work.
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_start_options");
    const auto expect_summary = [](const testing::ProcessResult& run) {
        ASSERT_EQ(run.exit_code, 0) << run.describe();
        const std::string printed = run.out + run.err;
        EXPECT_THAT(printed, HasSubstr("PETSc Performance Summary")) << "-log_view's table at the end";
        EXPECT_THAT(printed, HasSubstr("KSPSolve")) << "the solves are logged";
        EXPECT_THAT(printed, ::testing::Not(HasSubstr("PETSC ERROR"))) << run.describe();
    };
    expect_summary(run_on_two_ranks({"run", cantilever().string(), "-o", (tmp / "command_line").string(), "--steps",
                                     "1", "--petsc-options", "-log_view"}));

    nlohmann::json scene = nlohmann::json::parse(std::ifstream(cantilever()));
    scene["solver"]["petsc_options"] = "-log_view";
    const fs::path log_view_scene = tmp / "log_view.json";
    std::ofstream(log_view_scene) << scene.dump();
    expect_summary(run_on_two_ranks({"run", log_view_scene.string(), "-o", (tmp / "scene").string(), "--steps", "1"}));

    const testing::ProcessResult info = run_on_two_ranks(
        {"run", cantilever().string(), "-o", (tmp / "info").string(), "--steps", "1", "--petsc-options", "-info :pc"});
    EXPECT_EQ(info.exit_code, 1) << info.describe();
    EXPECT_THAT(info.err, HasSubstr("--petsc-options: PETSc reads -info only while it starts")) << info.describe();
    EXPECT_THAT(info.err, HasSubstr("PETSC_OPTIONS='-info'"));
    EXPECT_FALSE(fs::exists(tmp / "info" / "frame_00001.vtu")) << "refused before the run";

    scene["solver"]["petsc_options"] = "-ksp_rtol 1e-12 -malloc_debug";
    const fs::path malloc_scene = tmp / "malloc_debug.json";
    std::ofstream(malloc_scene) << scene.dump();
    const testing::ProcessResult malloc_debug =
        run_on_two_ranks({"run", malloc_scene.string(), "-o", (tmp / "malloc").string(), "--steps", "1"});
    EXPECT_EQ(malloc_debug.exit_code, 1) << malloc_debug.describe();
    EXPECT_THAT(malloc_debug.err, HasSubstr("solver.petsc_options: PETSc reads -malloc_debug only while it starts"));

    // Where it works: in the environment, read at PetscInitialize.
    const testing::ProcessResult from_environment = testing::run_sinew_on_ranks(
        2, {"run", cantilever().string(), "-o", (tmp / "environment").string(), "--steps", "1"},
        std::chrono::seconds(60), {"PETSC_OPTIONS=-info :pc"});
    ASSERT_EQ(from_environment.exit_code, 0) << from_environment.describe();
    EXPECT_THAT(from_environment.out + from_environment.err, HasSubstr("PCSetUp_GAMG"))
        << "-info :pc prints GAMG's levels";
}

/// From a rank report: how many solves rank `rank` ran and for how many it set up a
/// preconditioner of their own matrix.
std::pair<int, int> solves_and_setups(const std::string& report, int rank)
{
    const std::regex line("rank " + std::to_string(rank) +
                          R"(:[^\n]*\((\d+) solves[^\n]*preconditioner set up for (\d+) of the solves)");
    std::smatch match;
    if (!std::regex_search(report, match, line)) return {-1, -1};
    return {std::stoi(match[1]), std::stoi(match[2])};
}

TEST(DistributedSystem, AKeptPreconditionerGivesTheSerialRunsStepsWithFewerSetUps)
{
    // /solver/reuse_factorization keeps GAMG's hierarchy of an earlier Newton matrix while CG
    // still converges quickly with it. The directions are still solved to KSP's tolerance, so the
    // run is the serial one's, with fewer set-ups: all but the first on the sagging cantilever,
    // whose matrix changes little; on the contact scene, whose barrier stiffens as the bodies
    // close, some kept hierarchies serve too slowly and are replaced.
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_kept_preconditioner");
    for (const fs::path& scene_path : {cantilever(), testing::test_data("distributed/contact.json")}) {
        const std::string name = scene_path.stem().string();
        const testing::ProcessResult serial = testing::run_sinew(
            {"run", scene_path.string(), "-o", (tmp / (name + "_serial")).string(), "--threads", "1"});
        ASSERT_EQ(serial.exit_code, 0) << serial.describe();

        nlohmann::json scene = nlohmann::json::parse(std::ifstream(scene_path));
        scene["solver"]["reuse_factorization"] = true;
        const fs::path reusing = tmp / (name + ".json");  // both scenes name no files
        std::ofstream(reusing) << scene.dump();
        const testing::ProcessResult mpi =
            run_on_two_ranks({"run", reusing.string(), "-o", (tmp / (name + "_mpi")).string()});
        ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();

        const auto rows_serial = read_csv(tmp / (name + "_serial") / "stats.csv");
        const auto rows_mpi = read_csv(tmp / (name + "_mpi") / "stats.csv");
        ASSERT_EQ(rows_mpi.size(), rows_serial.size()) << name;
        const auto column = std::find(rows_serial[0].begin(), rows_serial[0].end(), "iterations") - rows_serial[0].begin();
        for (std::size_t k = 1; k < rows_serial.size(); ++k)
            EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << name << ": Newton iterations of step " << k;
        const std::string last = fmt::format("frame_{:05d}.vtu", rows_serial.size() - 1);
        EXPECT_LT(max_difference(mesh::read_vtu(tmp / (name + "_serial") / last).X,
                                 mesh::read_vtu(tmp / (name + "_mpi") / last).X),
                  testing::TWO_RANK_POSITION_TOLERANCE)
            << name;

        for (int rank : {0, 1}) {
            const auto [solves, setups] = solves_and_setups(mpi.out + mpi.err, rank);
            ASSERT_GT(solves, 0) << name << ": the rank report names the set-ups\n" << mpi.describe();
            EXPECT_GE(setups, 1) << name;
            EXPECT_LT(setups, solves) << name << ": a preconditioner was kept";
            if (name == "cantilever") {
                EXPECT_EQ(setups, 1) << "the cantilever's matrix changes little";
            }
        }
    }

    // Without the key PETSc's own setting stands: -ksp_reuse_preconditioner keeps the first
    // preconditioner for the whole run (PETSc's log counts fewer set-ups).
    const auto logged_setups = [&](const std::string& options) {
        const testing::ProcessResult run = run_on_two_ranks(
            {"run", cantilever().string(), "-o", (tmp / "petsc_reuse").string(), "--petsc-options", options});
        EXPECT_EQ(run.exit_code, 0) << run.describe();
        std::smatch match;
        const std::string printed = run.out + run.err;
        EXPECT_TRUE(std::regex_search(printed, match, std::regex(R"(\nPCSetUp +(\d+) )"))) << run.describe();
        return match.empty() ? -1 : std::stoi(match[1]);
    };
    const int fresh = logged_setups("-log_view");
    EXPECT_LT(logged_setups("-log_view -ksp_reuse_preconditioner"), fresh) << "set-ups logged without it";
}

TEST(DistributedScene, RefusesWhatIsNotDistributedNamingTheKey)
{
    const scene::Scene base = scene::load_scene(cantilever());
    auto refused_key = [&](const std::function<void(scene::Scene&)>& change) {
        scene::Scene scene = base;
        change(scene);
        try {
            prepare_scene(scene, 2);
        } catch (const SceneError& e) {
            return e.json_path();
        }
        return std::string("accepted");
    };
    EXPECT_EQ(refused_key([](scene::Scene&) {}), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.integrator = "quasi_static"; }), "accepted");
    for (const char* implicit : {"bdf2", "newmark", "implicit_midpoint"})
        EXPECT_EQ(refused_key([&](scene::Scene& s) { s.time.integrator = implicit; }), "accepted") << implicit;
    for (const char* explicit_scheme : {"forward_euler", "symplectic_euler"}) {
        // No Newton system, so none of the solver's settings matter.
        EXPECT_EQ(refused_key([&](scene::Scene& s) {
                      s.time.integrator = explicit_scheme;
                      s.integrator_options.optimizer.reuse_factorization = true;
                      s.projection = materials::PsdProjection::NONE;
                  }),
                  "accepted")
            << explicit_scheme;
    }
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.integrator = "leapfrog"; }), "/time/integrator");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.contact.obstacles.emplace_back(); }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.springs.emplace_back(); }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.damping.mass = 1; s.damping.stiffness = 1e-3; }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.max_wall_seconds = 60; }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.integrator_options.optimizer.reuse_factorization = true; }),
              "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.projection = materials::PsdProjection::NONE; }),
              "/solver/psd_projection");
    EXPECT_EQ(refused_key([](scene::Scene& s) {
                  s.integrator_options.optimizer.method = optimization::DescentMethod::GRADIENT_DESCENT;
              }),
              "/solver/method");

    scene::Scene accepted = base;
    EXPECT_FALSE(prepare_scene(accepted, 2).reuse_preconditioner);
    EXPECT_EQ(accepted.integrator_options.optimizer.linear_solver, "petsc");
    EXPECT_FALSE(accepted.project_on_demand);
    EXPECT_EQ(accepted.threads, 1);

    // There is no factorization to reuse: KSP keeps the preconditioner instead, and the
    // minimizer's own reuse (CG on the last factorization) stays off.
    scene::Scene reusing = base;
    reusing.integrator_options.optimizer.reuse_factorization = true;
    EXPECT_TRUE(prepare_scene(reusing, 2).reuse_preconditioner);
    EXPECT_FALSE(reusing.integrator_options.optimizer.reuse_factorization);
}

}  // namespace
}  // namespace sinew::distributed
