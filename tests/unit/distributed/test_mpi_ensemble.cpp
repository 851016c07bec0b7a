// Ensemble mode: independent serial solves spread over two ranks under mpirun give what one
// process gives, bit for bit — a sweep's runs (sweep.csv numbers, final frames) and a fit's
// parameters and every file it writes — because each solve runs the same serial code on the
// same inputs and the results are copied, then combined in task order on every rank.

#include <sinew/distributed/mpi_ensemble.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/mesh/read_vtk.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "unit/distributed/mpirun.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

testing::ProcessResult run_two_ranks(const std::vector<std::string>& arguments)
{
    return testing::run_sinew_on_ranks(2, arguments);
}

/// A command run serially into tmp/serial, then on two ranks into tmp/mpi.
struct EnsembleRuns {
    testing::ProcessResult serial;
    testing::ProcessResult mpi;
};

EnsembleRuns run_serially_then_on_two_ranks(std::vector<std::string> arguments, const fs::path& tmp,
                                            std::chrono::seconds serial_timeout)
{
    EnsembleRuns runs;
    arguments.insert(arguments.end(), {"-o", (tmp / "serial").string()});
    runs.serial = testing::run_sinew(arguments, serial_timeout);
    arguments.back() = (tmp / "mpi").string();
    runs.mpi = run_two_ranks(arguments);
    return runs;
}

std::string file_text(const fs::path& path)
{
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::vector<std::string>> read_csv_rows(const fs::path& path)
{
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> row;
        std::stringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ',')) row.push_back(field);
        if (!line.empty() && line.back() == ',') row.emplace_back();  // an empty last column
        rows.push_back(row);
    }
    return rows;
}

// SINEW_ENSEMBLE_SCHEDULE for the ranks a test launches (they inherit this process's
// environment), unset again afterwards.
class ScopedSchedule {
public:
    explicit ScopedSchedule(const char* schedule) { ::setenv("SINEW_ENSEMBLE_SCHEDULE", schedule, 1); }
    ~ScopedSchedule() { ::unsetenv("SINEW_ENSEMBLE_SCHEDULE"); }
    ScopedSchedule(const ScopedSchedule&) = delete;
    ScopedSchedule& operator=(const ScopedSchedule&) = delete;
};

// Under the round-robin schedule, reproducible: runs 0 and 2 on rank 0, 1 and 3 on rank 1.
TEST(MpiEnsemble, SweepOnTwoRanksMatchesTheSerialSweep)
{
    SINEW_REQUIRE_CLI();
    const ScopedSchedule round_robin("round_robin");
    const fs::path tmp = testing::temp_dir("ensemble_sweep");
    const std::vector<std::string> sweep = {"sweep", testing::test_data("distributed/cantilever.json").string(),
                                            "--set", "/materials/0/youngs_modulus=1e6,3e6", "--set",
                                            "/time/dt=0.01,0.02", "--steps", "2", "--threads", "1"};
    const auto [serial, mpi] = run_serially_then_on_two_ranks(sweep, tmp, std::chrono::seconds(60));
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("run_001 on rank 1")) << mpi.describe();
    EXPECT_THAT(mpi.err, HasSubstr("4 runs on 2 ranks")) << mpi.describe();

    const auto rows_serial = read_csv_rows(tmp / "serial" / "sweep.csv");
    const auto rows_mpi = read_csv_rows(tmp / "mpi" / "sweep.csv");
    ASSERT_EQ(rows_serial.size(), 5u);
    ASSERT_EQ(rows_mpi.size(), rows_serial.size());
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    for (std::size_t k = 1; k < rows_serial.size(); ++k) {
        ASSERT_EQ(rows_serial[k].size(), header.size()) << k;
        ASSERT_EQ(rows_mpi[k].size(), header.size()) << k;
        for (std::size_t column = 0; column < header.size(); ++column) {
            if (header[column] == "wall_seconds") continue;
            if (header[column] == "rank") {
                EXPECT_EQ(rows_serial[k][column], "0");
                EXPECT_EQ(rows_mpi[k][column], std::to_string((k - 1) % 2)) << "round robin";
                continue;
            }
            EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << header[column] << ", run " << k - 1;
        }
    }
    // Each rank wrote its runs' folders: the same final frames, to the bit.
    for (const char* run : {"run_000", "run_001", "run_002", "run_003"}) {
        const Points a = mesh::read_vtu(tmp / "serial" / run / "frame_00002.vtu").X;
        const Points b = mesh::read_vtu(tmp / "mpi" / run / "frame_00002.vtu").X;
        ASSERT_EQ(a.rows(), b.rows());
        EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0) << run;
        // Its stats, step by step, but for the timings.
        const auto stats_serial = read_csv_rows(tmp / "serial" / run / "stats.csv");
        const auto stats_mpi = read_csv_rows(tmp / "mpi" / run / "stats.csv");
        ASSERT_EQ(stats_serial.size(), 3u);
        ASSERT_EQ(stats_mpi.size(), 3u);
        for (std::size_t column = 0; column < stats_serial[0].size(); ++column) {
            const std::string& name = stats_serial[0][column];
            if (name.size() > 8 && name.substr(name.size() - 8) == "_seconds") continue;
            for (std::size_t k = 1; k < 3; ++k) EXPECT_EQ(stats_mpi[k][column], stats_serial[k][column]) << run << " " << name;
        }
    }
}

// The dynamic schedule (the default) with runs of very unequal cost: run_000 simulates 40
// steps, about six times as long as the six others' 1 or 2 steps together (1.7 s against
// 0.3 s alone), so it ends last even on a loaded machine. Every run ran exactly once, on the rank sweep.csv names,
// with the serial sweep's results; both ranks took runs, and the rank that drew the long one
// took fewer (round robin would give it 4 of the 7: runs 0, 2, 4 and 6).
TEST(MpiEnsemble, DynamicScheduleGivesTheLongRunsRankFewerRuns)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("ensemble_dynamic");
    const std::vector<std::string> sweep = {"sweep",   testing::test_data("distributed/cantilever.json").string(),
                                            "--set",   "/time/duration=0.8,0.02,0.04,0.02,0.04,0.02,0.04",
                                            "--threads", "1"};
    const auto [serial, mpi] = run_serially_then_on_two_ranks(sweep, tmp, std::chrono::seconds(120));
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();

    // Each rank logs each run it finished: "run_003 on rank 1 (2 done here): ...".
    std::map<std::string, std::vector<std::string>> logged;  // run → ranks that logged it
    const std::regex line(R"((run_\d+) on rank (\d+) \()");
    for (auto it = std::sregex_iterator(mpi.err.begin(), mpi.err.end(), line); it != std::sregex_iterator(); ++it)
        logged[(*it)[1].str()].push_back((*it)[2].str());

    const auto rows_serial = read_csv_rows(tmp / "serial" / "sweep.csv");
    const auto rows_mpi = read_csv_rows(tmp / "mpi" / "sweep.csv");
    ASSERT_EQ(rows_serial.size(), 8u);
    ASSERT_EQ(rows_mpi.size(), rows_serial.size());
    const std::vector<std::string>& header = rows_serial[0];
    ASSERT_EQ(rows_mpi[0], header);
    std::map<std::string, int> runs_on;  // rank → runs it ran
    std::string long_rank;
    for (std::size_t k = 1; k < rows_serial.size(); ++k) {
        ASSERT_EQ(rows_mpi[k].size(), header.size()) << k;
        const std::string& run = rows_mpi[k][0];
        for (std::size_t column = 0; column < header.size(); ++column) {
            if (header[column] == "wall_seconds") continue;
            if (header[column] == "rank") {
                const std::string& rank = rows_mpi[k][column];
                EXPECT_EQ(logged[run], std::vector<std::string>{rank}) << run << " ran once, on the rank sweep.csv names";
                ++runs_on[rank];
                if (k == 1) long_rank = rank;
                continue;
            }
            EXPECT_EQ(rows_mpi[k][column], rows_serial[k][column]) << header[column] << ", " << run;
        }
    }
    EXPECT_EQ(rows_serial[1][std::find(header.begin(), header.end(), "steps") - header.begin()], "40");
    EXPECT_EQ(logged.size(), 7u) << mpi.err;
    ASSERT_EQ(runs_on.size(), 2u) << "both ranks took runs";
    const std::string other_rank = long_rank == "0" ? "1" : "0";
    EXPECT_LT(runs_on[long_rank], runs_on[other_rank]) << "rank " << long_rank << " ran the 40 steps of run_000";
    // The long run's frames are the serial ones.
    const Points a = mesh::read_vtu(tmp / "serial" / "run_000" / "frame_00040.vtu").X;
    const Points b = mesh::read_vtu(tmp / "mpi" / "run_000" / "frame_00040.vtu").X;
    ASSERT_EQ(a.rows(), b.rows());
    EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
}

// The fit of examples/08_tissue_fit, shortened (3 probes, 20 markers), per region with the
// leave-one-out refits: every probe solve of every evaluation is spread over the two ranks.
TEST(MpiEnsemble, FitOnTwoRanksGivesTheSerialFitBitForBit)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("ensemble_fit");
    const fs::path example = testing::source_dir() / "examples" / "08_tissue_fit";
    const testing::ProcessResult capture =
        testing::run_sinew({"capture-synth", (example / "truth.json").string(), "-o", (tmp / "capture").string(),
                            "--noise", "0.01", "--measurements", "3", "--markers", "20", "--seed", "3"});
    ASSERT_EQ(capture.exit_code, 0) << capture.describe();
    const std::vector<std::string> fit = {"fit", (example / "guess.json").string(),
                                          (tmp / "capture" / "measurements.json").string(), "--max-iterations", "8",
                                          // the ranks' one thread, OpenBLAS's included (its last bits
                                          // depend on its thread count)
                                          "--threads", "1"};
    const auto [serial, mpi] = run_serially_then_on_two_ranks(fit, tmp, std::chrono::seconds(120));
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.out, HasSubstr("on 2 ranks")) << mpi.describe();

    for (const char* file : {"parameters.csv", "cost_history.csv", "residuals.csv", "validation.csv"})
        EXPECT_EQ(file_text(tmp / "mpi" / file), file_text(tmp / "serial" / file)) << file;
    nlohmann::json a = nlohmann::json::parse(file_text(tmp / "serial" / "summary.json"));
    nlohmann::json b = nlohmann::json::parse(file_text(tmp / "mpi" / "summary.json"));
    ASSERT_EQ(a["parameters"].size(), 2u);
    for (std::size_t k = 0; k < 2; ++k)
        EXPECT_EQ(a["parameters"][k]["youngs_modulus"].get<double>(), b["parameters"][k]["youngs_modulus"].get<double>());
    EXPECT_EQ(a["leave_one_out"].size(), 3u);
    EXPECT_GT(a["simulations"].get<int>(), 6);
    for (nlohmann::json* summary : {&a, &b}) {
        summary->erase("wall_seconds");
        summary->erase("measurements");  // the same file either way
    }
    EXPECT_EQ(a.dump(), b.dump()) << "every number of the fit, simulations and back-solves included";
}

}  // namespace
}  // namespace sinew::distributed
