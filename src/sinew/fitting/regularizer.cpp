#include <sinew/fitting/regularizer.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include <sinew/common/error.hpp>

namespace sinew::fitting {

Regularizer::Regularizer(const mesh::TetMesh& mesh, const std::vector<int>& parameter_of_element, int num_parameters,
                         const VecX& theta0, double smoothness, double prior)
{
    if (!(smoothness >= 0) || !std::isfinite(smoothness)) fail("the smoothness weight β must be a number ≥ 0, got {}", smoothness);
    if (!(prior >= 0) || !std::isfinite(prior)) fail("the prior weight α must be a number ≥ 0, got {}", prior);
    const int nt = mesh.num_tets();
    if (static_cast<int>(parameter_of_element.size()) != nt)
        fail("regularizer: {} parameter indices for {} tets", parameter_of_element.size(), nt);
    if (theta0.size() != num_parameters) fail("regularizer: {} initial values for {} parameters", theta0.size(), num_parameters);
    for (int k : parameter_of_element)
        if (k >= num_parameters) fail("regularizer: parameter {} of {}", k, num_parameters);

    auto vertex = [&](int e, int a) -> Vec3 { return mesh.X.row(mesh.T(e, a)).transpose(); };
    std::vector<Vec3> centroid(static_cast<std::size_t>(nt));
    std::vector<double> volume(static_cast<std::size_t>(nt));
    double total_volume = 0;
    for (int e = 0; e < nt; ++e) {
        centroid[static_cast<std::size_t>(e)] = (vertex(e, 0) + vertex(e, 1) + vertex(e, 2) + vertex(e, 3)) / 4;
        volume[static_cast<std::size_t>(e)] =
            std::abs((vertex(e, 1) - vertex(e, 0)).dot((vertex(e, 2) - vertex(e, 0)).cross(vertex(e, 3) - vertex(e, 0)))) / 6;
        if (parameter_of_element[static_cast<std::size_t>(e)] >= 0) total_volume += volume[static_cast<std::size_t>(e)];
    }
    const double L = (mesh.X.colwise().maxCoeff() - mesh.X.colwise().minCoeff()).norm();

    // Face-adjacent pairs: the two tets of each interior face, both with a parameter of their own.
    std::map<std::array<int, 3>, int> first_tet_of_face;
    for (int e = 0; e < nt; ++e) {
        if (parameter_of_element[static_cast<std::size_t>(e)] < 0) continue;
        for (int skip = 0; skip < 4; ++skip) {
            std::array<int, 3> face{};
            for (int a = 0, j = 0; a < 4; ++a)
                if (a != skip) face[static_cast<std::size_t>(j++)] = mesh.T(e, a);
            std::sort(face.begin(), face.end());
            const auto [it, inserted] = first_tet_of_face.emplace(face, e);
            if (inserted) continue;
            const int other = it->second;
            const Vec3 p0 = mesh.X.row(face[0]).transpose(), p1 = mesh.X.row(face[1]).transpose(),
                       p2 = mesh.X.row(face[2]).transpose();
            const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
            const double distance = (centroid[static_cast<std::size_t>(e)] - centroid[static_cast<std::size_t>(other)]).norm();
            if (!(area > 0) || !(distance > 0)) continue;
            m_pairs.push_back({parameter_of_element[static_cast<std::size_t>(other)],
                               parameter_of_element[static_cast<std::size_t>(e)],
                               std::sqrt(L * L / total_volume * area / distance)});
        }
    }

    std::vector<Eigen::Triplet<double>> entries;
    int rows = 0;
    if (smoothness > 0)
        for (const Pair& pair : m_pairs) {
            const double w = std::sqrt(smoothness) * pair.weight;
            entries.emplace_back(rows, pair.a, w);
            entries.emplace_back(rows, pair.b, -w);
            ++rows;
        }
    std::vector<std::pair<int, double>> prior_rows;  // row, its θ0 term
    if (prior > 0)
        for (int e = 0; e < nt; ++e) {
            const int k = parameter_of_element[static_cast<std::size_t>(e)];
            if (k < 0) continue;
            const double w = std::sqrt(prior * volume[static_cast<std::size_t>(e)] / total_volume);
            entries.emplace_back(rows, k, w);
            prior_rows.emplace_back(rows, w * theta0[k]);
            ++rows;
        }
    m_jacobian.resize(rows, num_parameters);
    m_jacobian.setFromTriplets(entries.begin(), entries.end());
    m_offset = VecX::Zero(rows);
    for (const auto& [row, value] : prior_rows) m_offset[row] = value;
}

VecX Regularizer::residuals(const VecX& theta) const
{
    if (theta.size() != m_jacobian.cols()) fail("regularizer: {} parameters given, {} expected", theta.size(), m_jacobian.cols());
    return m_jacobian * theta - m_offset;
}

}  // namespace sinew::fitting
