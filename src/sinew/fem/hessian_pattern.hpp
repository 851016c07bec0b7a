#pragma once
/// @file
/// The fixed sparsity pattern of a mesh's Hessian over its free DOFs, computed once per mesh
/// and fixed-DOF set, with a precomputed element → nonzero scatter map: assembling a Newton
/// iteration's matrix writes values in place, with no triplet list and no sort.

#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include <sinew/common/types.hpp>
#include <sinew/fem/dof_map.hpp>

namespace sinew::fem {

/// Upper-triangular CSC pattern (row ≤ column) of the free-DOF Hessian of a tet mesh.
///
/// Within a column, the rows that belong to one vertex are consecutive (free DOFs keep the
/// order of full DOFs), so one offset per element, vertex pair and column locates a whole
/// column of a 3×3 block: 30 ints per element instead of 78.
class HessianPattern {
public:
    /// @param T  #T×4 tets;  @param num_vertices  #V;  @param dofs  free/fixed DOFs
    HessianPattern(const Tets& T, int num_vertices, const DofMap& dofs);

    /// A num_free × num_free matrix with this pattern, upper triangle stored, values zero.
    /// Its valuePtr() is the `values` array the add_* functions write into.
    Eigen::SparseMatrix<double> make_matrix() const;
    /// Number of stored (upper-triangle) nonzeros.
    Eigen::Index num_nonzeros() const { return static_cast<Eigen::Index>(m_rows.size()); }

    /// Adds the free, upper-triangle entries of element e's 12×12 matrix K (element DOF order,
    /// symmetric) into `values` (the nonzeros of make_matrix()). Not thread-safe for elements
    /// sharing a vertex: use an element colouring.
    void add_element(int e, const Mat12& K, std::span<double> values) const;

    /// Adds a symmetric 3×3 block K on vertex v's diagonal block (springs, obstacles).
    void add_vertex_block(int v, const Mat3& K, std::span<double> values) const;

    const DofMap& dofs() const { return m_dofs; }
    const Tets& tets() const { return m_T; }

private:
    // Local vertex pairs (a, b), a ≤ b, in the order the offsets are stored.
    static constexpr int NUM_PAIRS = 10;

    Tets m_T;
    DofMap m_dofs;
    std::vector<int> m_column_starts;  // CSC outer index, num_free + 1
    std::vector<int> m_rows;           // CSC inner index
    std::vector<int> m_offsets;        // #T × NUM_PAIRS × 3; −1 where not applicable
};

}  // namespace sinew::fem
