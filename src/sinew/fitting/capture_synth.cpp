#include <sinew/fitting/capture_synth.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/fitting/probe_problem.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/simulation/model.hpp>

namespace sinew::fitting {

MeasurementSet capture_synth(const scene::Scene& scene, const CaptureOptions& options,
                             const std::filesystem::path& directory)
{
    if (options.measurements < 1) fail("capture-synth: --measurements must be at least 1");
    if (options.markers < 1) fail("capture-synth: --markers must be at least 1");
    if (!(options.noise >= 0)) fail("capture-synth: --noise must be ≥ 0");
    const simulation::Model model(scene);
    const mesh::TetMesh& mesh = model.mesh();
    const Points& X = mesh.X;
    const Triangles& F = model.boundary();
    const int n = static_cast<int>(X.rows());
    const double diagonal = (X.colwise().maxCoeff() - X.colwise().minCoeff()).norm();
    std::vector<bool> fixed(3 * static_cast<std::size_t>(n));
    for (int i = 0; i < 3 * n; ++i) fixed[static_cast<std::size_t>(i)] = model.dofs().is_fixed(i);
    auto vertex_fixed = [&](int v) { return fixed[3 * static_cast<std::size_t>(v)] || fixed[3 * static_cast<std::size_t>(v) + 1] || fixed[3 * static_cast<std::size_t>(v) + 2]; };

    // Outward area-weighted vertex normals; distance of each boundary vertex to the fixed set.
    Points normal = Points::Zero(n, 3);
    std::vector<bool> on_boundary(static_cast<std::size_t>(n), false);
    for (int f = 0; f < F.rows(); ++f) {
        const Vec3 a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
        const Vec3 area_normal = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) {
            normal.row(F(f, k)) += area_normal.transpose();
            on_boundary[static_cast<std::size_t>(F(f, k))] = true;
        }
    }
    const double radius = options.radius * diagonal;
    std::vector<int> candidates;
    for (int v = 0; v < n; ++v) {
        if (!on_boundary[static_cast<std::size_t>(v)] || vertex_fixed(v)) continue;
        bool near_fixed = false;
        for (int u = 0; u < n && !near_fixed; ++u)
            near_fixed = vertex_fixed(u) && (X.row(u) - X.row(v)).norm() < 2 * radius;
        if (!near_fixed) candidates.push_back(v);
    }
    if (candidates.empty()) fail("capture-synth: no surface vertex farther than 2 probe radii from the fixed vertices");

    std::mt19937_64 rng(options.seed);
    // Probe sites: a random first one, then farthest-point sampling over the candidates.
    std::vector<int> sites{candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)]};
    while (static_cast<int>(sites.size()) < options.measurements) {
        int best = -1;
        double best_distance = -1;
        for (int v : candidates) {
            double d = std::numeric_limits<double>::infinity();
            for (int s : sites) d = std::min(d, (X.row(v) - X.row(s)).norm());
            if (d > best_distance) {
                best_distance = d;
                best = v;
            }
        }
        if (best_distance <= 0) break;  // fewer distinct candidates than measurements asked
        sites.push_back(best);
    }

    // Markers: random points of random boundary faces (no fixed vertex), in the tet of the face.
    std::map<std::array<int, 3>, int> tet_of_face;
    for (int e = 0; e < mesh.T.rows(); ++e)
        for (int skip = 0; skip < 4; ++skip) {
            std::array<int, 3> key{};
            for (int a = 0, j = 0; a < 4; ++a)
                if (a != skip) key[static_cast<std::size_t>(j++)] = mesh.T(e, a);
            std::sort(key.begin(), key.end());
            tet_of_face[key] = e;
        }
    std::vector<int> faces;
    for (int f = 0; f < F.rows(); ++f)
        if (!vertex_fixed(F(f, 0)) && !vertex_fixed(F(f, 1)) && !vertex_fixed(F(f, 2))) faces.push_back(f);
    if (faces.empty()) fail("capture-synth: every boundary face touches a fixed vertex: nowhere to put markers");
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Marker> markers;
    for (int i = 0; i < options.markers; ++i) {
        const int f = faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
        double s = unit(rng), t = unit(rng);
        if (s + t > 1) {
            s = 1 - s;
            t = 1 - t;
        }
        const std::array<double, 3> face_b{1 - s - t, s, t};
        std::array<int, 3> key{F(f, 0), F(f, 1), F(f, 2)};
        std::sort(key.begin(), key.end());
        const int e = tet_of_face.at(key);
        Marker m;
        m.id = fmt::format("k{:03d}", i);
        m.tet = e;
        for (int a = 0; a < 4; ++a)
            for (int k = 0; k < 3; ++k)
                if (mesh.T(e, a) == F(f, k)) m.barycentric[static_cast<std::size_t>(a)] = face_b[static_cast<std::size_t>(k)];
        markers.push_back(m);
    }

    MeasurementSet set;
    set.source = directory / "measurements.json";
    for (std::size_t i = 0; i < sites.size(); ++i) {
        Measurement m;
        m.name = fmt::format("probe_{:02d}", i);
        m.contact = X.row(sites[i]).transpose();
        m.radius = radius;
        m.direction = -normal.row(sites[i]).transpose().normalized();
        m.displacement = options.depth * diagonal;
        m.json_path = fmt::format("/measurements/{}", i);
        const std::vector<int> footprint = probe_footprint(X, F, fixed, m.contact, m.radius);
        for (const Marker& k : markers) {
            bool under_probe = false;
            for (int a = 0; a < 4; ++a)
                if (k.barycentric[static_cast<std::size_t>(a)] > 0 &&
                    std::binary_search(footprint.begin(), footprint.end(), mesh.T(k.tet, a)))
                    under_probe = true;
            if (!under_probe) m.markers.push_back(k);
        }
        m.force = 0;  // filled below
        set.measurements.push_back(m);
    }

    ProbeProblem problem(scene, set, Grouping::HOMOGENEOUS);
    const double marker_sigma_fraction = options.noise > 0 ? options.noise : 1e-3;
    std::normal_distribution<double> gaussian(0.0, 1.0);
    for (std::size_t i = 0; i < set.measurements.size(); ++i) {
        Measurement& m = set.measurements[i];
        const ProbeResult result = problem.simulate_scene_materials(static_cast<int>(i));
        const double sigma = marker_sigma_fraction * std::abs(*m.displacement);
        for (std::size_t j = 0; j < m.markers.size(); ++j) {
            Marker& k = m.markers[j];
            k.sigma = sigma;
            k.measured = result.marker_positions[j];
            for (int c = 0; c < 3; ++c) k.measured[c] += options.noise * std::abs(*m.displacement) * gaussian(rng);
        }
        m.force_sigma = std::max(marker_sigma_fraction * std::abs(result.force), 1e-12);
        m.force = result.force + options.noise * std::abs(result.force) * gaussian(rng);
    }
    write_measurements(directory, set);

    // The ground truth for comparison: E = 9KG/(3K + G) per tet from the model's fields.
    std::vector<double> G, K;
    for (const simulation::ParameterField& field : model.parameter_fields()) {
        if (field.name == "shear_modulus") G.assign(field.values.begin(), field.values.end());
        if (field.name == "bulk_modulus") K.assign(field.values.begin(), field.values.end());
    }
    std::vector<output::Field> cells;
    if (!G.empty() && G.size() == K.size()) {
        output::Field E{"youngs_modulus", 1, std::vector<double>(G.size())};
        for (std::size_t e = 0; e < G.size(); ++e) E.values[e] = 9 * K[e] * G[e] / (3 * K[e] + G[e]);
        cells.push_back(E);
    }
    output::write_vtu(directory / "ground_truth.vtu", X, mesh.T, {}, cells,
                      {output::IntField{"material", std::vector<int>(model.material_of_element().begin(), model.material_of_element().end())}});
    return set;
}

}  // namespace sinew::fitting
