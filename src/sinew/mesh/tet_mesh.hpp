#pragma once
/// @file
/// The tetrahedral mesh every other module works on.

#include <map>
#include <string>

#include <sinew/common/types.hpp>

namespace sinew::mesh {

/// A linear tetrahedral mesh in its rest configuration.
///
/// Invariants after validation (validate_mesh): every index in T is in [0, #V); every tet has
/// positive volume with its vertex order (det[X1−X0, X2−X0, X3−X0] > 0); region has #T entries.
/// Vertices used by no tet are allowed (some real meshes have them) and stay unconstrained
/// only if a caller chooses; the simulator pins nothing on its own.
struct TetMesh {
    Points X;       ///< #V×3 rest positions
    Tets T;         ///< #T×4 vertex indices (0-based)
    VecXi region;   ///< #T region tag per tet (Gmsh physical group, MEDIT ref); 0 when untagged
    /// Names of region tags where the file gives them (Gmsh $PhysicalNames), tag → name.
    std::map<int, std::string> region_names;
    /// Per-element scalar arrays from the file (VTK cell data), name → #T values; empty for
    /// formats that have none. Scenes can take material parameters from them.
    std::map<std::string, VecX> cell_data;
    /// Per-vertex arrays from the file (VTK XML point data, e.g. a run's `displacement`),
    /// name → #V×components values; empty for formats and readers that have none.
    std::map<std::string, MatX> point_data;

    int num_vertices() const { return static_cast<int>(X.rows()); }
    int num_tets() const { return static_cast<int>(T.rows()); }
};

}  // namespace sinew::mesh
