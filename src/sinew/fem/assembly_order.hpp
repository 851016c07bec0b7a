#pragma once
/// @file
/// The order in which element loops visit a mesh, chosen once per mesh for speed and
/// determinism.
///
/// Elements are sorted along a Morton (Z-order) curve of their centroids, so consecutive
/// elements touch nearby vertices and nearby matrix columns, and cut into partitions of
/// consecutive elements. Partitions are coloured so that no two partitions of one colour share a
/// vertex. Assembly runs the colours one after another and the partitions of a colour in
/// parallel, each partition sequentially: writes never collide (no atomics), every entry receives
/// its contributions in a fixed order (bit-identical results for any thread count), and each
/// thread streams through a compact piece of the mesh instead of jumping across it (colouring
/// single elements instead makes the scatter about 7× slower from cache misses).

#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::fem {

struct AssemblyOrder {
    std::vector<int> elements;             ///< #T element indices, in visiting order
    std::vector<int> partition_starts;     ///< partition p is elements[starts[p], starts[p+1])
    std::vector<std::vector<int>> colors;  ///< the partitions of each colour, increasing
};

/// Partition size used by default: it depends on the element count only (never on the number
/// of threads, which would change the results' bits), small enough to give a few dozen
/// partitions per colour, large enough to amortize scheduling.
int default_partition_size(int num_tets);

/// @param X  #V×3 rest positions;  @param T  #T×4 tets
/// @param partition_size  elements per partition (≥ 1)
AssemblyOrder assembly_order(const Points& X, const Tets& T, int partition_size);

}  // namespace sinew::fem
