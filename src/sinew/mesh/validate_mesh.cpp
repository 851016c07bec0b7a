#include <sinew/mesh/validate_mesh.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/tet_geometry.hpp>

namespace sinew::mesh {
namespace {

std::string describe_tet(const Tets& T, Eigen::Index t)
{
    return fmt::format("tet {} (vertices {}, {}, {}, {}; indices from 0)", t, T(t, 0), T(t, 1),
                       T(t, 2), T(t, 3));
}

}  // namespace

int validate_mesh(TetMesh& mesh, const std::filesystem::path& source)
{
    const auto fail = [&](const std::string& problem) { throw InputError(source, 0, problem); };
    const Points& X = mesh.X;
    Tets& T = mesh.T;
    const Eigen::Index nv = X.rows();
    const Eigen::Index nt = T.rows();

    if (nv == 0) fail("the mesh has no vertices");
    if (nt == 0) fail("the mesh has no tetrahedra");
    for (Eigen::Index v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(X(v, k)))
                fail(fmt::format("vertex {} (counting from 0) has a coordinate that is not a "
                                 "finite number: {}",
                                 v, X(v, k)));
    if (mesh.region.size() != 0 && mesh.region.size() != nt)
        fail(fmt::format("the mesh has {} tets but {} region tags", nt, mesh.region.size()));

    for (Eigen::Index t = 0; t < nt; ++t) {
        for (int i = 0; i < 4; ++i) {
            if (T(t, i) < 0 || T(t, i) >= nv)
                fail(fmt::format("{} refers to vertex {} but the mesh has {} vertices",
                                 describe_tet(T, t), T(t, i), nv));
            for (int j = 0; j < i; ++j)
                if (T(t, i) == T(t, j))
                    fail(fmt::format("{} uses vertex {} twice", describe_tet(T, t), T(t, i)));
        }
    }

    // Check every tet before changing any, so that a failure leaves the mesh as it was given.
    std::vector<Eigen::Index> negative;
    for (Eigen::Index t = 0; t < nt; ++t) {
        const Vec3 a = X.row(T(t, 0)), b = X.row(T(t, 1)), c = X.row(T(t, 2)), d = X.row(T(t, 3));
        const double volume = signed_volume(a, b, c, d);
        const double edge = mean_edge_length(a, b, c, d);
        if (std::abs(volume) <= DEGENERATE_VOLUME * edge * edge * edge)
            fail(fmt::format("{} is degenerate (flat): its volume {:.3g} is at most {:g} × (mean "
                             "edge length {:.3g})³; remove it or re-mesh",
                             describe_tet(T, t), volume, DEGENERATE_VOLUME, edge));
        if (volume < 0) negative.push_back(t);
    }
    for (Eigen::Index t : negative) std::swap(T(t, 2), T(t, 3));
    if (!negative.empty())
        warn("{}: reoriented {} of {} tets that had negative volume with the file's vertex order "
             "(swapped their last two vertices)",
             source.string(), negative.size(), nt);

    if (mesh.region.size() == 0) mesh.region = VecXi::Zero(nt);
    return static_cast<int>(negative.size());
}

}  // namespace sinew::mesh
