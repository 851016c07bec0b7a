#include <sinew/mesh/box_mesh.hpp>

#include <climits>
#include <cmath>
#include <cstdint>

#include <sinew/common/error.hpp>

namespace sinew::mesh {

TetMesh box_mesh(const Vec3& min_corner, const Vec3& max_corner, const Vec3i& cells)
{
    for (int k = 0; k < 3; ++k) {
        if (cells(k) < 1)
            fail("box_mesh: cells must be at least 1 along each axis, got ({}, {}, {})",
                 cells(0), cells(1), cells(2));
        if (!std::isfinite(min_corner(k)) || !std::isfinite(max_corner(k)) ||
            !(max_corner(k) > min_corner(k)))
            fail("box_mesh: max_corner ({}, {}, {}) must exceed min_corner ({}, {}, {}) in "
                 "every coordinate",
                 max_corner(0), max_corner(1), max_corner(2), min_corner(0), min_corner(1),
                 min_corner(2));
    }
    const std::int64_t nx = cells(0), ny = cells(1), nz = cells(2);
    const std::int64_t num_vertices = (nx + 1) * (ny + 1) * (nz + 1);
    const std::int64_t num_tets = 6 * nx * ny * nz;
    if (num_vertices > INT_MAX || num_tets > INT_MAX)
        fail("box_mesh: {} × {} × {} cells give {} tets, more than Sinew's index type allows",
             nx, ny, nz, num_tets);

    TetMesh mesh;
    mesh.X.resize(num_vertices, 3);
    const auto vertex = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return static_cast<int>(i + (nx + 1) * (j + (ny + 1) * k));
    };
    for (std::int64_t k = 0; k <= nz; ++k)
        for (std::int64_t j = 0; j <= ny; ++j)
            for (std::int64_t i = 0; i <= nx; ++i) {
                // std::lerp is exact at both ends, so the box is exactly [min, max].
                const int v = vertex(i, j, k);
                mesh.X(v, 0) = std::lerp(min_corner(0), max_corner(0), double(i) / double(nx));
                mesh.X(v, 1) = std::lerp(min_corner(1), max_corner(1), double(j) / double(ny));
                mesh.X(v, 2) = std::lerp(min_corner(2), max_corner(2), double(k) / double(nz));
            }

    // The six axis orders of the Kuhn paths. The tet of order (a, b, c) has
    // det = sign(permutation) · hx hy hz, so the odd ones get their last two vertices swapped.
    constexpr int ORDERS[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    mesh.T.resize(num_tets, 4);
    Eigen::Index t = 0;
    for (std::int64_t k = 0; k < nz; ++k)
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i)
                for (int p = 0; p < 6; ++p) {
                    std::int64_t corner[3] = {i, j, k};
                    int path[4];
                    path[0] = vertex(corner[0], corner[1], corner[2]);
                    for (int step = 0; step < 3; ++step) {
                        ++corner[ORDERS[p][step]];
                        path[step + 1] = vertex(corner[0], corner[1], corner[2]);
                    }
                    const bool odd = p >= 3;
                    mesh.T.row(t++) << path[0], path[1], odd ? path[3] : path[2],
                        odd ? path[2] : path[3];
                }
    mesh.region = VecXi::Zero(num_tets);
    return mesh;
}

}  // namespace sinew::mesh
