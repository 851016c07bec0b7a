// Ensemble mode: independent serial solves spread over two ranks under mpirun give what one
// process gives, bit for bit — a sweep's runs (sweep.csv numbers, final frames) and a fit's
// parameters and every file it writes — because each solve runs the same serial code on the
// same inputs and the results are copied, then combined in task order on every rank.

#include <sinew/distributed/mpi_ensemble.hpp>

#include <fstream>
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

TEST(MpiEnsemble, SweepOnTwoRanksMatchesTheSerialSweep)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("ensemble_sweep");
    const std::vector<std::string> sweep = {"sweep", testing::test_data("distributed/cantilever.json").string(),
                                            "--set", "/materials/0/youngs_modulus=1e6,3e6", "--set",
                                            "/time/dt=0.01,0.02", "--steps", "2", "--threads", "1"};
    std::vector<std::string> serial_arguments = sweep;
    serial_arguments.insert(serial_arguments.end(), {"-o", (tmp / "serial").string()});
    const testing::ProcessResult serial = testing::run_sinew(serial_arguments, std::chrono::seconds(60));
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    std::vector<std::string> mpi_arguments = sweep;
    mpi_arguments.insert(mpi_arguments.end(), {"-o", (tmp / "mpi").string()});
    const testing::ProcessResult mpi = run_two_ranks(mpi_arguments);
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
                                          (tmp / "capture" / "measurements.json").string(), "--max-iterations", "8"};
    std::vector<std::string> serial_arguments = fit;
    serial_arguments.insert(serial_arguments.end(), {"-o", (tmp / "serial").string()});
    const testing::ProcessResult serial = testing::run_sinew(serial_arguments, std::chrono::seconds(120));
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    std::vector<std::string> mpi_arguments = fit;
    mpi_arguments.insert(mpi_arguments.end(), {"-o", (tmp / "mpi").string()});
    const testing::ProcessResult mpi = run_two_ranks(mpi_arguments);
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
