// The distributed path against the serial one: the same scene gives the same states (to the
// KSP tolerance) on one rank in this process and on two ranks under mpirun; what the path
// does not distribute yet is refused with the scene key named.

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/distributed/distributed_system.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path cantilever() { return testing::test_data("distributed/cantilever.json"); }

// The scene converges each step to a dimensionless residual of 1e-9 (the RMS position
// correction over the 1 m body) and its Newton directions agree with the serial ones to the
// KSP's relative tolerance 1e-10; positions may differ by the larger of the two, 1e-9 m per
// step. 1e-8 m over 5 steps leaves a margin of two.
constexpr double POSITION_TOLERANCE = 1e-8;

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
    simulation::Simulation distributed(scene);
    const DistributedSystem body(session, distributed.model());
    distributed.use_system(&body.system());
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(distributed.step().ok()) << "step " << k;

    const VecX& q = distributed.state().q;
    const VecX& q_serial = serial.state().q;
    EXPECT_GT((q_serial - serial.model().rest_positions()).cwiseAbs().maxCoeff(), 1e-3) << "the beam must move";
    EXPECT_LT((q - q_serial).cwiseAbs().maxCoeff(), POSITION_TOLERANCE);
    EXPECT_NEAR(distributed.model().elastic().value(q), serial.model().elastic().value(q_serial),
                1e-6 * serial.model().elastic().value(q_serial));
    // The directions came from PETSc.
    EXPECT_THAT(body.rank_report(), HasSubstr("rank 0: 288 elements"));
    EXPECT_THAT(body.rank_report(), ::testing::Not(HasSubstr("(0 solves")));
}

TEST(DistributedSystem, TwoRanksUnderMpirunMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_two_ranks");
    const testing::ProcessResult serial =
        testing::run_sinew({"run", cantilever().string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    EXPECT_THAT(serial.err, ::testing::Not(HasSubstr("distributed over"))) << "a plain run stays serial";

    // Loopback only, as root in containers too, two ranks on however many cores there are;
    // waiting ranks yield their core (busy polling on a loaded machine made the run 10× slower).
    const testing::ProcessResult mpi = testing::run_process(
        {SINEW_MPIEXEC, "-n", "2", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "--mca", "btl",
         "self,vader", "--mca", "mpi_yield_when_idle", "1", testing::sinew_cli().string(), "run", cantilever().string(), "-o", (tmp / "mpi").string()},
        std::chrono::seconds(60));
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 2 ranks")) << mpi.describe();

    // Rank 0 wrote what a serial run writes.
    for (const char* name : {"frames.pvd", "stats.csv", "summary.json", "frame_00000.vtu", "frame_00005.vtu"})
        EXPECT_TRUE(fs::exists(tmp / "mpi" / name)) << name;
    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu").X;
    EXPECT_LT(max_difference(x_serial, x_mpi), POSITION_TOLERANCE);
    EXPECT_GT(max_difference(x_serial, mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X), 1e-3);

    // Same iterations per step and the same energies to the printed precision's tolerance.
    const auto rows_serial = read_csv(tmp / "serial" / "stats.csv");
    const auto rows_mpi = read_csv(tmp / "mpi" / "stats.csv");
    ASSERT_EQ(rows_serial.size(), 6u);
    ASSERT_EQ(rows_mpi.size(), rows_serial.size());
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    for (std::size_t column = 0; column < header.size(); ++column) {
        const std::string& name = header[column];
        for (std::size_t k = 1; k < rows_serial.size(); ++k) {
            if (name == "iterations" || name == "status") {
                EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << name << ", step " << k;
            }
            if (name == "elastic_energy" || name == "gravity_energy" || name == "kinetic_energy") {
                const double a = std::stod(rows_serial[k][column]);
                const double b = std::stod(rows_mpi[k][column]);
                EXPECT_NEAR(a, b, 1e-7 * std::abs(a) + 1e-12) << name << ", step " << k;
            }
        }
    }
}

// The replicated terms and the other implicit integrators, serially and on two ranks: each
// scene converges each step to a dimensionless residual of 1e-9 with Newton directions that
// agree to the KSP's 1e-10, as the cantilever above, so the same argument gives 1e-9·L per step
// and 1e-8 m over 5 steps with a margin of two on the 1 m beams; the contact block is 0.15 m
// across, so its bound, 1e-8 m, has a margin of more than ten. What makes a replicated term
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
    const testing::ProcessResult mpi = testing::run_process(
        {SINEW_MPIEXEC, "-n", "2", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "--mca", "btl",
         "self,vader", "--mca", "mpi_yield_when_idle", "1", testing::sinew_cli().string(), "run", scene.string(), "-o",
         (tmp / "mpi").string()},
        std::chrono::seconds(60));
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 2 ranks")) << mpi.describe();

    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu").X;
    EXPECT_LT(max_difference(x_serial, x_mpi), POSITION_TOLERANCE);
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
            if (name.ends_with("_energy") || name == "barrier_stiffness") {
                const double a = std::stod(rows_serial[k][column]);
                const double b = std::stod(rows_mpi[k][column]);
                EXPECT_NEAR(a, b, 1e-7 * std::abs(a) + 1e-12) << name << ", step " << k;
            }
        }
    }
    EXPECT_TRUE(active) << c.active_column << " is zero at the last step: the scene does not test its term";
}

INSTANTIATE_TEST_SUITE_P(ContactSpringsDamping, DistributedTerms,
                         ::testing::Values(ReplicatedCase{"contact.json", "contact_pairs"},
                                           ReplicatedCase{"spring.json", "springs_energy"},
                                           ReplicatedCase{"damping.json", nullptr}),
                         [](const ::testing::TestParamInfo<ReplicatedCase>& test) {
                             return fs::path(test.param.scene).stem().string();
                         });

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
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.integrator = "symplectic_euler"; }), "/time/integrator");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.integrator = "forward_euler"; }), "/time/integrator");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.contact.obstacles.emplace_back(); }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.springs.emplace_back(); }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.damping.mass = 1; s.damping.stiffness = 1e-3; }), "accepted");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.time.max_wall_seconds = 60; }), "/time/max_wall_seconds");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.integrator_options.optimizer.reuse_factorization = true; }),
              "/solver/reuse_factorization");
    EXPECT_EQ(refused_key([](scene::Scene& s) { s.projection = materials::PsdProjection::NONE; }),
              "/solver/psd_projection");
    EXPECT_EQ(refused_key([](scene::Scene& s) {
                  s.integrator_options.optimizer.method = optimization::DescentMethod::GRADIENT_DESCENT;
              }),
              "/solver/method");

    scene::Scene accepted = base;
    prepare_scene(accepted, 2);
    EXPECT_EQ(accepted.integrator_options.optimizer.linear_solver, "petsc");
    EXPECT_FALSE(accepted.project_on_demand);
    EXPECT_EQ(accepted.threads, 1);
}

}  // namespace
}  // namespace sinew::distributed
