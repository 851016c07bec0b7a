#pragma once
/// @file
/// The small body both partitioners' tests cut.

#include <vector>

#include <sinew/fem/dof_map.hpp>
#include <sinew/mesh/box_mesh.hpp>

namespace sinew::testing {

struct PartitionCase {
    mesh::TetMesh mesh;
    fem::DofMap dofs;
};

/// A 6 × 3 × 2-cell box (216 tets) with the x = 0 face fixed and one more vertex fixed in y only,
/// so some vertices have fewer than three free DOFs.
inline PartitionCase box_case()
{
    PartitionCase c{mesh::box_mesh(Vec3(0, 0, 0), Vec3(3, 1, 0.5), Vec3i(6, 3, 2)), {}};
    std::vector<bool> fixed(static_cast<std::size_t>(3 * c.mesh.num_vertices()), false);
    for (int v = 0; v < c.mesh.num_vertices(); ++v)
        if (c.mesh.X(v, 0) == 0)
            for (int a = 0; a < 3; ++a) fixed[static_cast<std::size_t>(3 * v + a)] = true;
    fixed[static_cast<std::size_t>(3 * (c.mesh.num_vertices() - 1) + 1)] = true;
    c.dofs = fem::DofMap(fixed);
    return c;
}

}  // namespace sinew::testing
