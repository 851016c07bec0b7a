// Ensemble mode: independent serial solves spread over two ranks under mpirun give what one
// process gives, bit for bit — a fit's parameters and every file it writes — because each solve runs the same serial code on the
// same inputs and the results are copied, then combined in task order on every rank.

#include <sinew/distributed/mpi_ensemble.hpp>

#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

testing::ProcessResult run_two_ranks(const std::vector<std::string>& arguments)
{
    std::vector<std::string> command = {SINEW_MPIEXEC, "-n", "2", "--allow-run-as-root", "--oversubscribe",
                                        "--bind-to", "none", "--mca", "btl", "self,vader", "--mca",
                                        "mpi_yield_when_idle", "1", testing::sinew_cli().string()};
    command.insert(command.end(), arguments.begin(), arguments.end());
    return testing::run_process(command, std::chrono::seconds(120));
}

std::string file_text(const fs::path& path)
{
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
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
