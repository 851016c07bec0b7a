#include <sinew/fitting/probe_problem.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <set>
#include <span>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/fem/element_kinematics.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/simulation/model.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::fitting {
namespace {

/// Models whose ψ is linear in E at fixed ν (every parameter they derive from (μ, λ) is a
/// modulus and ψ is linear in those): ∂g/∂E is then g/E exactly.
const std::set<std::string> LINEAR_IN_E = {"linear", "corotated", "stvk", "neo_hookean", "neo_hookean_isochoric",
                                           "stable_neo_hookean"};

/// The scene set up for one-step quasi-static probe solves.
scene::Scene quasi_static_scene(const scene::Scene& original)
{
    scene::Scene s = original;
    s.time.integrator = "quasi_static";
    s.time.dt = 1.0;
    s.time.duration = 1.0;
    s.time.frame_dt = 0;
    s.time.split_above_iterations = 0;
    s.time.error_tolerance = 0;
    s.damping = scene::DampingSettings{};
    // The sensitivities hold at equilibrium: solve tightly (round-off-limited is accepted).
    s.integrator_options.optimizer.tolerance = 1e-11;
    s.output.display.reset();
    s.output.render.reset();
    return s;
}

}  // namespace

std::vector<int> probe_footprint(const Points& X, const Triangles& boundary, const std::vector<bool>& fixed,
                                 const Vec3& contact, double radius)
{
    std::set<int> vertices;
    for (int f = 0; f < boundary.rows(); ++f)
        for (int a = 0; a < 3; ++a) {
            const int v = boundary(f, a);
            if (fixed[3 * v] || fixed[3 * v + 1] || fixed[3 * v + 2]) continue;
            if ((X.row(v).transpose() - contact).norm() <= radius) vertices.insert(v);
        }
    return {vertices.begin(), vertices.end()};
}

struct ProbeProblem::Impl {
    scene::Scene base;                 // quasi-static version of the scene
    std::unique_ptr<simulation::Model> model;  // on the scene's own materials
    std::vector<bool> fixed;           // 3#V DOFs fixed by the scene (not by probes)
    std::unique_ptr<fem::HessianPattern> pattern;  // over the DOFs not in `fixed`
    std::vector<std::vector<int>> footprints;      // per measurement
};

ProbeProblem::ProbeProblem(const scene::Scene& scene, MeasurementSet set, Grouping grouping)
    : ProbeProblem(scene, std::move(set), Parametrization{grouping, {}, Parametrization{}.max_parameters})
{
}

ProbeProblem::ProbeProblem(const scene::Scene& scene, MeasurementSet set, const Parametrization& parametrization)
    : m_scene(scene), m_set(std::move(set)), m_impl(std::make_unique<Impl>())
{
    if (!scene.contact.obstacles.empty())
        throw SceneError("/contact", "probe simulations do not model contact: remove the obstacles", scene.source.string());
    m_impl->base = quasi_static_scene(scene);
    m_impl->model = std::make_unique<simulation::Model>(m_impl->base);
    const simulation::Model& model = *m_impl->model;
    const mesh::TetMesh& mesh = model.mesh();
    const int n = static_cast<int>(mesh.X.rows());
    m_impl->fixed.assign(3 * static_cast<std::size_t>(n), false);
    for (int i = 0; i < 3 * n; ++i) m_impl->fixed[static_cast<std::size_t>(i)] = model.dofs().is_fixed(i);
    m_impl->pattern = std::make_unique<fem::HessianPattern>(mesh.T, n, fem::DofMap(m_impl->fixed));

    attach_markers(mesh.X, mesh.T, m_set);
    for (const Measurement& m : m_set.measurements) {
        std::vector<int> footprint = probe_footprint(mesh.X, model.boundary(), m_impl->fixed, m.contact, m.radius);
        if (footprint.empty())
            throw InputError(m_set.source, 0,
                             fmt::format("{}: no free surface vertex within radius {} of the contact point ({}, {}, {})",
                                         m.json_path, m.radius, m.contact.x(), m.contact.y(), m.contact.z()));
        m_impl->footprints.push_back(std::move(footprint));
    }
    m_warm.resize(m_set.measurements.size());

    // Groups: material entries that keep at least one tet.
    const int num_materials = static_cast<int>(scene.materials.size());
    std::vector<int> count(static_cast<std::size_t>(num_materials), 0);
    for (int e = 0; e < model.material_of_element().size(); ++e) ++count[static_cast<std::size_t>(model.material_of_element()[e])];
    m_group_of_material.assign(static_cast<std::size_t>(num_materials), -1);
    auto constant_E = [&](int i) {
        const auto& E = scene.materials[static_cast<std::size_t>(i)].youngs_modulus;
        return E && E->kind == scene::ScalarField::Kind::CONSTANT ? E->value : std::nan("");
    };
    const Grouping grouping = parametrization.grouping;
    const VecXi& material_of_element = model.material_of_element();
    if (grouping == Grouping::HOMOGENEOUS) {
        ParameterGroup g;
        g.name = "body";
        double log_sum = 0;
        for (int i = 0; i < num_materials; ++i) {
            if (count[static_cast<std::size_t>(i)] == 0) continue;
            m_group_of_material[static_cast<std::size_t>(i)] = 0;
            g.materials.push_back(i);
            g.num_elements += count[static_cast<std::size_t>(i)];
            log_sum += count[static_cast<std::size_t>(i)] * std::log(constant_E(i));
        }
        g.initial_youngs_modulus = std::exp(log_sum / g.num_elements);
        m_groups.push_back(g);
    } else {
        std::vector<bool> per_element(static_cast<std::size_t>(num_materials), false);
        if (grouping == Grouping::PER_ELEMENT) {
            if (parametrization.elements_of.empty()) per_element.assign(per_element.size(), true);
            for (std::size_t k = 0; k < parametrization.elements_of.size(); ++k) {
                const int i = parametrization.elements_of[k];
                if (i < 0 || i >= num_materials)
                    throw SceneError(fmt::format("/fit/elements_of/{}", k),
                                     fmt::format("material {} does not exist (the scene has {})", i, num_materials),
                                     scene.source.string());
                per_element[static_cast<std::size_t>(i)] = true;
            }
            long parameters = 0;
            for (int i = 0; i < num_materials; ++i)
                if (count[static_cast<std::size_t>(i)] > 0)
                    parameters += per_element[static_cast<std::size_t>(i)] ? count[static_cast<std::size_t>(i)] : 1;
            if (parameters > parametrization.max_parameters) {
                const double p = static_cast<double>(parameters);
                throw SceneError("/fit/max_parameters",
                                 fmt::format("fitting per element gives {} parameters, more than max_parameters = {}: "
                                             "the Gauss–Newton matrix, its damped copy and the covariance are dense "
                                             "{}×{} ({:.0f} MiB) and each iteration factorizes one (about {:.2g} "
                                             "flops). Coarsen the mesh, fit per element only some materials "
                                             "(fit.elements_of), or raise fit.max_parameters (--max-parameters)",
                                             parameters, parametrization.max_parameters, parameters, parameters,
                                             3 * 8 * p * p / (1024.0 * 1024.0), p * p * p / 3),
                                 scene.source.string());
            }
        }
        for (int i = 0; i < num_materials; ++i) {
            if (count[static_cast<std::size_t>(i)] == 0) continue;
            m_group_of_material[static_cast<std::size_t>(i)] = static_cast<int>(m_groups.size());
            if (per_element[static_cast<std::size_t>(i)]) {
                for (int e = 0; e < material_of_element.size(); ++e) {
                    if (material_of_element[e] != i) continue;
                    ParameterGroup g;
                    g.name = fmt::format("element_{}", e);
                    g.materials = {i};
                    g.num_elements = 1;
                    g.element = e;
                    g.initial_youngs_modulus = constant_E(i);
                    m_groups.push_back(g);
                }
                continue;
            }
            ParameterGroup g;
            g.name = fmt::format("material_{}", i);
            g.materials = {i};
            g.num_elements = count[static_cast<std::size_t>(i)];
            g.initial_youngs_modulus = constant_E(i);
            m_groups.push_back(g);
        }
    }
    if (parametrization.poisson_ratio) {
        ParameterGroup g;
        g.name = "poisson_ratio";
        g.poisson_ratio = true;
        double sum = 0;
        for (int i = 0; i < num_materials; ++i) {
            if (count[static_cast<std::size_t>(i)] == 0) continue;
            const auto& nu = scene.materials[static_cast<std::size_t>(i)].poisson_ratio;
            g.materials.push_back(i);
            g.num_elements += count[static_cast<std::size_t>(i)];
            sum += count[static_cast<std::size_t>(i)] *
                   (nu && nu->kind == scene::ScalarField::Kind::CONSTANT ? nu->value : std::nan(""));
        }
        g.initial_youngs_modulus = sum / g.num_elements;
        m_poisson_parameter = static_cast<int>(m_groups.size());
        m_groups.push_back(g);
    }
    m_group_of_element.resize(material_of_element.size());
    for (int e = 0; e < m_group_of_element.size(); ++e)
        m_group_of_element[e] = m_group_of_material[static_cast<std::size_t>(material_of_element[e])];
    for (std::size_t k = 0; k < m_groups.size(); ++k)
        if (m_groups[k].element >= 0) m_group_of_element[m_groups[k].element] = static_cast<int>(k);
}

ProbeProblem::~ProbeProblem() = default;

const mesh::TetMesh& ProbeProblem::mesh() const
{
    return m_impl->model->mesh();
}

std::vector<int> ProbeProblem::own_parameter_of_element() const
{
    std::vector<int> own(static_cast<std::size_t>(m_group_of_element.size()), -1);
    for (std::size_t k = 0; k < m_groups.size(); ++k)
        if (m_groups[k].element >= 0) own[static_cast<std::size_t>(m_groups[k].element)] = static_cast<int>(k);
    return own;
}

VecX ProbeProblem::initial_theta() const
{
    VecX theta(num_parameters());
    for (int k = 0; k < num_parameters(); ++k) theta[k] = std::log(m_groups[static_cast<std::size_t>(k)].initial_youngs_modulus);
    if (m_poisson_parameter >= 0) theta[m_poisson_parameter] = m_groups[static_cast<std::size_t>(m_poisson_parameter)].initial_youngs_modulus;
    return theta;
}

VecX ProbeProblem::parameter_values(const VecX& theta) const
{
    VecX values = theta.array().exp();
    if (m_poisson_parameter >= 0) values[m_poisson_parameter] = theta[m_poisson_parameter];
    return values;
}

VecX ProbeProblem::parameter_std(const VecX& theta, const VecX& theta_std) const
{
    VecX values = parameter_values(theta).cwiseProduct(theta_std);
    if (m_poisson_parameter >= 0) values[m_poisson_parameter] = theta_std[m_poisson_parameter];
    return values;
}

scene::Scene ProbeProblem::scene_with(const VecX& theta) const
{
    scene::Scene s = m_impl->base;
    // Every fitted entry reads its tets' moduli from one per-tet array (tets of entries that
    // are not fitted are never read from it).
    auto E = std::make_shared<VecX>(m_group_of_element.size());
    for (Eigen::Index e = 0; e < m_group_of_element.size(); ++e)
        (*E)[e] = m_group_of_element[e] >= 0 ? std::exp(theta[m_group_of_element[e]]) : std::nan("");
    for (std::size_t i = 0; i < s.materials.size(); ++i) {
        const int k = m_group_of_material[i];
        if (k < 0) continue;
        scene::MaterialAssignment& material = s.materials[i];
        const std::string source = m_scene.source.string();
        if (!LINEAR_IN_E.count(material.model))
            throw SceneError(material.json_path + "/model",
                             fmt::format("fitting Young's modulus needs a model whose energy is linear in it at fixed "
                                         "Poisson's ratio (linear, corotated, stvk, neo_hookean, neo_hookean_isochoric, "
                                         "stable_neo_hookean), not '{}'", material.model),
                             source);
        if (!material.youngs_modulus || !material.poisson_ratio || material.mu || material.lambda)
            throw SceneError(material.json_path,
                             "fitting needs youngs_modulus (the initial guess) and poisson_ratio (held fixed)", source);
        if (material.youngs_modulus->kind != scene::ScalarField::Kind::CONSTANT)
            throw SceneError(material.youngs_modulus->json_path, "fitting needs a number as the initial Young's modulus",
                             source);
        if (!material.parameters.empty() || material.parameter_file)
            throw SceneError(material.json_path, "fitting sets Young's modulus: remove the model parameters and "
                                                 "parameter_file of this material", source);
        material.youngs_modulus->kind = scene::ScalarField::Kind::VALUES;
        material.youngs_modulus->values = E;
        if (m_poisson_parameter >= 0) {
            const double nu = theta[m_poisson_parameter];
            // Outside (−1, ½) there is no material: the fit takes it as a failed step.
            if (!(nu > -1 && nu < 0.5)) fail("Poisson's ratio {} is outside (−1, 0.5)", nu);
            if (material.poisson_ratio->kind != scene::ScalarField::Kind::CONSTANT)
                throw SceneError(material.poisson_ratio->json_path, "fitting Poisson's ratio needs a number as its initial value",
                                 source);
            material.poisson_ratio->value = nu;
        }
    }
    return s;
}

ProbeResult ProbeProblem::solve(int index, const scene::Scene& materials_scene, bool with_jacobian, MatX* jacobian,
                                int* back_solves)
{
    const Measurement& m = m_set.measurements[static_cast<std::size_t>(index)];
    const std::vector<int>& footprint = m_impl->footprints[static_cast<std::size_t>(index)];
    scene::Scene s = materials_scene;
    scene::Selector probe;
    probe.kind = scene::Selector::Kind::INDICES;
    probe.indices = footprint;
    probe.json_path = m.json_path;
    const bool prescribed = m.displacement.has_value();
    if (prescribed) {
        scene::PrescribedMotion motion;
        motion.vertices = probe;
        scene::Keyframe key;
        key.time = 1.0;
        key.translation = *m.displacement * m.direction;
        motion.keyframes = {key};
        motion.json_path = m.json_path;
        s.prescribed.push_back(motion);
    } else {
        scene::NodalForce load;
        load.vertices = probe;
        load.force = *m.force * m.direction;
        s.forces.push_back(load);
    }
    simulation::Simulation sim(s);
    // The caller records the equilibrium as the next warm start (evaluate: on every rank).
    const VecX& warm = m_warm[static_cast<std::size_t>(index)];
    if (warm.size() == sim.state().q.size()) sim.state().q = warm;
    const time_integration::StepReport report = sim.step();
    ++m_simulations;
    if (report.status != time_integration::StepStatus::OK)
        throw Error(fmt::format("{}: measurement '{}': the probe's equilibrium was not found ({}{}{})",
                                m_set.source.string(), m.name, time_integration::to_string(report.status),
                                report.message.empty() ? "" : ": ", report.message));
    const simulation::Model& model = sim.model();
    ProbeResult result;
    result.x = sim.state().q;
    result.footprint = footprint;
    const mesh::TetMesh& mesh = model.mesh();
    for (const Marker& k : m.markers) {
        Vec3 p = Vec3::Zero();
        for (int a = 0; a < 4; ++a) p += k.barycentric[static_cast<std::size_t>(a)] * result.x.segment<3>(3 * mesh.T(k.tet, a));
        result.marker_positions.push_back(p);
    }
    // The probe holds the footprint where it is against ∇V: its force on the body is +∇V there.
    VecX g = VecX::Zero(result.x.size());
    model.potential().add_gradient(result.x, 1.0, g);
    if (prescribed)
        for (int v : footprint) result.force += m.direction.dot(g.segment<3>(3 * v));
    else
        result.force = *m.force;
    if (!with_jacobian) return result;

    // ∂g/∂θ_k: the elastic gradient of group k's elements (ψ linear in E_k, θ_k = log E_k);
    // sparse: 12 entries per tet.
    const int p = num_parameters();
    const int n3 = static_cast<int>(result.x.size());
    std::vector<Eigen::Triplet<double>> d_entries;
    d_entries.reserve(12 * static_cast<std::size_t>(mesh.T.rows()));
    const std::vector<Mat3> P = model.elastic().stresses(result.x);
    const fem::RestShape& rest = model.elastic().rest_shape();
    for (int e = 0; e < mesh.T.rows(); ++e) {
        const int k = m_group_of_element[e];
        if (k < 0) continue;
        const Vec12 ge = fem::element_gradient(P[static_cast<std::size_t>(e)], rest.Dm_inv[static_cast<std::size_t>(e)], rest.volume[e]);
        for (int a = 0; a < 4; ++a)
            for (int c = 0; c < 3; ++c) d_entries.emplace_back(3 * mesh.T(e, a) + c, k, ge[3 * a + c]);
    }
    if (m_poisson_parameter >= 0) {
        // ∂g/∂ν at fixed E: the elastic gradients at unit μ and unit λ (ψ linear in the row
        // parameters_from_lame(μ, λ), itself linear), times ∂μ/∂ν and ∂λ/∂ν of each tet.
        const double nu = m_theta[m_poisson_parameter];
        const std::vector<Mat3> F = model.elastic().deformation_gradients(result.x);
        const VecXi& block = model.elastic().block_of_element();
        for (int e = 0; e < mesh.T.rows(); ++e) {
            if (m_group_of_element[e] < 0) continue;
            const materials::Material& material = model.elastic().material(block[e]);
            const std::vector<double> unit_mu = material.parameters_from_lame(1, 0);
            const std::vector<double> unit_lambda = material.parameters_from_lame(0, 1);
            std::array<Mat3, 2> stress;
            for (int which = 0; which < 2; ++which) {
                materials::MaterialBatch batch;
                batch.F = std::span<const Mat3>(&F[static_cast<std::size_t>(e)], 1);
                batch.parameters = which == 0 ? unit_mu.data() : unit_lambda.data();
                batch.P = std::span<Mat3>(&stress[static_cast<std::size_t>(which)], 1);
                material.evaluate(batch);
            }
            const double E = std::exp(m_theta[m_group_of_element[e]]);
            const double dmu = -E / (2 * (1 + nu) * (1 + nu));
            const double dlambda = E * (1 + 2 * nu * nu) / ((1 + nu) * (1 + nu) * (1 - 2 * nu) * (1 - 2 * nu));
            const Vec12 ge = fem::element_gradient(dmu * stress[0] + dlambda * stress[1],
                                                   rest.Dm_inv[static_cast<std::size_t>(e)], rest.volume[e]);
            for (int a = 0; a < 4; ++a)
                for (int c = 0; c < 3; ++c) d_entries.emplace_back(3 * mesh.T(e, a) + c, m_poisson_parameter, ge[3 * a + c]);
        }
    }
    Eigen::SparseMatrix<double> D(n3, p);
    D.setFromTriplets(d_entries.begin(), d_entries.end());

    // The exact Hessian over every DOF the scene leaves free, split into F (free in this
    // measurement) and P (the prescribed footprint).
    const fem::HessianPattern& pattern = *m_impl->pattern;
    const fem::DofMap& dofs = pattern.dofs();
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    VecX scratch = VecX::Zero(n3);
    model.potential().add_gradient_hessian(result.x, 1.0, scratch, pattern,
                                           std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())),
                                           materials::PsdProjection::NONE);
    std::vector<bool> in_footprint(static_cast<std::size_t>(n3), false);
    if (prescribed)
        for (int v : footprint)
            for (int c = 0; c < 3; ++c) in_footprint[static_cast<std::size_t>(3 * v + c)] = true;
    std::vector<int> f_of_full(static_cast<std::size_t>(n3), -1);  // F index of each full DOF
    std::vector<int> f_index(static_cast<std::size_t>(dofs.num_free()), -1);
    std::vector<int> f_full;  // full DOF of each F index
    for (int i = 0; i < dofs.num_free(); ++i) {
        const int full = dofs.full_index(i);
        if (in_footprint[static_cast<std::size_t>(full)]) continue;
        f_index[static_cast<std::size_t>(i)] = static_cast<int>(f_full.size());
        f_of_full[static_cast<std::size_t>(full)] = static_cast<int>(f_full.size());
        f_full.push_back(full);
    }
    const int nF = static_cast<int>(f_full.size());
    std::vector<Eigen::Triplet<double>> ff;
    std::vector<Eigen::Triplet<double>> pf;  // rows: full DOF index
    for (int col = 0; col < H.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(H, col); it; ++it) {
            const int r = static_cast<int>(it.row());
            const int fr = f_index[static_cast<std::size_t>(r)];
            const int fc = f_index[static_cast<std::size_t>(col)];
            if (fr >= 0 && fc >= 0) {
                ff.emplace_back(fr, fc, it.value());
                if (fr != fc) ff.emplace_back(fc, fr, it.value());
            } else if (fr < 0 && fc >= 0) {
                pf.emplace_back(dofs.full_index(r), fc, it.value());
            } else if (fr >= 0 && fc < 0) {
                pf.emplace_back(dofs.full_index(col), fr, it.value());
            }
        }
    Eigen::SparseMatrix<double> H_FF(nF, nF);
    H_FF.setFromTriplets(ff.begin(), ff.end());
    Eigen::SparseMatrix<double> H_PF(n3, nF);
    H_PF.setFromTriplets(pf.begin(), pf.end());

    // Each residual row i is linear in x around the equilibrium: r_i = G_iᵀ x_F + c_iᵀ g_P (the
    // reaction), so ∂r/∂θ = −Gᵀ H_FF⁻¹ D_F + Cᵀ D_P with G = [marker weights; H_FP c] / σ.
    const bool has_force = m.force && prescribed;
    const int rows = 3 * static_cast<int>(m.markers.size()) + (has_force ? 1 : 0);
    MatX G = MatX::Zero(nF, rows);
    for (std::size_t j = 0; j < m.markers.size(); ++j) {
        const Marker& k = m.markers[j];
        for (int a = 0; a < 4; ++a)
            for (int c = 0; c < 3; ++c) {
                const int f = f_of_full[static_cast<std::size_t>(3 * mesh.T(k.tet, a) + c)];
                if (f >= 0) G(f, 3 * static_cast<int>(j) + c) += k.barycentric[static_cast<std::size_t>(a)] / k.sigma;
            }
    }
    VecX c_P = VecX::Zero(n3);  // the probe direction on its footprint's DOFs, over σ_f
    if (has_force) {
        for (int v : footprint) c_P.segment<3>(3 * v) = m.direction / m.force_sigma;
        G.col(rows - 1) = H_PF.transpose() * c_P;
    }
    Eigen::SparseMatrix<double> D_F(nF, p);
    {
        std::vector<Eigen::Triplet<double>> entries;
        for (int col = 0; col < D.outerSize(); ++col)
            for (Eigen::SparseMatrix<double>::InnerIterator it(D, col); it; ++it) {
                const int f = f_of_full[static_cast<std::size_t>(it.row())];
                if (f >= 0) entries.emplace_back(f, col, it.value());
            }
        D_F.setFromTriplets(entries.begin(), entries.end());
    }
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(H_FF);
    if (factor.info() != Eigen::Success)
        throw Error(fmt::format("{}: measurement '{}': the Hessian at equilibrium is singular (is the body held?)",
                                m_set.source.string(), m.name));
    MatX& J = *jacobian;
    if (p <= rows) {
        // Forward sensitivities: ∂x_F/∂θ = −H_FF⁻¹ D_F, one solve per parameter.
        const MatX S = factor.solve(MatX(D_F));
        J = -(G.transpose() * S);
        *back_solves += p;
    } else {
        // Adjoint: Λ = H_FF⁻¹ G, one solve per residual.
        const MatX Lambda = factor.solve(G);
        J = -(Lambda.transpose() * D_F);
        *back_solves += rows;
    }
    if (has_force) J.row(rows - 1) += (D.transpose() * c_P).transpose();
    return result;
}

namespace {

/// The layout of one measurement's result in the buffer an ensemble shares: a status, the
/// solves it counted, the force, the back-solves, the marker positions, the equilibrium
/// positions, then the Jacobian (column-major) when asked for.
struct ResultLayout {
    static constexpr int STATUS = 0;
    static constexpr int SOLVES = 1;
    static constexpr int FORCE = 2;
    static constexpr int BACK_SOLVES = 3;
    static constexpr int MARKERS = 4;
    int markers = 0;    ///< marker count
    int dofs = 0;       ///< 3#V
    int rows = 0;       ///< residual rows
    int jacobian = 0;   ///< rows × parameters, or 0 without the Jacobian
    int x() const { return MARKERS + 3 * markers; }
    int J() const { return x() + dofs; }
    int size() const { return J() + jacobian; }
};

/// What happened to a measurement's solve.
enum TaskStatus : int {
    SOLVED = 0,
    FAILED = 1,         ///< an Error: no equilibrium (the fit takes a shorter step)
    FAILED_OTHER = 2,   ///< another exception: the evaluation cannot go on
    NOT_RUN = 3,        ///< an earlier measurement of this rank failed
};

}  // namespace

ProbeEvaluation ProbeProblem::evaluate(const VecX& theta, bool with_jacobian, const std::vector<int>& which)
{
    if (theta.size() != num_parameters()) fail("evaluate: {} parameters given, the problem has {}", theta.size(), num_parameters());
    const scene::Scene s = scene_with(theta);
    m_theta = theta;
    ProbeEvaluation out;
    out.measurements = which;
    if (out.measurements.empty())
        for (int i = 0; i < static_cast<int>(m_set.measurements.size()); ++i) out.measurements.push_back(i);
    const int p = num_parameters();
    const int dofs = 3 * static_cast<int>(mesh().X.rows());
    const int num_tasks = static_cast<int>(out.measurements.size());
    std::vector<ResultLayout> layouts(static_cast<std::size_t>(num_tasks));
    std::vector<int> sizes(static_cast<std::size_t>(num_tasks));
    int rows = 0;
    for (int t = 0; t < num_tasks; ++t) {
        const Measurement& m = m_set.measurements[static_cast<std::size_t>(out.measurements[static_cast<std::size_t>(t)])];
        ResultLayout& layout = layouts[static_cast<std::size_t>(t)];
        layout.markers = static_cast<int>(m.markers.size());
        layout.dofs = dofs;
        layout.rows = 3 * layout.markers + ((m.force && m.displacement) ? 1 : 0);
        layout.jacobian = with_jacobian ? layout.rows * p : 0;
        sizes[static_cast<std::size_t>(t)] = layout.size();
        rows += layout.rows;
    }

    // Each rank solves the measurements it takes (in increasing order, whichever rank takes
    // which) and, after its first failure, marks the rest it takes as not run, as the serial
    // loop stops there. A rank's not-run measurements thus follow its failed one, so the first
    // unsolved one in measurement order is a failure, the serial loop's. The solves are
    // counted, and warm starts recorded, once the results are shared, on every rank in
    // measurement order.
    const Ensemble serial;
    const Ensemble& ensemble = m_ensemble != nullptr ? *m_ensemble : serial;
    std::exception_ptr local_failure;
    std::string local_message;
    const TaskResults shared = run_tasks(ensemble, sizes, [&](int t, std::span<double> buffer) {
        const ResultLayout& layout = layouts[static_cast<std::size_t>(t)];
        if (local_failure) {
            buffer[ResultLayout::STATUS] = NOT_RUN;
            return;
        }
        const int solves_before = m_simulations;
        MatX J;
        int back_solves = 0;
        try {
            const ProbeResult result = solve(out.measurements[static_cast<std::size_t>(t)], s, with_jacobian, &J, &back_solves);
            buffer[ResultLayout::STATUS] = SOLVED;
            buffer[ResultLayout::FORCE] = result.force;
            buffer[ResultLayout::BACK_SOLVES] = back_solves;
            for (int j = 0; j < layout.markers; ++j)
                for (int c = 0; c < 3; ++c)
                    buffer[static_cast<std::size_t>(ResultLayout::MARKERS + 3 * j + c)] =
                        result.marker_positions[static_cast<std::size_t>(j)][c];
            std::copy(result.x.data(), result.x.data() + layout.dofs, buffer.begin() + layout.x());
            if (with_jacobian) std::copy(J.data(), J.data() + layout.jacobian, buffer.begin() + layout.J());
        } catch (const Error& e) {
            buffer[ResultLayout::STATUS] = FAILED;
            local_failure = std::current_exception();
            local_message = e.what();
        } catch (const std::exception& e) {
            buffer[ResultLayout::STATUS] = FAILED_OTHER;
            local_failure = std::current_exception();
            local_message = e.what();
        }
        buffer[ResultLayout::SOLVES] = m_simulations - solves_before;
        m_simulations = solves_before;
    });

    out.residuals = VecX::Zero(rows);
    if (with_jacobian) out.jacobian = MatX::Zero(rows, p);
    int row = 0;
    for (int t = 0; t < num_tasks; ++t) {
        const ResultLayout& layout = layouts[static_cast<std::size_t>(t)];
        const double* buffer = shared.buffers.data() + task_offset(sizes, t);
        const int i = out.measurements[static_cast<std::size_t>(t)];
        m_simulations += static_cast<int>(buffer[ResultLayout::SOLVES]);
        const int status = static_cast<int>(buffer[ResultLayout::STATUS]);
        if (status != SOLVED) {
            // The first failure in measurement order is the serial loop's: its rank throws the
            // exception itself, the others its message.
            const int ran_on = shared.ranks[static_cast<std::size_t>(t)];
            const std::string message = ensemble.broadcast(local_message, ran_on);
            if (ran_on == ensemble.rank()) std::rethrow_exception(local_failure);
            if (status == FAILED) throw Error(message);
            throw std::runtime_error(message);
        }
        const Measurement& m = m_set.measurements[static_cast<std::size_t>(i)];
        ProbeResult result;
        result.force = buffer[ResultLayout::FORCE];
        out.back_solves += static_cast<int>(buffer[ResultLayout::BACK_SOLVES]);
        for (int j = 0; j < layout.markers; ++j)
            result.marker_positions.emplace_back(buffer[ResultLayout::MARKERS + 3 * j], buffer[ResultLayout::MARKERS + 3 * j + 1],
                                                 buffer[ResultLayout::MARKERS + 3 * j + 2]);
        result.x = Eigen::Map<const VecX>(buffer + layout.x(), layout.dofs);
        result.footprint = m_impl->footprints[static_cast<std::size_t>(i)];
        m_warm[static_cast<std::size_t>(i)] = result.x;
        const int begin = row;
        for (std::size_t j = 0; j < m.markers.size(); ++j) {
            const Marker& k = m.markers[j];
            out.residuals.segment<3>(row) = (result.marker_positions[j] - k.measured) / k.sigma;
            row += 3;
        }
        if (m.force && m.displacement) {
            out.residuals[row] = (result.force - *m.force) / m.force_sigma;
            ++row;
        }
        if (with_jacobian) out.jacobian.middleRows(begin, row - begin) = Eigen::Map<const MatX>(buffer + layout.J(), layout.rows, p);
        out.results.push_back(std::move(result));
    }
    return out;
}

ProbeResult ProbeProblem::simulate_scene_materials(int index)
{
    ProbeResult result = solve(index, m_impl->base, false, nullptr, nullptr);
    m_warm[static_cast<std::size_t>(index)] = result.x;
    return result;
}

}  // namespace sinew::fitting
