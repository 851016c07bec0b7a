#include "unit/distributed/mpirun.hpp"

namespace sinew::testing {

ProcessResult run_sinew_on_ranks(int ranks, const std::vector<std::string>& arguments,
                                 std::chrono::milliseconds timeout)
{
    std::vector<std::string> command = {SINEW_MPIEXEC, "-n", std::to_string(ranks), "--allow-run-as-root",
                                        "--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,vader", "--mca",
                                        "mpi_yield_when_idle", "1", sinew_cli().string()};
    command.insert(command.end(), arguments.begin(), arguments.end());
    return run_process(command, timeout);
}

}  // namespace sinew::testing
