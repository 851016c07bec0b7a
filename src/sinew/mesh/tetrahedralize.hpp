#pragma once
/// @file
/// Quality tetrahedral meshes of closed surfaces, by TetGen (Si 2015, "TetGen, a Delaunay-based
/// quality tetrahedral mesh generator", ACM TOMS 41(2)). TetGen is an optional part of the
/// build (SINEW_WITH_TETGEN) because it is AGPL-3.0-or-later licensed: a build with it is a
/// combined work under the AGPL. Without it, tetrahedralize() throws, saying so.

#include <filesystem>
#include <string>

#include <sinew/mesh/surface_mesh.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Quality and size controls (TetGen's -q, -a, -Y, -O switches).
struct TetrahedralizeOptions {
    /// Upper bound on each tet's circumradius / shortest edge (TetGen -q; ≥ 1; 2 is TetGen's
    /// default, smaller is better shaped but needs more Steiner points). 0 turns refinement off.
    double max_radius_edge_ratio = 1.5;
    /// Lower bound on each tet's dihedral angles in degrees (TetGen -q…/angle; 0: none; TetGen
    /// reaches about 18° reliably).
    double min_dihedral_degrees = 0;
    /// Upper bound on each tet's volume in the mesh's units cubed (TetGen -a; 0: none).
    double max_volume = 0;
    /// Keep the input triangles exactly (TetGen -Y): no Steiner points on the surface, so the
    /// boundary of the tet mesh is the given surface.
    bool preserve_surface = false;
    /// Mesh optimization level, 0–10 (TetGen -O; higher: more smoothing and flipping).
    int optimization_level = 2;

    /// The options as TetGen switches, e.g. "pq1.5/0O2" (for logs and cache keys).
    std::string switches() const;
};

/// Whether this build can tetrahedralize (SINEW_WITH_TETGEN and TetGen found).
bool tetrahedralizer_available();

/// The mesher and its license, e.g. "TetGen 1.5 (AGPL-3.0-or-later)", or why there is none.
std::string tetrahedralizer_description();

/// Fills the solid bounded by `surface` with tetrahedra.
///
/// @param surface  a closed, manifold, non-self-intersecting triangle surface
///        (check_closed_surface is applied first)
/// @param options  quality and size controls
/// @param source  the file the surface came from, named in error messages
/// @return the tet mesh (region 0 everywhere), unvalidated
/// @throws InputError when the surface is open, self-intersecting or otherwise unmeshable;
///         Error when this build has no mesher
TetMesh tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                       const std::filesystem::path& source);

}  // namespace sinew::mesh
