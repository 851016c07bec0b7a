#include <sinew/mesh/tet_geometry.hpp>

#include <cmath>

#include <Eigen/Geometry>

namespace sinew::mesh {

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    // (b − a) · ((c − a) × (d − a)) is the determinant of the three edge columns.
    return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

double signed_volume(const Points& X, const Tets& T, Eigen::Index t)
{
    return signed_volume(X.row(T(t, 0)).transpose(), X.row(T(t, 1)).transpose(),
                         X.row(T(t, 2)).transpose(), X.row(T(t, 3)).transpose());
}

double mean_edge_length(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    return ((b - a).norm() + (c - a).norm() + (d - a).norm() + (c - b).norm() + (d - b).norm() +
            (d - c).norm()) /
           6.0;
}

double mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const double sum_squared = (b - a).squaredNorm() + (c - a).squaredNorm() +
                               (d - a).squaredNorm() + (c - b).squaredNorm() +
                               (d - b).squaredNorm() + (d - c).squaredNorm();
    if (sum_squared == 0.0) return 0.0;
    const double volume = signed_volume(a, b, c, d);
    // The regular tet of edge ℓ has V = ℓ³/(6√2), so 3V = ℓ³/(2√2) and (3V)^(2/3) = ℓ²/2:
    // 12 · ℓ²/2 / (6ℓ²) = 1.
    const double three_volume = 3.0 * std::abs(volume);
    const double q = 12.0 * std::cbrt(three_volume * three_volume) / sum_squared;
    return volume < 0 ? -q : q;
}

}  // namespace sinew::mesh
