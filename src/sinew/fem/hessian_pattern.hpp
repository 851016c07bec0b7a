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

/// The part of a mesh's Hessian that one process assembles when several share the mesh (the
/// ranks of a distributed run): its elements, and the vertices whose diagonal blocks it adds.
/// Every element and every vertex block in exactly one share makes the shares sum to the whole.
struct HessianShare {
    std::vector<int> elements;  ///< whole-mesh indices of the share's elements
    /// #V: whether add_vertex_block() adds vertex v's block in this share (its owner's share).
    std::vector<char> vertex_blocks;
};

/// Upper-triangular CSC pattern (row ≤ column) of the free-DOF Hessian of a tet mesh.
///
/// Within a column, the rows that belong to one vertex are consecutive (free DOFs keep the
/// order of full DOFs), so one offset per element, vertex pair and column locates a whole
/// column of a 3×3 block: 30 ints per element instead of 78.
class HessianPattern {
public:
    /// @param T  #T×4 tets;  @param num_vertices  #V;  @param dofs  free/fixed DOFs
    HessianPattern(const Tets& T, int num_vertices, const DofMap& dofs);
    /// The pattern of one share of the mesh's Hessian: the share's elements (in its order: the
    /// pattern's element e is the mesh's share.elements[e]) and the diagonal blocks of their
    /// vertices and of share.vertex_blocks', still over all the mesh's free DOFs.
    HessianPattern(const Tets& T, int num_vertices, const DofMap& dofs, HessianShare share);

    /// A num_free × num_free matrix with this pattern, upper triangle stored, values zero.
    /// Its valuePtr() is the `values` array the add_* functions write into.
    Eigen::SparseMatrix<double> make_matrix() const;
    /// Number of stored (upper-triangle) nonzeros.
    Eigen::Index num_nonzeros() const { return static_cast<Eigen::Index>(m_rows.size()); }

    /// Adds the free, upper-triangle entries of element e's 12×12 matrix K (element DOF order,
    /// symmetric) into `values` (the nonzeros of make_matrix()). Not thread-safe for elements
    /// sharing a vertex: use an element colouring.
    void add_element(int e, const Mat12& K, std::span<double> values) const;

    /// Adds a symmetric 3×3 block K on vertex v's diagonal block (springs, obstacles); in a
    /// share's pattern only where the share adds v's block, so a block computed alike by every
    /// process counts once.
    void add_vertex_block(int v, const Mat3& K, std::span<double> values) const;

    const DofMap& dofs() const { return m_dofs; }
    /// The pattern's elements (a share's: its elements only).
    const Tets& tets() const { return m_T; }
    /// The mesh's index of the pattern's element e.
    int mesh_element(int e) const { return m_share_elements.empty() ? e : m_share_elements[static_cast<std::size_t>(e)]; }
    /// True for the whole mesh's pattern, false for a share's.
    bool is_whole() const { return !m_is_share; }

private:
    // Local vertex pairs (a, b), a ≤ b, in the order the offsets are stored.
    static constexpr int NUM_PAIRS = 10;

    void build(int num_vertices, const std::vector<char>* extra_blocks);

    Tets m_T;
    DofMap m_dofs;
    bool m_is_share = false;
    std::vector<int> m_share_elements;  // a share's mesh element indices (empty: the whole mesh)
    std::vector<char> m_vertex_blocks;  // a share's vertices whose blocks it adds (empty: all)
    std::vector<int> m_column_starts;  // CSC outer index, num_free + 1
    std::vector<int> m_rows;           // CSC inner index
    std::vector<int> m_offsets;        // #T × NUM_PAIRS × 3; −1 where not applicable
};

}  // namespace sinew::fem
