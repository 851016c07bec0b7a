#pragma once
/// @file
/// A structured tetrahedral mesh of an axis-aligned box, for tests, benchmarks and examples.

#include <sinew/common/types.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Tetrahedral mesh of the box [min_corner, max_corner] on a grid of cells.x × cells.y × cells.z
/// cells, each split into 6 tets by the Kuhn (Freudenthal) subdivision: the tets are the
/// monotone paths from the cell's lowest corner to its highest one along the three axes. Every
/// cell is split the same way, so faces match between neighbours (the mesh is conforming).
///
/// Vertex (i, j, k), 0 ≤ i ≤ cells.x etc., has index i + (cells.x + 1)(j + (cells.y + 1) k) and
/// position min_corner + (i/cells.x, j/cells.y, k/cells.z) ∘ (max_corner − min_corner), with
/// the far corner exactly max_corner. All tets are positively oriented; region 0 everywhere.
///
/// @param min_corner  lowest corner of the box
/// @param max_corner  highest corner; precondition max_corner > min_corner in every coordinate
/// @param cells  number of cells along x, y, z; each ≥ 1
/// @return (cells.x+1)(cells.y+1)(cells.z+1) vertices and 6 cells.x cells.y cells.z tets
/// @throws Error when the arguments break the preconditions or the mesh would have more than
///         INT_MAX vertices or tets
TetMesh box_mesh(const Vec3& min_corner, const Vec3& max_corner, const Vec3i& cells);

}  // namespace sinew::mesh
