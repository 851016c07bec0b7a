#pragma once
/// @file
/// The boundary surface of a tetrahedral mesh.

#include <sinew/common/types.hpp>

namespace sinew::mesh {

/// The local faces of a tet (a, b, c, d) = (0, 1, 2, 3), face i opposite vertex i, each
/// ordered so that its right-hand normal points out of a positively oriented tet.
inline constexpr int TET_FACES[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// The faces used by exactly one tet: the boundary surface of the body.
///
/// Faces shared by two tets are interior; a face shared by three or more (non-manifold) is
/// not reported either. Runs in O(#T) time plus small sorts, in parallel.
///
/// @param T  #T×4 tets; precondition: indices ≥ 0 and tets positively oriented (as after
///           validate_mesh), which makes the normals point outward
/// @return #F×3 triangles, each oriented so that its right-hand normal points out of the
///         body; in a deterministic order: by owning tet, then by local face (TET_FACES)
/// @throws Error when T holds a negative index
Triangles boundary_faces(const Tets& T);

/// The vertices of the boundary faces (boundary_faces(T)), in increasing order.
/// @param T  #T×4 tets, indices ≥ 0
/// @return the sorted list of boundary vertex indices
VecXi boundary_vertices(const Tets& T);

}  // namespace sinew::mesh
