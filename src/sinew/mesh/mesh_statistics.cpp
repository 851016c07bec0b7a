#include <sinew/mesh/mesh_statistics.hpp>

#include <algorithm>
#include <limits>
#include <map>

#include <sinew/common/error.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/tet_geometry.hpp>

namespace sinew::mesh {

MeshStatistics mesh_statistics(const TetMesh& mesh)
{
    MeshStatistics stats;
    stats.num_vertices = mesh.num_vertices();
    stats.num_tets = mesh.num_tets();
    if (stats.num_vertices > 0) {
        stats.bbox_min = mesh.X.colwise().minCoeff().transpose();
        stats.bbox_max = mesh.X.colwise().maxCoeff().transpose();
    }
    if (stats.num_tets == 0) {
        stats.num_unused_vertices = stats.num_vertices;
        return stats;
    }

    if (mesh.T.minCoeff() < 0 || mesh.T.maxCoeff() >= stats.num_vertices)
        fail("mesh_statistics: the tets refer to vertices outside [0, {})", stats.num_vertices);

    stats.num_boundary_faces = static_cast<int>(boundary_faces(mesh.T).rows());
    std::vector<unsigned char> used(static_cast<std::size_t>(stats.num_vertices), 0);
    for (Eigen::Index i = 0; i < mesh.T.size(); ++i) used[mesh.T.data()[i]] = 1;
    stats.num_unused_vertices =
        static_cast<int>(std::count(used.begin(), used.end(), static_cast<unsigned char>(0)));

    stats.min_volume = std::numeric_limits<double>::infinity();
    stats.max_volume = -std::numeric_limits<double>::infinity();
    stats.min_quality = std::numeric_limits<double>::infinity();
    double quality_sum = 0;
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) {
        const Vec3 a = mesh.X.row(mesh.T(t, 0)), b = mesh.X.row(mesh.T(t, 1)),
                   c = mesh.X.row(mesh.T(t, 2)), d = mesh.X.row(mesh.T(t, 3));
        const double volume = signed_volume(a, b, c, d);
        const double quality = mean_ratio(a, b, c, d);
        stats.total_volume += volume;
        stats.min_volume = std::min(stats.min_volume, volume);
        stats.max_volume = std::max(stats.max_volume, volume);
        stats.min_quality = std::min(stats.min_quality, quality);
        quality_sum += quality;
    }
    stats.mean_volume = stats.total_volume / stats.num_tets;
    stats.mean_quality = quality_sum / stats.num_tets;

    std::map<int, int> counts;
    if (mesh.region.size() == mesh.T.rows())
        for (Eigen::Index t = 0; t < mesh.region.size(); ++t) ++counts[mesh.region(t)];
    else
        counts[0] = stats.num_tets;  // untagged: region 0, as validate_mesh would fill in
    for (const auto& [tag, count] : counts) {
        const auto name = mesh.region_names.find(tag);
        stats.regions.push_back(
            {tag, count, name == mesh.region_names.end() ? std::string() : name->second});
    }
    return stats;
}

}  // namespace sinew::mesh
