#pragma once
/// @file
/// Measures of a single tetrahedron: signed volume, edge lengths and shape quality. Used by
/// validate_mesh (orientation, degeneracy) and mesh_statistics.

#include <sinew/common/types.hpp>

namespace sinew::mesh {

/// Signed volume det[b − a, c − a, d − a] / 6 of the tet (a, b, c, d).
/// @param a, b, c, d  the tet's vertex positions, in the tet's vertex order
/// @return positive for a positively oriented tet (docs/conventions.md), negative if inverted
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Signed volume of tet `t` of the mesh (X, T).
/// @param X  #V×3 vertex positions
/// @param T  #T×4 tets; precondition: indices of row t are in [0, #V)
/// @param t  row of T
double signed_volume(const Points& X, const Tets& T, Eigen::Index t);

/// Mean of the six edge lengths of the tet (a, b, c, d).
double mean_edge_length(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Normalized mean-ratio quality q = 12 (3|V|)^(2/3) / Σ ℓᵢ² over the six edges ℓᵢ
/// (Liu & Joe 1994, "Relationship between tetrahedron shape measures", BIT 34).
/// It is 1 for a regular tet, tends to 0 as the tet flattens, and is invariant to scaling and
/// rotation. Its sign is the sign of the volume, so an inverted tet scores below 0.
/// @param a, b, c, d  the tet's vertex positions, in the tet's vertex order
/// @return q in [−1, 1]; 0 when all four points coincide
double mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace sinew::mesh
