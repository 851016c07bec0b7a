#pragma once
/// @file
/// The distributed tests' launcher: the built `sinew` on several MPI ranks.

#include <chrono>
#include <string>
#include <vector>

#include "support/run_process.hpp"

namespace sinew::testing {

/// `sinew ARGUMENTS…` on `ranks` ranks, with the mpiexec PETSc was found with: loopback only,
/// as root in containers too, on however many cores there are, and waiting ranks yield their
/// core (busy polling on a loaded machine made runs 10× slower).
ProcessResult run_sinew_on_ranks(int ranks, const std::vector<std::string>& arguments,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(120));

}  // namespace sinew::testing
