#pragma once
/// @file
/// Dense types used across Sinew. Vertex data is #V×3 row-major so that the interleaved
/// DOF vector q = (x0, y0, z0, x1, ...) is a view of it without a copy (docs/conventions.md).

#include <Eigen/Core>

namespace sinew {

using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using VecX = Eigen::VectorXd;
using VecXi = Eigen::VectorXi;
using MatX = Eigen::MatrixXd;

/// #V×3 list of points, one row per vertex (row-major, so rows are contiguous xyz triples).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #T×4 list of tetrahedra, each row four vertex indices.
using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
/// #F×3 list of triangles, each row three vertex indices.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// View of a #V×3 point list as the 3#V interleaved DOF vector q (no copy).
inline Eigen::Map<VecX> flatten(Points& X) { return {X.data(), X.size()}; }
inline Eigen::Map<const VecX> flatten(const Points& X) { return {X.data(), X.size()}; }

/// View of a 3#V interleaved DOF vector as a #V×3 point list (no copy).
/// Precondition: q.size() is a multiple of 3.
inline Eigen::Map<Points> as_points(VecX& q) { return {q.data(), q.size() / 3, 3}; }
inline Eigen::Map<const Points> as_points(const VecX& q) { return {q.data(), q.size() / 3, 3}; }

/// vec(A) in Sinew's column-major convention: (A00, A10, A20, A01, ...).
inline Vec9 vec(const Mat3& A) { return Eigen::Map<const Vec9>(A.data()); }
/// Inverse of vec(): the 3×3 matrix whose column-major entries are v.
inline Mat3 unvec(const Vec9& v) { return Eigen::Map<const Mat3>(v.data()); }

}  // namespace sinew
