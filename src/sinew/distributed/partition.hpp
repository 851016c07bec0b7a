#pragma once
/// @file
/// How a mesh is spread over MPI ranks: which elements each rank assembles, which vertex (and
/// so which free DOFs) each rank owns, and the numbering of the free DOFs in which every rank's
/// owned DOFs are one contiguous range (PETSc's row layout). Pure functions of the mesh, the
/// fixed DOFs and the rank count: every rank computes the same maps, with no communication.

#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/fem/dof_map.hpp>
#include <sinew/fem/hessian_pattern.hpp>

namespace sinew::distributed {

/// Elements of each rank.
struct ElementPartition {
    int num_ranks = 1;
    std::vector<int> rank_of_element;        ///< #T ranks
    std::vector<std::vector<int>> elements;  ///< per rank, its elements in increasing index
};

/// Recursive coordinate bisection of the element centroids: the set is cut across the longest
/// side of its bounding box at the element count that splits the ranks in two (⌊P/2⌋ : ⌈P/2⌉),
/// and each side again, so every rank gets a compact piece (shares differ by at most one
/// element) with short interfaces, whatever the body's aspect ratio. Ties are broken by element
/// index, so the partition is deterministic.
/// @param X  #V×3 rest positions;  @param T  #T×4 tets;  @param num_ranks  ≥ 1
ElementPartition partition_elements(const Points& X, const Tets& T, int num_ranks);

/// Ownership of vertices and free DOFs, and the rank-contiguous free-DOF numbering.
struct DofOwnership {
    std::vector<int> owner_of_vertex;  ///< #V: the lowest rank among its elements (0 for a vertex in none)
    /// 3#V: position of DOF i in the distributed numbering (−1 for a fixed DOF), where rank r
    /// owns [ranges[r], ranges[r+1]) (its vertices in increasing index, each vertex's free DOFs
    /// in order). Indexed by DOF, not by a free numbering, so that a rank's own free numbering
    /// (its held DOFs alone: DistributedSystem) maps to it as the whole body's does.
    std::vector<int> global_of_dof;
    std::vector<int> dof_of_global;  ///< num_free: the DOF at each position (inverse of global_of_dof)
    std::vector<int> ranges;          ///< num_ranks + 1 offsets
    /// Per rank, the vertices of its elements, in increasing index (the entries of a gradient
    /// it contributes to).
    std::vector<std::vector<int>> vertices;
    /// Per rank, the free DOFs of its elements that another rank owns, in the distributed
    /// numbering, increasing (its ghosts: the off-process rows its Hessian entries go to).
    std::vector<std::vector<int>> ghosts;
};

/// @param T  #T×4 tets;  @param num_vertices  #V;  @param partition  from partition_elements
/// @param dofs  the free/fixed DOFs
DofOwnership dof_ownership(const Tets& T, int num_vertices, const ElementPartition& partition,
                           const fem::DofMap& dofs);

/// What a rank's distributed matrices (DistributedHessian) need of the distributed numbering,
/// for the rank's DOF map, whose free DOFs are the ones the rank holds (its elements'
/// vertices'; DistributedSystem): the length of what it holds, so that the rank need not keep
/// the whole body's numbering (DofOwnership::global_of_dof) once it is built.
struct RankNumbering {
    int begin = 0;  ///< the rows the rank owns: [begin, end)
    int end = 0;
    int size = 0;  ///< every rank's rows: the body's free DOFs
    /// Whether the body's free DOFs come in whole vertex triplets (judged on the whole body, so
    /// that every rank gives its matrices the same block size).
    bool whole_vertices = true;
    std::vector<int> global_of_free;  ///< the DOF map's free DOFs in the distributed numbering
    std::vector<int> free_of_owned;   ///< end − begin: the free DOF of each row the rank owns
};

/// Throws Error where a free DOF of `dofs` is fixed in `ownership`, or a DOF the rank owns is
/// not free in `dofs`.
RankNumbering rank_numbering(const DofOwnership& ownership, const fem::DofMap& dofs, int rank);

/// Rank `rank`'s share of the Hessian: its elements, and the diagonal blocks of the vertices it
/// owns (the blocks every rank computes alike, from springs, contact, friction or a lumped
/// mass, so each counts once). The ranks' shares sum to the whole body's Hessian.
fem::HessianShare hessian_share(const ElementPartition& partition, const DofOwnership& ownership, int rank);

}  // namespace sinew::distributed
