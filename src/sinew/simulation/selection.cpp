#include <sinew/simulation/selection.hpp>

#include <algorithm>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sinew/common/error.hpp>

namespace sinew::simulation {
namespace {

using scene::Selector;

/// Region tags a REGIONS selector names, checked against the mesh.
std::set<int> selected_tags(const Selector& s, const mesh::TetMesh& mesh)
{
    std::set<int> present(mesh.region.data(), mesh.region.data() + mesh.region.size());
    std::set<int> tags;
    for (int tag : s.region_tags) {
        if (!present.count(tag))
            throw SceneError(s.json_path + "/regions",
                             fmt::format("the mesh has no region {} (its regions: {})", tag, fmt::join(present, ", ")));
        tags.insert(tag);
    }
    for (const std::string& name : s.region_names) {
        auto it = std::find_if(mesh.region_names.begin(), mesh.region_names.end(),
                               [&](const auto& entry) { return entry.second == name; });
        if (it == mesh.region_names.end()) {
            std::vector<std::string> names;
            for (const auto& [tag, n] : mesh.region_names) names.push_back(fmt::format("'{}' ({})", n, tag));
            throw SceneError(s.json_path + "/regions",
                             fmt::format("the mesh has no region named '{}' (named regions: {})", name,
                                         names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
        }
        tags.insert(it->first);
    }
    return tags;
}

/// Whether a point of the rest shape is inside a geometric selector.
bool contains(const Selector& s, const Vec3& p, const Vec3& lo, const Vec3& hi)
{
    switch (s.kind) {
    case Selector::Kind::ALL: return true;
    case Selector::Kind::BOX: return (p - s.a).minCoeff() >= 0 && (s.b - p).minCoeff() >= 0;
    case Selector::Kind::SPHERE: return (p - s.a).norm() <= s.radius;
    case Selector::Kind::HALF_SPACE: return (p - s.a).dot(s.b) <= 0;
    case Selector::Kind::SIDE: {
        const double tol = s.tolerance * (hi - lo).norm();
        return s.max_side ? p[s.axis] >= hi[s.axis] - tol : p[s.axis] <= lo[s.axis] + tol;
    }
    default: return false;
    }
}

void require_nonempty(const std::vector<int>& selected, const Selector& s, const char* what)
{
    if (selected.empty())
        throw SceneError(s.json_path, fmt::format("selects no {} of the mesh", what));
}

}  // namespace

std::vector<int> select_vertices(const Selector& s, const mesh::TetMesh& mesh)
{
    const int nv = mesh.num_vertices();
    std::vector<bool> used(nv, false);
    for (Eigen::Index i = 0; i < mesh.T.size(); ++i) used[mesh.T.data()[i]] = true;
    std::vector<bool> chosen(nv, false);
    if (s.kind == Selector::Kind::INDICES) {
        for (int v : s.indices) {
            if (v >= nv)
                throw SceneError(s.json_path + "/indices",
                                 fmt::format("vertex {} is out of range (the mesh has {} vertices)", v, nv));
            chosen[v] = true;
        }
    } else if (s.kind == Selector::Kind::REGIONS) {
        const std::set<int> tags = selected_tags(s, mesh);
        for (int e = 0; e < mesh.num_tets(); ++e)
            if (tags.count(mesh.region[e]))
                for (int a = 0; a < 4; ++a) chosen[mesh.T(e, a)] = true;
    } else {
        const Vec3 lo = mesh.X.colwise().minCoeff();
        const Vec3 hi = mesh.X.colwise().maxCoeff();
        for (int v = 0; v < nv; ++v) chosen[v] = contains(s, mesh.X.row(v).transpose(), lo, hi);
    }
    std::vector<int> selected;
    for (int v = 0; v < nv; ++v)
        if (chosen[v] && used[v]) selected.push_back(v);
    require_nonempty(selected, s, "vertex");
    return selected;
}

std::vector<int> select_elements(const Selector& s, const mesh::TetMesh& mesh)
{
    const int nt = mesh.num_tets();
    std::vector<int> selected;
    if (s.kind == Selector::Kind::INDICES) {
        std::set<int> unique;
        for (int e : s.indices) {
            if (e >= nt)
                throw SceneError(s.json_path + "/indices",
                                 fmt::format("element {} is out of range (the mesh has {} tets)", e, nt));
            unique.insert(e);
        }
        selected.assign(unique.begin(), unique.end());
    } else if (s.kind == Selector::Kind::REGIONS) {
        const std::set<int> tags = selected_tags(s, mesh);
        for (int e = 0; e < nt; ++e)
            if (tags.count(mesh.region[e])) selected.push_back(e);
    } else {
        const Vec3 lo = mesh.X.colwise().minCoeff();
        const Vec3 hi = mesh.X.colwise().maxCoeff();
        for (int e = 0; e < nt; ++e) {
            Vec3 centroid = Vec3::Zero();
            for (int a = 0; a < 4; ++a) centroid += mesh.X.row(mesh.T(e, a)).transpose() / 4;
            if (contains(s, centroid, lo, hi)) selected.push_back(e);
        }
    }
    require_nonempty(selected, s, "element");
    return selected;
}

}  // namespace sinew::simulation
