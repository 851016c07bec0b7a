#pragma once
/// @file
/// Colouring of elements so that no two elements of one colour share a vertex. Assembly runs
/// the colours one after another and the elements of a colour in parallel: writes never
/// collide, no atomics are needed, and every entry receives its contributions in colour order,
/// so the assembled bits do not depend on the number of threads.

#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::fem {

/// Greedy colouring in element order (deterministic).
/// @param T  #T×4 tets;  @param num_vertices  #V
/// @return #T colours in [0, number of colours)
std::vector<int> color_elements(const Tets& T, int num_vertices);

}  // namespace sinew::fem
