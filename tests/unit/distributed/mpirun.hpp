#pragma once
/// @file
/// The distributed tests' launcher: the built `sinew` on several MPI ranks.

#include <chrono>
#include <string>
#include <vector>

#include <sinew/mesh/tet_mesh.hpp>

#include "support/run_process.hpp"

namespace sinew::testing {

/// How far a distributed test scene's positions may lie from the serial run's after 5 steps on
/// two ranks: each step converges to a dimensionless residual of 1e-9 (the RMS position
/// correction over the 1 m body) and the Newton directions agree with the serial ones to the
/// KSP's relative tolerance 1e-10, so positions may differ by the larger, 1e-9 m, per step;
/// 1e-8 m over 5 steps leaves a margin of two.
inline constexpr double TWO_RANK_POSITION_TOLERANCE = 1e-8;

/// `sinew ARGUMENTS…` on `ranks` ranks, with the mpiexec PETSc was found with: loopback only,
/// as root in containers too, on however many cores there are, and waiting ranks yield their
/// core (busy polling on a loaded machine made runs 10× slower). `environment`: NAME=VALUE
/// settings added to the launcher's environment, which the ranks inherit.
ProcessResult run_sinew_on_ranks(int ranks, const std::vector<std::string>& arguments,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(120),
                                 const std::vector<std::string>& environment = {});

/// Every scalar cell array and the elastic forces of a distributed run's frame (or joined
/// pieces) equal the serial frame's, each to `relative` of its largest magnitude, where the
/// positions agree to TWO_RANK_POSITION_TOLERANCE: what each rank computed on its own elements
/// and the ranks gathered. Returns how many arrays were compared.
int expect_same_element_fields(const mesh::TetMesh& serial, const mesh::TetMesh& distributed, double relative = 1e-5);

}  // namespace sinew::testing
