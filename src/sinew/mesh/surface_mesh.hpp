#pragma once
/// @file
/// Triangle surface meshes (scans, CAD exports) and the repairs they need before they can bound
/// a volume: welding coincident vertices, dropping unused ones, checking closedness.

#include <filesystem>

#include <sinew/common/types.hpp>

namespace sinew::mesh {

/// A triangle surface.
struct SurfaceMesh {
    Points V;     ///< #V×3 vertex positions
    Triangles F;  ///< #F×3 vertex indices (0-based), outward by the right-hand rule when closed

    int num_vertices() const { return static_cast<int>(V.rows()); }
    int num_triangles() const { return static_cast<int>(F.rows()); }
};

/// Merges vertices closer than `tolerance` (each merged vertex lands on the first one of its
/// cluster, in index order), removes triangles that collapse (two equal corners) and vertices
/// used by no triangle, keeping the order of the vertices that stay.
/// @param surface  the surface; V and F are replaced
/// @param tolerance  distance (in the mesh's units) below which two vertices are one; 0 merges
///        exact duplicates only
/// @return the number of vertices removed (merged or unused)
int weld_vertices(SurfaceMesh& surface, double tolerance);

/// Edges used by exactly one triangle, and edges used by more than two (non-manifold).
struct SurfaceEdges {
    int open = 0;
    int non_manifold = 0;
};

/// Counts the open and non-manifold edges of `F` (a closed, manifold surface has neither).
SurfaceEdges surface_edges(const Triangles& F);

/// Signed volume enclosed by a closed surface (positive when it faces outward).
double signed_volume(const SurfaceMesh& surface);

/// Checks that `surface` can bound a solid: at least 4 vertices and 4 triangles, finite
/// coordinates, no open or non-manifold edge. Throws InputError(source, 0, …) saying which
/// check failed and by how much.
void check_closed_surface(const SurfaceMesh& surface, const std::filesystem::path& source);

}  // namespace sinew::mesh
