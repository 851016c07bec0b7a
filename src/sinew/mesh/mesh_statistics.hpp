#pragma once
/// @file
/// A summary of a mesh for users (`sinew info`) and for sanity checks in tests.

#include <string>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Tets carrying one region tag.
struct RegionCount {
    int tag = 0;       ///< the region tag (TetMesh::region)
    int num_tets = 0;  ///< how many tets carry it
    std::string name;  ///< from TetMesh::region_names; empty when the file names none
};

/// Counts, extent, volumes and element quality of a mesh.
struct MeshStatistics {
    int num_vertices = 0;          ///< #V
    int num_tets = 0;              ///< #T
    int num_boundary_faces = 0;    ///< faces used by exactly one tet (boundary_faces)
    int num_unused_vertices = 0;   ///< vertices used by no tet
    Vec3 bbox_min = Vec3::Zero();  ///< bounding box of all vertices (zero when there are none)
    Vec3 bbox_max = Vec3::Zero();  ///< (see bbox_min)
    double total_volume = 0;  ///< Σ signed tet volumes
    double min_volume = 0;    ///< signed; all 0 when there are no tets
    double max_volume = 0;    ///< signed
    double mean_volume = 0;   ///< total_volume / #T
    /// Worst normalized mean-ratio quality (mean_ratio in tet_geometry.hpp): 1 for a regular
    /// tet, towards 0 for flat ones, negative for inverted ones.
    double min_quality = 0;
    double mean_quality = 0;  ///< the same quality averaged over the tets
    std::vector<RegionCount> regions;  ///< one entry per distinct tag, by increasing tag
};

/// Computes the statistics of `mesh`.
/// @param mesh  any mesh whose indices are in range (as after read_mesh); tets need not be
///              positively oriented (inverted ones show as negative volume and quality)
/// @return the statistics; a mesh without tets gives zeros and no regions
/// @throws Error when a tet refers to a vertex outside [0, #V)
MeshStatistics mesh_statistics(const TetMesh& mesh);

}  // namespace sinew::mesh
