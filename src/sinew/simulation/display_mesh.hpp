#pragma once
/// @file
/// An embedded display mesh: a high-resolution surface that follows the simulation tets, each of
/// its vertices a fixed barycentric combination of the four vertices of one tet (the skinning of
/// "cage" or embedded deformation, e.g. Sifakis & Barbič's course notes, §6).

#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/mesh/surface_mesh.hpp>

namespace sinew::simulation {

/// A surface bound to a tet mesh at rest.
///
/// Usage:
///     DisplayMesh display(read_surface("hires.obj"), model.mesh().X, model.mesh().T);
///     const Points y = display.positions(state.q);   // per frame
class DisplayMesh {
public:
    /// Binds each vertex of `surface` to the tet of (X, T) that contains it; a vertex outside
    /// every tet is bound to the tet whose barycentric coordinates for it are least negative
    /// (it then moves with that tet's affine map, extrapolated).
    /// @param surface  the display surface, in the same frame as X (after the scene's transform)
    /// @param X  #V×3 rest positions;  @param T  #T×4 tets
    DisplayMesh(mesh::SurfaceMesh surface, const Points& X, const Tets& T);

    /// #D×3 positions of the display vertices for the DOF vector q (3#V).
    Points positions(const VecX& q) const;
    const Triangles& triangles() const { return m_surface.F; }
    int num_vertices() const { return m_surface.num_vertices(); }
    /// Display vertices that lie outside every tet (bound to the nearest one).
    int num_outside() const { return m_outside; }

private:
    mesh::SurfaceMesh m_surface;
    Tets m_T;
    std::vector<int> m_tet;                                         // tet of each display vertex
    Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> m_w;  // its barycentric weights
    int m_outside = 0;
};

}  // namespace sinew::simulation
