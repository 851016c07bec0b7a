#include <sinew/simulation/model.hpp>

#include <cmath>
#include <numbers>
#include <optional>

#include <Eigen/Geometry>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/contact/obstacle.hpp>
#include <sinew/energies/vertex_term.hpp>
#include <sinew/fem/element_kinematics.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/read_surface.hpp>
#include <sinew/simulation/selection.hpp>
#include <sinew/time_integration/rayleigh_damping.hpp>

namespace sinew::simulation {
namespace {

mesh::ReadOptions read_options(const scene::MeshSource& source)
{
    mesh::ReadOptions options;
    options.corner_tets = source.corner_tets;
    options.region_array = source.region_array;
    const scene::MeshSource::Tetrahedralize& t = source.tetrahedralize;
    options.tetrahedralize.max_radius_edge_ratio = t.max_radius_edge_ratio;
    options.tetrahedralize.min_dihedral_degrees = t.min_dihedral_degrees;
    options.tetrahedralize.max_volume = t.max_volume;
    options.tetrahedralize.preserve_surface = t.preserve_surface;
    options.surface.weld_tolerance = t.weld_tolerance;
    options.cache_directory = t.cache_directory;
    return options;
}

mesh::TetMesh load_mesh(const scene::MeshSource& source)
{
    mesh::TetMesh mesh = source.file ? mesh::read_mesh(*source.file, read_options(source))
                                     : mesh::box_mesh(source.box->min_corner, source.box->max_corner,
                                                      source.box->cells);
    const Mat3 R = Eigen::AngleAxisd(source.rotation_degrees * std::numbers::pi / 180, source.rotation_axis)
                       .toRotationMatrix();
    mesh.X = (source.scale * mesh.X * R.transpose()).rowwise() + source.translate.transpose();
    return mesh;
}

Eigen::Quaterniond rotation_of(const scene::Keyframe& k)
{
    return Eigen::Quaterniond(Eigen::AngleAxisd(k.rotation_degrees * std::numbers::pi / 180, k.rotation_axis));
}

/// Which DOFs are fixed: the scene's fixed and prescribed vertices' (the latter already
/// selected into `prescribed`), and those of vertices used by no tet (they carry no mass and no
/// stiffness; some real meshes have them).
std::vector<bool> fixed_dofs(const scene::Scene& scene, const mesh::TetMesh& mesh,
                             const std::vector<PrescribedGroup>& prescribed)
{
    const int nv = mesh.num_vertices();
    std::vector<bool> fixed(3 * static_cast<std::size_t>(nv), false);
    std::vector<bool> used(static_cast<std::size_t>(nv), false);
    for (Eigen::Index i = 0; i < mesh.T.size(); ++i) used[static_cast<std::size_t>(mesh.T.data()[i])] = true;
    for (int v = 0; v < nv; ++v)
        if (!used[static_cast<std::size_t>(v)]) fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = true;
    for (const scene::FixedCondition& condition : scene.fixed)
        for (int v : select_vertices(condition.vertices, mesh))
            for (int k = 0; k < 3; ++k) fixed[3 * v + k] = fixed[3 * v + k] || condition.axes[k];
    for (const PrescribedGroup& group : prescribed)
        for (int v : group.vertices)
            for (int k = 0; k < 3; ++k) fixed[3 * v + k] = fixed[3 * v + k] || group.axes[k];
    return fixed;
}

/// Each tet's place among `elements` (−1 for the tets not in it). Throws Error for an index
/// out of range or given twice.
std::vector<int> places_among(const std::vector<int>& elements, int num_tets)
{
    std::vector<int> place(static_cast<std::size_t>(num_tets), -1);
    for (std::size_t k = 0; k < elements.size(); ++k) {
        const int e = elements[k];
        if (e < 0 || e >= num_tets) fail("Model: kept element {} is not one of the {} tets", e, num_tets);
        if (place[static_cast<std::size_t>(e)] >= 0) fail("Model: kept element {} is chosen twice", e);
        place[static_cast<std::size_t>(e)] = static_cast<int>(k);
    }
    return place;
}

}  // namespace

RigidMotion keyframe_motion(const std::vector<scene::Keyframe>& keys, double t)
{
    RigidMotion motion;
    if (keys.empty()) return motion;
    static const scene::Keyframe rest{};
    // The segment [k0, k1] containing t; before the first keyframe, from the rest pose at 0.
    const scene::Keyframe* k0 = &rest;
    const scene::Keyframe* k1 = &keys.front();
    if (t >= keys.back().time) {
        k0 = k1 = &keys.back();
    } else if (t >= keys.front().time) {
        std::size_t i = 0;
        while (keys[i + 1].time <= t) ++i;
        k0 = &keys[i];
        k1 = &keys[i + 1];
    } else if (keys.front().time <= 0) {
        k0 = k1 = &keys.front();
    }
    const double span = k1->time - k0->time;
    const double s = span > 0 ? std::clamp((t - k0->time) / span, 0.0, 1.0) : 1.0;
    motion.u = (1 - s) * k0->translation + s * k1->translation;
    if (k0 == &rest || k0->rotation_axis.isApprox(k1->rotation_axis)) {
        const Vec3 axis = (k0 == &rest) ? k1->rotation_axis : k0->rotation_axis;
        const double degrees = (1 - s) * k0->rotation_degrees + s * k1->rotation_degrees;
        motion.R = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis).toRotationMatrix();
    } else {
        motion.R = rotation_of(*k0).slerp(s, rotation_of(*k1)).toRotationMatrix();
    }
    return motion;
}

Vec3 prescribed_position(const PrescribedGroup& group, const Vec3& X, double t)
{
    return keyframe_motion(group.keyframes, t).apply(X, group.center);
}

contact::Pose ObstacleMotion::pose(double t) const
{
    const RigidMotion m = keyframe_motion(keyframes, t);
    return {m.R, center - m.R * center + m.u};
}

Model::Model(const scene::Scene& scene, const AcrossProcesses& processes)
    : m_mesh(load_shared<mesh::TetMesh>(processes.share_mesh, [&] { return load_mesh(scene.mesh); }))
{
    const int nv = m_mesh.num_vertices();
    const int nt = m_mesh.num_tets();
    m_num_tets = nt;
    m_boundary = mesh::boundary_faces(m_mesh.T);
    m_rest = flatten(m_mesh.X);
    // Every tet's volume (the mass needs them all), which checks every tet. A model that keeps
    // every element computes its rest shapes here, whose volumes these are; one that keeps some
    // computes its own elements' below, and the volumes alone here.
    VecX volumes;
    std::optional<fem::RestShape> whole_rest;
    try {
        if (processes.choose_elements) {
            volumes = fem::rest_volumes(m_mesh.X, m_mesh.T);
        } else {
            whole_rest = fem::rest_shape(m_mesh.X, m_mesh.T);
            volumes = whole_rest->volume;
        }
    } catch (const Error& e) {
        // The file was validated on load, so this comes from the scene's transform.
        throw SceneError(scene.mesh.scale != 1 ? "/mesh/scale" : "/mesh",
                         fmt::format("the transformed mesh is degenerate: {}", e.what()));
    }

    for (const scene::PrescribedMotion& motion : scene.prescribed)
        m_prescribed.push_back({select_vertices(motion.vertices, m_mesh), motion.center, motion.keyframes, motion.axes});
    fem::DofMap dofs(fixed_dofs(scene, m_mesh, m_prescribed));

    // The elements whose elastic energy this process holds: all, or the chosen ones; kept_as[e]
    // is tet e's place among them (−1 for one left to other processes).
    std::vector<int> kept_as(static_cast<std::size_t>(nt), -1);
    Tets kept_tets;
    if (processes.choose_elements) {
        KeptElements kept = processes.choose_elements(m_mesh, dofs);
        if (!kept.sum) fail("Model: a model keeping some elements needs the sum over the processes");
        kept_as = places_among(kept.elements, nt);
        m_elastic_elements = std::move(kept.elements);
        m_sum_over_processes = std::move(kept.sum);
        m_min_over_processes = std::move(kept.min);
        m_total_over_processes = std::move(kept.total);
        m_sum_on_own_vertices = std::move(kept.sum_on_own_vertices);
        m_owned_vertices = std::move(kept.owned_vertices);
        m_elastic_is_whole = false;
        kept_tets.resize(static_cast<Eigen::Index>(m_elastic_elements.size()), 4);
        for (std::size_t k = 0; k < m_elastic_elements.size(); ++k)
            kept_tets.row(static_cast<Eigen::Index>(k)) = m_mesh.T.row(m_elastic_elements[k]);
    } else {
        for (int e = 0; e < nt; ++e) kept_as[static_cast<std::size_t>(e)] = e;
    }
    const int num_kept = m_elastic_is_whole ? nt : static_cast<int>(kept_tets.rows());
    std::vector<bool> keep;  // which elements' parameter rows to store (none: all)
    if (!m_elastic_is_whole) {
        keep.resize(static_cast<std::size_t>(nt));
        for (int e = 0; e < nt; ++e) keep[static_cast<std::size_t>(e)] = kept_as[static_cast<std::size_t>(e)] >= 0;
    }
    fem::RestShape rest = m_elastic_is_whole ? std::move(*whole_rest)
                                             : fem::rest_shape(m_mesh.X, m_mesh.T, m_elastic_elements);

    // Materials: later assignments override earlier ones.
    VecXi material_of_tet = VecXi::Constant(nt, -1);
    for (std::size_t a = 0; a < scene.materials.size(); ++a)
        for (int e : select_elements(scene.materials[a].elements, m_mesh)) material_of_tet[e] = static_cast<int>(a);
    for (int e = 0; e < nt; ++e)
        if (material_of_tet[e] < 0)
            throw SceneError("/materials", fmt::format("tet {} is selected by no material (give the first "
                                                       "material no \"select\" to cover everything)", e));

    // Every tet's density (for the mass); the kept elements' parameter rows and output arrays.
    std::vector<energies::MaterialBlock> blocks;
    VecX density_of_tet(nt);
    double stiffness_scale = 0;
    // Per-element fields of the parameters for output (NaN on elements whose model lacks one).
    VecX shear_modulus = VecX::Constant(num_kept, std::nan(""));
    VecX bulk_modulus = VecX::Constant(num_kept, std::nan(""));
    const auto parameter_field = [&](const std::string& name) -> std::size_t {
        for (std::size_t f = 0; f < m_parameter_fields.size(); ++f)
            if (m_parameter_fields[f].name == name) return f;
        m_parameter_fields.push_back({name, VecX::Constant(num_kept, std::nan(""))});
        return m_parameter_fields.size() - 1;
    };
    for (std::size_t a = 0; a < scene.materials.size(); ++a) {
        const scene::MaterialAssignment& assignment = scene.materials[a];
        std::vector<int> elements;
        for (int e = 0; e < nt; ++e)
            if (material_of_tet[e] == static_cast<int>(a)) elements.push_back(e);
        if (elements.empty()) {
            warn("{}: material {} is overridden everywhere by later materials", assignment.json_path, a);
            continue;
        }
        energies::MaterialBlock block;
        block.material = materials::make_material(assignment.model);
        const std::optional<ParameterFile> file =
            assignment.parameter_file ? std::optional(load_shared<ParameterFile>(processes.share_parameter_file, [&] {
                return read_parameter_file(*assignment.parameter_file, nt);
            }))
                                      : std::nullopt;
        BlockParameters parameters = block_parameters(assignment, *block.material, m_mesh, elements,
                                                      file ? &*file : nullptr, m_elastic_is_whole ? nullptr : &keep);
        stiffness_scale = std::max(stiffness_scale, parameters.max_p_wave_modulus);
        // Every process names the same fields, whether it keeps elements of this entry or not.
        const auto names = block.material->parameter_names();
        std::vector<std::size_t> fields;
        for (std::string_view name : names) fields.push_back(parameter_field("parameter_" + std::string(name)));
        Eigen::Index row = 0;
        for (std::size_t i = 0; i < elements.size(); ++i) {
            const int e = elements[i];
            density_of_tet[e] = parameters.density[static_cast<Eigen::Index>(i)];
            const int k = kept_as[static_cast<std::size_t>(e)];
            if (k < 0) continue;
            const materials::SmallStrainModuli moduli = block.material->small_strain_moduli(parameters.rows.row(row).data());
            shear_modulus[k] = moduli.shear;
            bulk_modulus[k] = moduli.bulk;
            for (std::size_t j = 0; j < names.size(); ++j)
                m_parameter_fields[fields[j]].values[k] = parameters.rows(row, static_cast<Eigen::Index>(j));
            block.elements.push_back(k);
            ++row;
        }
        if (block.elements.empty()) continue;  // none of this entry's elements is kept here
        block.parameters = std::move(parameters.rows);
        blocks.push_back(std::move(block));
    }
    m_parameter_fields.push_back({"shear_modulus", std::move(shear_modulus)});
    m_parameter_fields.push_back({"bulk_modulus", std::move(bulk_modulus)});

    // A process that keeps some elements evaluates its mass's parts alone (the processes' parts
    // sum to the whole): a consistent mass's whole matrix would be O(#V) on every process.
    m_mass = std::make_unique<fem::Mass>(m_mesh.T, nv, volumes, density_of_tet, scene.time.mass, m_elastic_is_whole);
    const double total_volume = volumes.sum();
    // The per-element output arrays: the kept elements', in their order.
    m_material_of_element.resize(num_kept);
    m_density.resize(num_kept);
    for (int e = 0; e < nt; ++e)
        if (const int k = kept_as[static_cast<std::size_t>(e)]; k >= 0) {
            m_material_of_element[k] = material_of_tet[e];
            m_density[k] = density_of_tet[e];
        }

    // Without the whole body's Hessian (a distributed run) the pattern is a share of nothing:
    // it holds the DOF map and no entries (not even the vertices' diagonal blocks, which every
    // rank would hold for the whole body), and stepping this model's own system fails, naming
    // the pattern.
    m_pattern = scene.whole_body_hessian
                    ? std::make_unique<fem::HessianPattern>(m_mesh.T, nv, std::move(dofs))
                    : std::make_unique<fem::HessianPattern>(Tets(), nv, std::move(dofs),
                                                            fem::HessianShare{{}, std::vector<char>(nv, 0)});

    m_elastic = &m_potential.add(std::make_unique<energies::ElasticEnergy>(
        m_mesh.X, m_elastic_is_whole ? m_mesh.T : kept_tets, std::move(rest), std::move(blocks)));
    if (scene.damping.mass > 0 || scene.damping.stiffness > 0) {
        m_damping = std::make_unique<time_integration::RayleighDamping>(
            scene.damping.mass, scene.damping.stiffness, *m_mass, *m_elastic, m_elastic->tets(), nv, *m_pattern);
    }
    if (scene.gravity.norm() > 0)
        m_gravity = &m_potential.add(std::make_unique<energies::Gravity>(m_mass->vertex_masses(), scene.gravity));
    m_forces = &m_potential.add(std::make_unique<energies::NodalForces>(nv));
    for (const scene::NodalForce& force : scene.forces) {
        const std::vector<int> vertices = select_vertices(force.vertices, m_mesh);
        for (int v : vertices) m_forces->add_force(v, force.force / double(vertices.size()));
    }
    m_handles = &m_potential.add(std::make_unique<energies::SpringHandles>(nv));
    for (const scene::Spring& spring : scene.springs)
        for (int v : select_vertices(spring.vertices, m_mesh)) {
            const Vec3 offset = spring.relative ? Vec3(m_mesh.X.row(v).transpose()) : Vec3::Zero();
            const int id = m_handles->attach(v, offset + spring.target, spring.stiffness);
            if (!spring.keyframes.empty() || spring.release_time >= 0)
                m_scripted_springs.push_back({id, v, offset, spring.keyframes, spring.release_time, spring.stiffness});
        }

    if (!scene.contact.obstacles.empty()) build_contact(scene, processes);

    m_system.potential = &m_potential;
    m_system.damping = m_damping.get();
    m_system.mass = m_mass.get();
    m_system.pattern = m_pattern.get();
    m_system.rest_positions = &m_rest;
    m_system.length_scale = (m_mesh.X.colwise().maxCoeff() - m_mesh.X.colwise().minCoeff()).norm();
    m_system.stiffness_scale = stiffness_scale;
    m_system.density_scale = m_mass->total() / total_volume;
    m_system.projection = scene.projection;
    m_system.project_on_demand = scene.project_on_demand;
    m_system.prescribe = [this](double t, VecX& q) { prescribe(t, q); };
    m_system.make_feasible_start = [this](VecX& q) { make_feasible_start(q); };
    m_system.place_obstacles = [this](double t) { place_obstacles(t); };
    m_system.set_load_scale = [this](double scale) {
        if (m_gravity) m_gravity->set_scale(scale);
        m_forces->set_scale(scale);
    };
}

void Model::build_contact(const scene::Scene& scene, const AcrossProcesses& processes)
{
    const double L = (m_mesh.X.colwise().maxCoeff() - m_mesh.X.colwise().minCoeff()).norm();
    const double dhat = scene.contact.dhat * L;
    const VecXi surface = mesh::boundary_vertices(m_mesh.T);
    std::vector<int> vertices(surface.data(), surface.data() + surface.size());
    // The feasible start moves the surface vertices this process holds: every one, or those
    // of its kept elements, which are all its step's objective reads.
    if (m_elastic_is_whole) {
        m_feasible_start_vertices = vertices;
    } else {
        std::vector<bool> held(static_cast<std::size_t>(m_mesh.num_vertices()), false);
        for (int e : m_elastic_elements)
            for (int a = 0; a < 4; ++a) held[static_cast<std::size_t>(m_mesh.T(e, a))] = true;
        for (int v : vertices)
            if (held[static_cast<std::size_t>(v)]) m_feasible_start_vertices.push_back(v);
    }

    // κ_min: a surface vertex's share of the body's weight (or of a stress that strains the
    // body visibly, without gravity) held at one d̂: the barrier is never too soft to stop the
    // body within its activation distance. κ_max caps the doubling at 10⁶ κ_min.
    double surface_mass = 0;
    for (int v : vertices) surface_mass += m_mass->vertex_masses()[v];
    const double mean_mass = surface_mass / std::max<std::size_t>(1, vertices.size());
    const double acceleration =
        std::max(scene.gravity.norm(), 1e-3 * m_system.stiffness_scale / (m_system.density_scale * L));
    m_kappa_min = mean_mass * acceleration / dhat;
    m_kappa_max = 1e6 * m_kappa_min;
    m_adaptive_stiffness = scene.contact.barrier_stiffness <= 0;
    const double kappa = m_adaptive_stiffness ? m_kappa_min : scene.contact.barrier_stiffness;

    auto contact_term = std::make_unique<contact::ContactPotential>(std::move(vertices), dhat, kappa);
    for (const scene::ObstacleSpec& spec : scene.contact.obstacles) {
        std::unique_ptr<contact::Obstacle> obstacle;
        switch (spec.kind) {
        case scene::ObstacleSpec::Kind::PLANE: obstacle = contact::make_half_space(spec.a, spec.b); break;
        case scene::ObstacleSpec::Kind::SPHERE: obstacle = contact::make_sphere(spec.a, spec.radius); break;
        case scene::ObstacleSpec::Kind::BOX: obstacle = contact::make_box(spec.a, spec.b); break;
        case scene::ObstacleSpec::Kind::MESH: {
            // A surface file is the obstacle's surface as it is (open surfaces too); a tet
            // mesh file gives its boundary.
            if (mesh::is_surface_file(spec.file)) {
                const mesh::SurfaceMesh obstacle_surface = load_shared<mesh::SurfaceMesh>(
                    processes.share_surface, [&] { return mesh::read_surface(spec.file); });
                obstacle = contact::make_triangle_mesh(obstacle_surface.V * spec.scale, obstacle_surface.F);
            } else {
                const mesh::TetMesh solid =
                    load_shared<mesh::TetMesh>(processes.share_mesh, [&] { return mesh::read_mesh(spec.file); });
                obstacle = contact::make_triangle_mesh(solid.X * spec.scale, mesh::boundary_faces(solid.T));
            }
            break;
        }
        }
        contact_term->add_obstacle(std::move(obstacle), spec.friction);
        m_obstacle_motion.push_back({spec.center, spec.keyframes});
    }
    for (std::size_t o = 0; o < m_obstacle_motion.size(); ++o)
        contact_term->obstacles()[o].obstacle->set_pose(m_obstacle_motion[o].pose(0.0));
    const double min_distance = contact_term->min_distance(m_rest);
    if (!(min_distance > 0))
        throw SceneError("/contact/obstacles", fmt::format("the body starts touching or inside an obstacle "
                                                           "(minimum distance {:.3g} m)", min_distance));
    m_contact = &m_potential.add(std::move(contact_term));
    m_friction = &m_potential.add(std::make_unique<contact::FrictionPotential>(scene.contact.epsilon_v));
}

void Model::begin_step(const time_integration::State& state, double h)
{
    const double t_end = state.t + h;
    for (ScriptedSpring& spring : m_scripted_springs) {
        if (spring.handle < 0) continue;
        if (spring.release_time >= 0 && t_end >= spring.release_time) {
            m_handles->release(spring.handle);
            spring.handle = -1;
            continue;
        }
        if (spring.keyframes.empty()) continue;
        const auto& keys = spring.keyframes;
        Vec3 target = keys.back().target;
        if (t_end <= keys.front().time) {
            target = keys.front().target;
        } else {
            for (std::size_t k = 0; k + 1 < keys.size(); ++k)
                if (t_end < keys[k + 1].time) {
                    const double s = (t_end - keys[k].time) / (keys[k + 1].time - keys[k].time);
                    target = (1 - s) * keys[k].target + s * keys[k + 1].target;
                    break;
                }
        }
        m_handles->move(spring.handle, spring.offset + target);
    }
    if (!m_contact) return;
    m_step_begin = state.t;
    m_step_end = t_end;

    // Friction pairs and their obstacle motion are lagged at the start of the step: the pairs
    // of the contact term's vertices (a process's own, whose friction it evaluates), while
    // the stiffness follows the whole body's pairs and gap.
    place_obstacles(state.t);
    const std::vector<contact::ContactPotential::Pair> pairs = m_contact->active_pairs(state.q);
    const ContactMeasures whole = combine(m_contact->min_distance(state.q), pairs.size());
    const double min_distance = whole.min_distance;
    const bool in_contact = whole.active_pairs > 0;

    if (m_adaptive_stiffness) {
        double kappa = m_contact->stiffness();
        if (in_contact && !m_had_contact) {
            kappa = balanced_stiffness(state.q, kappa);
        } else if (min_distance < 1e-2 * m_contact->dhat() && min_distance < m_previous_min_distance) {
            // Vertices keep closing in on an obstacle: stiffen (IPC §4.3's doubling rule).
            kappa *= 2;
        }
        m_contact->set_stiffness(std::clamp(kappa, m_kappa_min, m_kappa_max));
    }
    m_had_contact = m_had_contact || in_contact;
    m_previous_min_distance = min_distance;

    std::vector<Vec3> motion(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const ObstacleMotion& om = m_obstacle_motion[pairs[k].obstacle];
        const contact::Pose now = om.pose(state.t), next = om.pose(t_end);
        const Vec3 local = now.R.transpose() * (pairs[k].proximity.closest - now.t);
        motion[k] = next.R * local + next.t - pairs[k].proximity.closest;
    }
    m_friction->lag(*m_contact, pairs, motion, state.q, h);
    place_obstacles(t_end);
}

std::optional<Model::ContactState> Model::contact_state() const
{
    if (!m_contact) return std::nullopt;
    return ContactState{m_contact->stiffness(), m_had_contact, m_previous_min_distance, m_contact->min_distance_seen(),
                        m_contact->infeasible_evaluations()};
}

double Model::balanced_stiffness(const VecX& q, double kappa) const
{
    VecX g_other = VecX::Zero(q.size()), g_barrier = VecX::Zero(q.size());
    for (const auto& term : m_potential.terms())
        if (term.get() != m_contact && term.get() != m_friction) term->add_gradient(q, 1.0, g_other);
    m_contact->add_gradient(q, 1.0 / kappa, g_barrier);
    double barrier_dot_other = 0, barrier_squared = 0;
    if (m_contact->keeps_all_terms() && terms_are_whole()) {
        const VecX a = dofs().restrict_to_free(g_barrier), b = dofs().restrict_to_free(g_other);
        barrier_dot_other = a.dot(b);
        barrier_squared = a.squaredNorm();
    } else {
        // Each process holds its parts of both forces: summed on the vertices' owners, each
        // owner counts its vertices' free DOFs, and the processes add their dot products
        // (every process then chooses the same κ).
        if (m_contact->keeps_all_terms() || terms_are_whole() || !m_sum_on_own_vertices || !m_total_over_processes)
            fail("Model: a contact term that keeps some vertices needs a model whose terms are all a process's part, "
                 "built across processes");
        VecX other = VecX::Zero(q.size()), barrier = VecX::Zero(q.size());
        m_sum_on_own_vertices(g_other, other);
        m_sum_on_own_vertices(g_barrier, barrier);
        const fem::DofMap& map = dofs();
        for (int v : m_owned_vertices)
            for (int i = 3 * v; i < 3 * v + 3; ++i)
                if (!map.is_fixed(i)) {
                    barrier_dot_other += barrier[i] * other[i];
                    barrier_squared += barrier[i] * barrier[i];
                }
        barrier_dot_other = m_total_over_processes(barrier_dot_other);
        barrier_squared = m_total_over_processes(barrier_squared);
    }
    return barrier_squared > 0 ? std::max(kappa, -barrier_dot_other / barrier_squared) : kappa;
}

Model::ContactMeasures Model::contact_measures(const VecX& q) const
{
    if (!m_contact) fail("Model: contact measures of a model without contact terms");
    return combine(m_contact->min_distance(q), m_contact->active_pairs(q).size());
}

Model::ContactMeasures Model::combine(double min_distance, std::size_t active_pairs) const
{
    const auto pairs = static_cast<double>(active_pairs);
    if (m_contact->keeps_all_terms()) return {min_distance, static_cast<long>(active_pairs)};
    if (!m_min_over_processes || !m_total_over_processes)
        fail("Model: a contact term that keeps some vertices needs a model built across processes");
    return {m_min_over_processes(min_distance), std::lround(m_total_over_processes(pairs))};
}

void Model::restore_contact_state(const ContactState& state)
{
    if (!m_contact) fail("Model: a contact state for a model without contact terms");
    m_contact->set_stiffness(state.barrier_stiffness);
    m_had_contact = state.had_contact;
    m_previous_min_distance = state.previous_min_distance;
    m_contact->adopt_records(state.min_distance_seen, state.infeasible_evaluations);
}

void Model::place_obstacles(double t)
{
    if (!m_contact) return;
    auto& obstacles = m_contact->obstacles();
    for (std::size_t o = 0; o < obstacles.size(); ++o) obstacles[o].obstacle->set_pose(m_obstacle_motion[o].pose(t));
}

void Model::make_feasible_start(VecX& q)
{
    if (!m_contact) return;
    auto& obstacles = m_contact->obstacles();
    const double infinity = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
        if (m_obstacle_motion[o].keyframes.empty()) continue;
        contact::Obstacle& obstacle = *obstacles[o].obstacle;
        const contact::Pose from = m_obstacle_motion[o].pose(m_step_begin);
        const contact::Pose to = m_obstacle_motion[o].pose(m_step_end);
        // Where the model keeps some elements, the surface vertices of those (each process
        // moves its own and its ghosts alike, a vertex's ride a function of its position
        // alone): the solve reads no other, and the process holds no other.
        for (int v : m_feasible_start_vertices) {
            const Vec3 p = q.segment<3>(3 * v);
            contact::Proximity at_start, at_end;
            obstacle.set_pose(from);
            if (!obstacle.proximity(p, infinity, at_start) || !(at_start.distance > 0)) continue;
            obstacle.set_pose(to);
            obstacle.proximity(p, infinity, at_end);
            if (at_end.distance < at_start.distance && at_end.distance < m_contact->dhat())
                q.segment<3>(3 * v) = to.R * (from.R.transpose() * (p - from.t)) + to.t;
        }
        obstacle.set_pose(to);  // where the step's solve needs it
    }
}

void Model::keep_mesh_elements_of_elastic()
{
    if (m_elastic_is_whole) fail("Model: the whole mesh's elements are the elastic energy's; none to drop");
    if (!m_mesh_is_whole) return;
    const auto n = static_cast<Eigen::Index>(m_elastic_elements.size());
    Tets T(n, 4);
    VecXi region(n);
    for (Eigen::Index k = 0; k < n; ++k) {
        const int e = m_elastic_elements[static_cast<std::size_t>(k)];
        T.row(k) = m_mesh.T.row(e);
        region[k] = m_mesh.region.size() == m_num_tets ? m_mesh.region[e] : 0;
    }
    for (auto& [name, values] : m_mesh.cell_data) {
        VecX kept(n);
        for (Eigen::Index k = 0; k < n; ++k) kept[k] = values[m_elastic_elements[static_cast<std::size_t>(k)]];
        values = std::move(kept);
    }
    m_mesh.T = std::move(T);
    m_mesh.region = std::move(region);
    m_mesh_is_whole = false;
}

bool Model::terms_are_whole() const
{
    // A process's part of a body spread over processes: its elements and the vertices it owns.
    // A mixture would sum some terms once per process.
    std::size_t vertex_terms = 0, whole_vertex_terms = 0;
    for (const auto& term : m_potential.terms())
        if (const auto* vertex_term = dynamic_cast<const energies::VertexTerm*>(term.get())) {
            ++vertex_terms;
            if (vertex_term->counted_vertices() == nullptr) ++whole_vertex_terms;
        }
    if (m_elastic_is_whole && whole_vertex_terms == vertex_terms) return true;
    if (!m_elastic_is_whole && whole_vertex_terms == 0) return false;
    fail("Model: the elastic energy is {} and {} of its {} vertex terms count every vertex: the terms must all be "
         "whole or all a process's part",
         m_elastic_is_whole ? "whole" : "a process's part", whole_vertex_terms, vertex_terms);
}

VecX Model::whole_elastic_gradient(const VecX& q) const
{
    VecX gradient = VecX::Zero(q.size());
    if (m_elastic_is_whole) {
        m_elastic->add_gradient(q, 1.0, gradient);
    } else {
        VecX own = VecX::Zero(q.size());
        m_elastic->add_gradient(q, 1.0, own);
        m_sum_over_processes(own, gradient);
    }
    return gradient;
}

VecX Model::elastic_gradient_on_kept_vertices(const VecX& q) const
{
    if (m_elastic_is_whole) return whole_elastic_gradient(q);
    if (!m_sum_on_own_vertices)
        fail("Model: the elastic forces on the kept elements' vertices need the processes' sum on their own vertices");
    VecX own = VecX::Zero(q.size()), gradient = VecX::Zero(q.size());
    m_elastic->add_gradient(q, 1.0, own);
    m_sum_on_own_vertices(own, gradient);
    return gradient;
}

void Model::prescribe(double t, VecX& q) const
{
    const fem::DofMap& dofs = m_pattern->dofs();
    for (int i = 0; i < dofs.num_full(); ++i)
        if (dofs.is_fixed(i)) q[i] = m_rest[i];
    for (const PrescribedGroup& group : m_prescribed)
        for (int v : group.vertices) {
            const Vec3 position = prescribed_position(group, m_mesh.X.row(v).transpose(), t);
            for (int k = 0; k < 3; ++k)
                if (group.axes[k]) q[3 * v + k] = position[k];
        }
}

}  // namespace sinew::simulation
