#pragma once
/// @file
/// Small irregular tet meshes for fem/energies tests, made without the mesh module so these
/// tests stand alone: a jittered, rotated block of 6-tet cubes.

#include <random>

#include <Eigen/Geometry>

#include <sinew/common/types.hpp>

namespace sinew::testing {

struct SmallMesh {
    Points X;
    Tets T;
};

/// nx×ny×nz cubes of edge h, each split into 6 tets around its main diagonal (conforming),
/// vertices jittered by up to `jitter`·h so the mesh is irregular.
inline SmallMesh jittered_block(int nx, int ny, int nz, double jitter, unsigned seed)
{
    const double h = 0.1;
    auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
    SmallMesh mesh;
    mesh.X.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter * h, jitter * h);
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i)
                mesh.X.row(id(i, j, k)) << i * h + u(rng), j * h + u(rng), k * h + u(rng);
    // The six tets of the Kuhn subdivision: paths from corner 0 to corner 7 along the axes.
    const int paths[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
    std::vector<Eigen::Vector4i> tets;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                for (const auto& path : paths) {
                    int corner = 0;
                    Eigen::Vector4i tet;
                    tet[0] = id(i, j, k);
                    for (int s = 0; s < 3; ++s) {
                        corner |= path[s];
                        tet[s + 1] = id(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1));
                    }
                    tets.push_back(tet);
                }
    mesh.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
    for (std::size_t e = 0; e < tets.size(); ++e) {
        Eigen::Vector4i tet = tets[e];
        Mat3 D;
        for (int c = 0; c < 3; ++c) D.col(c) = (mesh.X.row(tet[c + 1]) - mesh.X.row(tet[0])).transpose();
        if (D.determinant() < 0) std::swap(tet[1], tet[2]);
        mesh.T.row(static_cast<Eigen::Index>(e)) = tet.transpose();
    }
    return mesh;
}

}  // namespace sinew::testing
