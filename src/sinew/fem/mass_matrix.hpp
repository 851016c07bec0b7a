#pragma once
/// @file
/// Mass matrices of linear tetrahedra. Both act on each coordinate alike (M = M_scalar ⊗ I₃).

#include <span>

#include <Eigen/SparseCore>

#include <sinew/common/types.hpp>

namespace sinew::fem {

/// How mass is distributed over the vertices.
enum class MassLumping {
    LUMPED,      ///< diagonal: each tet gives ρW/4 to each of its vertices (row sums)
    CONSISTENT,  ///< the P1 Galerkin mass: per tet ρW/20·(1 + δ_ab) between vertices a, b
};

/// Lumped vertex masses.
/// @param T  #T×4 tets;  @param num_vertices  #V
/// @param volume  #T rest volumes;  @param density  #T mass densities ρ (kg/m³)
/// @return #V masses (vertices in no tet get 0)
VecX lumped_vertex_masses(const Tets& T, int num_vertices, const VecX& volume, const VecX& density);

/// Consistent scalar mass matrix (#V×#V, symmetric, both triangles stored).
Eigen::SparseMatrix<double> consistent_mass_matrix(const Tets& T, int num_vertices,
                                                   const VecX& volume, const VecX& density);

/// The mass matrix of a body, lumped or consistent, with the operations the integrators need.
/// Vertex masses (lumped) are always available: the stopping test and explicit lumped
/// integrators use them whichever mass the dynamics uses.
class Mass {
public:
    /// @param T  #T×4 tets;  @param num_vertices  #V
    /// @param volume  #T rest volumes;  @param density  #T densities (kg/m³)
    /// @param whole_matrix  false: a consistent mass keeps its element masses alone, for its
    ///        parts (part_kinetic_energy, add_part_momentum, add_to_hessian), and never builds
    ///        the whole #V×#V matrix, which a process of a body spread over processes does not
    ///        use; multiply, kinetic_energy, free_matrix and consistent_matrix then throw Error
    Mass(const Tets& T, int num_vertices, const VecX& volume, const VecX& density,
         MassLumping lumping, bool whole_matrix = true);

    MassLumping lumping() const { return m_lumping; }
    /// #V lumped vertex masses.
    const VecX& vertex_masses() const { return m_vertex_masses; }
    double total() const { return m_total; }

    /// M·v for a 3#V vector v.
    VecX multiply(const VecX& v) const;
    /// ½ vᵀ M v.
    double kinetic_energy(const VecX& v) const;
    /// A process's part of ½ (v − u)ᵀ M (v − u) (u null: zero), the processes' parts summing
    /// to it: a lumped mass's rows of `vertices` (the vertices the process owns), a consistent
    /// mass's blocks of the elements of `share` (the process's share of the Hessian pattern; a
    /// consistent row reaches every vertex of the elements around its vertex, which that
    /// vertex's owner need not hold, while an element's block reads its own vertices alone).
    /// O(its vertices or elements), no 3#V vector made.
    double part_kinetic_energy(const VecX& v, const VecX* u, std::span<const int> vertices,
                               const class HessianPattern& share) const;
    /// out += scale·(the same part of M (v − u)): on the DOFs of `vertices` (lumped) or of
    /// `share`'s elements (consistent), its other entries untouched.
    void add_part_momentum(const VecX& v, const VecX* u, double scale, std::span<const int> vertices,
                           const class HessianPattern& share, VecX& out) const;
    /// Adds scale·M restricted to the free DOFs into the Hessian values of `pattern`; for a
    /// share's pattern, the share's part of M (its elements; with a lumped mass, the vertex
    /// blocks it adds), so the shares sum to M.
    void add_to_hessian(const class HessianPattern& pattern, double scale,
                        std::span<double> values) const;
    /// M restricted to the free DOFs (upper triangle), whole, whatever Hessian pattern the
    /// body's solves use: for solving with the mass alone (accelerations).
    Eigen::SparseMatrix<double> free_matrix(const class DofMap& dofs) const;
    /// The consistent scalar matrix (#V×#V); empty when lumped.
    const Eigen::SparseMatrix<double>& consistent_matrix() const;

private:
    /// Throws Error where a consistent mass was built without its whole matrix.
    void require_whole_matrix(const char* operation) const;

    MassLumping m_lumping;
    VecX m_vertex_masses;
    double m_total;
    Eigen::SparseMatrix<double> m_consistent;
    VecX m_element_mass;  // ρW per tet, for the consistent element blocks
    bool m_has_whole_matrix = true;
};

/// Consistent element mass ρW/20·(1 + δ_ab) ⊗ I₃ as a 12×12 matrix (element DOF order).
Mat12 consistent_element_mass(double density, double volume);

}  // namespace sinew::fem
