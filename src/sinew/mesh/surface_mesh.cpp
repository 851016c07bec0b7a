#include <sinew/mesh/surface_mesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <array>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::mesh {
namespace {

struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const
    {
        // Large odd multipliers spread neighbouring cells over the table. Unsigned, so that the
        // products of far-out cells wrap instead of overflowing (undefined for signed integers).
        const auto u = [](std::int64_t x) { return static_cast<std::uint64_t>(x); };
        return static_cast<std::size_t>(u(c[0]) * 73856093ULL ^ u(c[1]) * 19349663ULL ^ u(c[2]) * 83492791ULL);
    }
};

}  // namespace

int weld_vertices(SurfaceMesh& surface, double tolerance)
{
    const int nv = surface.num_vertices();
    std::vector<int> representative(nv);
    if (tolerance > 0) {
        // Grid of cells of size `tolerance`: a vertex's partners lie in its cell or the 26
        // around it, so each vertex is compared with a handful of others.
        std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> grid;
        grid.reserve(static_cast<std::size_t>(nv));
        const double t2 = tolerance * tolerance;
        for (int i = 0; i < nv; ++i) {
            const Vec3 p = surface.V.row(i).transpose();
            std::array<std::int64_t, 3> cell;
            for (int k = 0; k < 3; ++k) cell[k] = static_cast<std::int64_t>(std::floor(p[k] / tolerance));
            int found = -1;
            for (int dx = -1; dx <= 1 && found < 0; ++dx)
                for (int dy = -1; dy <= 1 && found < 0; ++dy)
                    for (int dz = -1; dz <= 1 && found < 0; ++dz) {
                        const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
                        if (it == grid.end()) continue;
                        for (int j : it->second)
                            if ((surface.V.row(j) - surface.V.row(i)).squaredNorm() <= t2) {
                                found = j;
                                break;
                            }
                    }
            if (found >= 0) {
                representative[i] = found;
            } else {
                representative[i] = i;
                grid[cell].push_back(i);
            }
        }
    } else {
        std::unordered_map<std::array<std::int64_t, 3>, int, CellHash> exact;
        exact.reserve(static_cast<std::size_t>(nv));
        for (int i = 0; i < nv; ++i) {
            std::array<std::int64_t, 3> key;
            for (int k = 0; k < 3; ++k) {
                // -0.0 and 0.0 are the same point.
                const double c = surface.V(i, k) == 0 ? 0.0 : surface.V(i, k);
                std::memcpy(&key[k], &c, sizeof(double));
            }
            representative[i] = exact.emplace(key, i).first->second;
        }
    }

    std::vector<std::array<int, 3>> kept;
    kept.reserve(static_cast<std::size_t>(surface.F.rows()));
    std::vector<char> used(nv, 0);
    for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
        const std::array<int, 3> t{representative[surface.F(f, 0)], representative[surface.F(f, 1)],
                                   representative[surface.F(f, 2)]};
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        kept.push_back(t);
        for (int v : t) used[v] = 1;
    }
    std::vector<int> new_index(nv, -1);
    int count = 0;
    for (int i = 0; i < nv; ++i)
        if (used[i]) new_index[i] = count++;
    Points V(count, 3);
    for (int i = 0; i < nv; ++i)
        if (used[i]) V.row(new_index[i]) = surface.V.row(i);
    Triangles F(static_cast<Eigen::Index>(kept.size()), 3);
    for (std::size_t f = 0; f < kept.size(); ++f)
        for (int k = 0; k < 3; ++k) F(static_cast<Eigen::Index>(f), k) = new_index[kept[f][k]];
    surface.V = std::move(V);
    surface.F = std::move(F);
    return nv - count;
}

SurfaceEdges surface_edges(const Triangles& F)
{
    std::vector<std::pair<int, int>> edges;
    edges.reserve(3 * static_cast<std::size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k);
            const int b = F(f, (k + 1) % 3);
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    SurfaceEdges result;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) ++result.open;
        if (j - i > 2) ++result.non_manifold;
        i = j;
    }
    return result;
}

double signed_volume(const SurfaceMesh& surface)
{
    double six_v = 0;
    for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
        const Vec3 a = surface.V.row(surface.F(f, 0)).transpose();
        const Vec3 b = surface.V.row(surface.F(f, 1)).transpose();
        const Vec3 c = surface.V.row(surface.F(f, 2)).transpose();
        six_v += a.dot(b.cross(c));
    }
    return six_v / 6;
}

void check_closed_surface(const SurfaceMesh& surface, const std::filesystem::path& source)
{
    if (surface.num_vertices() < 4 || surface.num_triangles() < 4)
        throw InputError(source, 0,
                         fmt::format("a closed surface needs at least 4 vertices and 4 triangles; "
                                     "this one has {} and {} after welding",
                                     surface.num_vertices(), surface.num_triangles()));
    if (!surface.V.allFinite()) throw InputError(source, 0, "the surface has a non-finite coordinate");
    const SurfaceEdges edges = surface_edges(surface.F);
    if (edges.open > 0 || edges.non_manifold > 0)
        throw InputError(source, 0,
                         fmt::format("the surface does not bound a solid: {} open and {} non-manifold "
                                     "edges after welding (close the holes, or raise the weld "
                                     "tolerance if the file stores corners separately)",
                                     edges.open, edges.non_manifold));
}

}  // namespace sinew::mesh
