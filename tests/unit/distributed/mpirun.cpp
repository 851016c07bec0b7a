#include "unit/distributed/mpirun.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace sinew::testing {

ProcessResult run_sinew_on_ranks(int ranks, const std::vector<std::string>& arguments,
                                 std::chrono::milliseconds timeout, const std::vector<std::string>& environment)
{
    std::vector<std::string> command;
    if (!environment.empty()) {
        command.push_back("env");
        command.insert(command.end(), environment.begin(), environment.end());
    }
    command.insert(command.end(), {SINEW_MPIEXEC, "-n", std::to_string(ranks), "--allow-run-as-root",
                                        "--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,vader", "--mca",
                                        "mpi_yield_when_idle", "1", sinew_cli().string()});
    command.insert(command.end(), arguments.begin(), arguments.end());
    return run_process(command, timeout);
}

int expect_same_element_fields(const mesh::TetMesh& serial, const mesh::TetMesh& distributed, double relative)
{
    int compared = 0;
    // NaN (a parameter the element's model lacks) must be NaN in both.
    const auto expect_close = [&](const std::string& name, const MatX& a, const MatX& b) {
        ASSERT_EQ(a.rows(), b.rows()) << name;
        ASSERT_EQ(a.cols(), b.cols()) << name;
        double scale = 0;
        for (Eigen::Index i = 0; i < a.size(); ++i)
            if (std::isfinite(a.data()[i])) scale = std::max(scale, std::abs(a.data()[i]));
        int differing = 0;
        for (Eigen::Index i = 0; i < a.size(); ++i) {
            const double x = a.data()[i], y = b.data()[i];
            if (std::isnan(x) != std::isnan(y) || (!std::isnan(x) && !(std::abs(x - y) <= relative * scale))) ++differing;
        }
        EXPECT_EQ(differing, 0) << name << ": of " << a.size() << " values (largest magnitude " << scale << ")";
        ++compared;
    };
    for (const auto& [name, values] : serial.cell_data) {
        if (name == "element_id" || name == "rank") continue;  // the pieces' own bookkeeping
        const auto found = distributed.cell_data.find(name);
        EXPECT_NE(found, distributed.cell_data.end()) << "cell array " << name;
        if (found != distributed.cell_data.end()) expect_close(name, values, found->second);
    }
    const auto force = distributed.point_data.find("elastic_force");
    EXPECT_NE(force, distributed.point_data.end());
    if (force != distributed.point_data.end()) expect_close("elastic_force", serial.point_data.at("elastic_force"), force->second);
    return compared;
}

}  // namespace sinew::testing
