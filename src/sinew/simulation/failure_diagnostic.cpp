#include <sinew/simulation/failure_diagnostic.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/LU>
#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::simulation {

namespace {

Vec3 centroid(const Eigen::Ref<const VecX>& q, const Tets& T, int e)
{
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) c += q.segment<3>(3 * T(e, k));
    return c / 4;
}

// Sort keys that put non-finite values where they belong: a NaN J or an infinite ψ is the
// worst an element can be.
double volume_ratio_key(double J) { return std::isnan(J) ? -HUGE_VAL : J; }
double energy_key(double psi) { return std::isfinite(psi) ? psi : HUGE_VAL; }

}  // namespace

std::vector<double> volume_ratios(const std::vector<Mat3>& F)
{
    std::vector<double> J(F.size());
    for (std::size_t e = 0; e < F.size(); ++e) J[e] = F[e].allFinite() ? F[e].determinant() : std::nan("");
    return J;
}

FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, int count)
{
    if (!model.elastic_is_whole())
        fail("diagnose_elements: the model keeps {} of the {} elements; give every element's J and psi",
             model.elastic_elements().size(), model.num_tets());
    const VecX psi = model.elastic().energy_densities(q);
    const std::vector<double> J = volume_ratios(model.elastic().deformation_gradients(q));
    const VecXi& material = model.material_of_element();
    return diagnose_elements(model, q, J, std::span<const double>(psi.data(), static_cast<std::size_t>(psi.size())),
                             std::span<const int>(material.data(), static_cast<std::size_t>(material.size())), count);
}

FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, std::span<const double> J,
                                    std::span<const double> psi, std::span<const int> material, int count)
{
    return diagnose_elements(model, q, J, psi, material, {}, {}, count);
}

FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, std::span<const double> J,
                                    std::span<const double> psi, std::span<const int> material,
                                    std::span<const double> rest_centroids, std::span<const double> centroids,
                                    int count)
{
    FailureDiagnostic d;
    const mesh::TetMesh& mesh = model.mesh();
    const int nt = model.num_tets();
    if (J.size() != static_cast<std::size_t>(nt) || psi.size() != static_cast<std::size_t>(nt) ||
        material.size() != static_cast<std::size_t>(nt))
        fail("diagnose_elements: {} volume ratios, {} energy densities and {} materials for {} elements", J.size(),
             psi.size(), material.size(), nt);
    const bool given = !rest_centroids.empty() || !centroids.empty();
    if (given && (rest_centroids.size() != 3 * static_cast<std::size_t>(nt) || centroids.size() != rest_centroids.size()))
        fail("diagnose_elements: {} rest and {} current centroid coordinates for {} elements", rest_centroids.size(),
             centroids.size(), nt);
    if (!given && !model.mesh_is_whole())
        fail("diagnose_elements: the mesh keeps {} of the {} elements; give every element's centroids",
             mesh.num_tets(), nt);
    for (Eigen::Index i = 0; i < q.size(); i += 3)
        if (!q.segment<3>(i).allFinite()) ++d.non_finite_vertices;
    for (int e = 0; e < nt; ++e) {
        const bool finite = !std::isnan(J[e]);
        if (finite && J[e] <= 0) ++d.inverted_elements;
        if (!finite || !std::isfinite(psi[e])) ++d.non_finite_elements;
    }

    const VecX rest = model.rest_positions();
    auto report = [&](int e) {
        ElementDiagnostic r;
        r.element = e;
        r.material = material[static_cast<std::size_t>(e)];
        r.volume_ratio = J[e];
        r.energy_density = psi[e];
        if (given) {
            r.rest_centroid = Eigen::Map<const Vec3>(rest_centroids.data() + 3 * static_cast<std::size_t>(e));
            r.centroid = Eigen::Map<const Vec3>(centroids.data() + 3 * static_cast<std::size_t>(e));
        } else {
            r.rest_centroid = centroid(rest, mesh.T, e);
            r.centroid = centroid(q, mesh.T, e);
        }
        return r;
    };
    std::vector<int> order(static_cast<std::size_t>(nt));
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(count, 0)), order.size());
    // Ties broken by index, so the report is the same on every run.
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(), [&](int a, int b) {
        const double ka = volume_ratio_key(J[a]), kb = volume_ratio_key(J[b]);
        return ka != kb ? ka < kb : a < b;
    });
    for (std::size_t i = 0; i < n; ++i) d.smallest_volume_ratio.push_back(report(order[i]));
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(), [&](int a, int b) {
        const double ka = energy_key(psi[a]), kb = energy_key(psi[b]);
        return ka != kb ? ka > kb : a < b;
    });
    for (std::size_t i = 0; i < n; ++i) d.largest_energy_density.push_back(report(order[i]));
    return d;
}

namespace {

// JSON has no NaN or ∞: they are written as strings, which a reader can still tell apart.
nlohmann::json json_number(double x)
{
    if (std::isfinite(x)) return x;
    return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
}

nlohmann::json vec(const Vec3& v)
{
    return nlohmann::json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

nlohmann::json element_json(const ElementDiagnostic& r)
{
    return {{"element", r.element},
            {"material", r.material},
            {"volume_ratio", json_number(r.volume_ratio)},
            {"energy_density", json_number(r.energy_density)},
            {"rest_centroid", vec(r.rest_centroid)},
            {"centroid", vec(r.centroid)}};
}

std::string element_line(const ElementDiagnostic& r)
{
    return fmt::format("    tet {:<8} J = {:<11.4g} psi = {:<11.4g} J/m^3  at rest ({:.4g}, {:.4g}, {:.4g}), material {}\n",
                       r.element, r.volume_ratio, r.energy_density, r.rest_centroid.x(), r.rest_centroid.y(),
                       r.rest_centroid.z(), r.material);
}

}  // namespace

nlohmann::json to_json(const FailureDiagnostic& d)
{
    nlohmann::json smallest = nlohmann::json::array(), largest = nlohmann::json::array();
    for (const ElementDiagnostic& r : d.smallest_volume_ratio) smallest.push_back(element_json(r));
    for (const ElementDiagnostic& r : d.largest_energy_density) largest.push_back(element_json(r));
    return {{"inverted_elements", d.inverted_elements},
            {"non_finite_elements", d.non_finite_elements},
            {"non_finite_vertices", d.non_finite_vertices},
            {"smallest_volume_ratio", smallest},
            {"largest_energy_density", largest}};
}

std::string describe(const FailureDiagnostic& d)
{
    std::string out = fmt::format("  {} inverted elements, {} with a non-finite energy, {} non-finite vertices\n",
                                  d.inverted_elements, d.non_finite_elements, d.non_finite_vertices);
    out += "  smallest volume ratio J = det F:\n";
    for (const ElementDiagnostic& r : d.smallest_volume_ratio) out += element_line(r);
    out += "  largest energy density:\n";
    for (const ElementDiagnostic& r : d.largest_energy_density) out += element_line(r);
    return out;
}

}  // namespace sinew::simulation
