#include <sinew/simulation/display_mesh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <Eigen/LU>

namespace sinew::simulation {
namespace {

using Vec4 = Eigen::Vector4d;

Vec4 barycentric(const Points& X, const Tets& T, int e, const Vec3& p)
{
    const Vec3 a = X.row(T(e, 0)).transpose();
    Mat3 D;
    for (int k = 0; k < 3; ++k) D.col(k) = X.row(T(e, k + 1)).transpose() - a;
    const Vec3 w = D.inverse() * (p - a);
    return {1 - w.sum(), w[0], w[1], w[2]};
}

}  // namespace

DisplayMesh::DisplayMesh(mesh::SurfaceMesh surface, const Points& X, const Tets& T)
    : m_surface(std::move(surface)), m_T(T)
{
    const int nd = m_surface.num_vertices();
    const int nt = static_cast<int>(T.rows());
    m_tet.assign(static_cast<std::size_t>(nd), 0);
    m_w.resize(nd, 4);

    // A uniform grid over the tets' bounding boxes, about one tet per cell along each axis.
    const Vec3 lo = X.colwise().minCoeff().transpose();
    const Vec3 hi = X.colwise().maxCoeff().transpose();
    const double cell = std::max(std::cbrt((hi - lo).prod() / std::max(nt, 1)) * 2, 1e-12 * (hi - lo).norm());
    auto key = [&](const Vec3& p) {
        std::array<long long, 3> k;
        for (int d = 0; d < 3; ++d) k[d] = static_cast<long long>(std::floor((p[d] - lo[d]) / cell));
        return k;
    };
    struct Hash {
        std::size_t operator()(const std::array<long long, 3>& k) const
        {
            return static_cast<std::size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
        }
    };
    std::unordered_map<std::array<long long, 3>, std::vector<int>, Hash> grid;
    for (int e = 0; e < nt; ++e) {
        Vec3 a = X.row(T(e, 0)).transpose();
        Vec3 b = a;
        for (int k = 1; k < 4; ++k) {
            a = a.cwiseMin(X.row(T(e, k)).transpose());
            b = b.cwiseMax(X.row(T(e, k)).transpose());
        }
        const auto ka = key(a);
        const auto kb = key(b);
        for (long long i = ka[0]; i <= kb[0]; ++i)
            for (long long j = ka[1]; j <= kb[1]; ++j)
                for (long long k = ka[2]; k <= kb[2]; ++k) grid[{i, j, k}].push_back(e);
    }

    for (int d = 0; d < nd; ++d) {
        const Vec3 p = m_surface.V.row(d).transpose();
        const auto k = key(p);
        int best = -1;
        double best_min = -std::numeric_limits<double>::infinity();
        Vec4 best_w = Vec4::Zero();
        auto consider = [&](int e) {
            const Vec4 w = barycentric(X, T, e, p);
            if (w.minCoeff() > best_min) {
                best_min = w.minCoeff();
                best = e;
                best_w = w;
            }
        };
        // Rings of cells around p until a containing tet (or, outside, any tet) is found.
        constexpr double INSIDE = -1e-10;
        for (long long r = 0; r <= 3 && best_min < INSIDE; ++r)
            for (long long i = k[0] - r; i <= k[0] + r; ++i)
                for (long long j = k[1] - r; j <= k[1] + r; ++j)
                    for (long long l = k[2] - r; l <= k[2] + r; ++l) {
                        if (std::max({std::abs(i - k[0]), std::abs(j - k[1]), std::abs(l - k[2])}) != r) continue;
                        const auto it = grid.find({i, j, l});
                        if (it == grid.end()) continue;
                        for (int e : it->second) consider(e);
                    }
        if (best < 0)
            for (int e = 0; e < nt; ++e) consider(e);  // far outside the body: search everything
        m_outside += best_min < INSIDE;
        m_tet[static_cast<std::size_t>(d)] = best;
        m_w.row(d) = best_w.transpose();
    }
}

Points DisplayMesh::positions(const VecX& q) const
{
    const Eigen::Map<const Points> x = as_points(q);
    Points y(num_vertices(), 3);
    for (int d = 0; d < num_vertices(); ++d) {
        const int e = m_tet[static_cast<std::size_t>(d)];
        y.row(d) = m_w(d, 0) * x.row(m_T(e, 0)) + m_w(d, 1) * x.row(m_T(e, 1)) + m_w(d, 2) * x.row(m_T(e, 2)) +
                   m_w(d, 3) * x.row(m_T(e, 3));
    }
    return y;
}

}  // namespace sinew::simulation
