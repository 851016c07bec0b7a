// `sinew sweep` through the program: a grid runs serially without MPI, and bad --set
// arguments stop it with exit status 1 and a message naming the pointer.

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(SweepCli, GridRunsSeriallyAndBadPointersAreNamed)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("sweep_cli");
    const std::string scene = test_data("distributed/cantilever.json").string();
    const ProcessResult good = run_sinew({"sweep", scene, "--set", "/materials/0/youngs_modulus=1e6,2e6", "--set",
                                          "/solver/tolerance=1e-9", "--steps", "1", "-o", (tmp / "good").string()},
                                         std::chrono::seconds(60));
    ASSERT_EQ(good.exit_code, 0) << good.describe();
    EXPECT_THAT(good.err, HasSubstr("run_001 (2/2 done): /materials/0/youngs_modulus=2000000.0, /solver/tolerance=1e-09: ok, 1 steps"));
    EXPECT_TRUE(fs::exists(tmp / "good" / "run_000" / "frame_00001.vtu"));
    EXPECT_TRUE(fs::exists(tmp / "good" / "run_001" / "frame_00001.vtu"));
    std::ifstream csv(tmp / "good" / "sweep.csv");
    std::string header, first, second, third;
    std::getline(csv, header);
    std::getline(csv, first);
    std::getline(csv, second);
    EXPECT_FALSE(std::getline(csv, third));
    EXPECT_THAT(header, HasSubstr("run,/materials/0/youngs_modulus,/solver/tolerance,status,steps"));
    EXPECT_THAT(first, HasSubstr("run_000,1000000.0,1e-09,ok,1,"));
    EXPECT_THAT(second, HasSubstr("run_001,2000000.0,1e-09,ok,1,"));

    const ProcessResult missing = run_sinew(
        {"sweep", scene, "--set", "/materials/2/youngs_modulus=1e6", "-o", (tmp / "missing").string()});
    EXPECT_EQ(missing.exit_code, 1) << missing.describe();
    EXPECT_THAT(missing.err, HasSubstr("cantilever.json: /materials/2/youngs_modulus: --set: the scene has no "
                                       "/materials/2"));
    const ProcessResult value = run_sinew(
        {"sweep", scene, "--set", "/time/dt=0.01,-1", "-o", (tmp / "value").string()});
    EXPECT_EQ(value.exit_code, 1) << value.describe();
    EXPECT_THAT(value.err, HasSubstr("/time/dt"));
    EXPECT_THAT(value.err, HasSubstr("run_001: /time/dt=-1"));
    const ProcessResult syntax = run_sinew({"sweep", scene, "--set", "time/dt=1", "-o", (tmp / "syntax").string()});
    EXPECT_EQ(syntax.exit_code, 1) << syntax.describe();
    EXPECT_THAT(syntax.err, HasSubstr("--set time/dt=1: 'time/dt' is not a JSON pointer"));
    for (const char* name : {"missing", "value", "syntax"}) EXPECT_FALSE(fs::exists(tmp / name / "sweep.csv")) << name;
}

}  // namespace
}  // namespace sinew::testing
