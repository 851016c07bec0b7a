#include <sinew/simulation/model.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/fem/element_kinematics.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/simulation/selection.hpp>

namespace sinew::simulation {
namespace {

mesh::TetMesh load_mesh(const scene::MeshSource& source)
{
    mesh::TetMesh mesh = source.file ? mesh::read_mesh(*source.file)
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

}  // namespace

Vec3 prescribed_position(const PrescribedGroup& group, const Vec3& X, double t)
{
    static const scene::Keyframe rest{};
    const auto& keys = group.keyframes;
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
    const Vec3 u = (1 - s) * k0->translation + s * k1->translation;
    Mat3 R;
    if (k0 == &rest || k0->rotation_axis.isApprox(k1->rotation_axis)) {
        const Vec3 axis = (k0 == &rest) ? k1->rotation_axis : k0->rotation_axis;
        const double degrees = (1 - s) * k0->rotation_degrees + s * k1->rotation_degrees;
        R = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis).toRotationMatrix();
    } else {
        R = rotation_of(*k0).slerp(s, rotation_of(*k1)).toRotationMatrix();
    }
    return group.center + R * (X - group.center) + u;
}

Model::Model(const scene::Scene& scene) : m_mesh(load_mesh(scene.mesh))
{
    const int nv = m_mesh.num_vertices();
    const int nt = m_mesh.num_tets();
    m_boundary = mesh::boundary_faces(m_mesh.T);
    m_rest = flatten(m_mesh.X);
    fem::RestShape rest;
    try {
        rest = fem::rest_shape(m_mesh.X, m_mesh.T);
    } catch (const Error& e) {
        // The file was validated on load, so this comes from the scene's transform.
        throw SceneError(scene.mesh.scale != 1 ? "/mesh/scale" : "/mesh",
                         fmt::format("the transformed mesh is degenerate: {}", e.what()));
    }

    // Materials: later assignments override earlier ones.
    m_material_of_element = VecXi::Constant(nt, -1);
    for (std::size_t a = 0; a < scene.materials.size(); ++a)
        for (int e : select_elements(scene.materials[a].elements, m_mesh)) m_material_of_element[e] = static_cast<int>(a);
    for (int e = 0; e < nt; ++e)
        if (m_material_of_element[e] < 0)
            throw SceneError("/materials", fmt::format("tet {} is selected by no material (give the first "
                                                       "material no \"select\" to cover everything)", e));

    std::vector<energies::MaterialBlock> blocks;
    m_density.resize(nt);
    double stiffness_scale = 0;
    for (std::size_t a = 0; a < scene.materials.size(); ++a) {
        const scene::MaterialAssignment& assignment = scene.materials[a];
        energies::MaterialBlock block;
        block.material = materials::make_material(assignment.model);
        for (int e = 0; e < nt; ++e)
            if (m_material_of_element[e] == static_cast<int>(a)) block.elements.push_back(e);
        if (block.elements.empty()) {
            warn("{}: material {} is overridden everywhere by later materials", assignment.json_path, a);
            continue;
        }
        materials::Lame lame{0, 0};
        try {
            lame = assignment.youngs_modulus
                       ? materials::lame_from_young_poisson(*assignment.youngs_modulus, *assignment.poisson_ratio)
                       : materials::Lame{*assignment.mu, *assignment.lambda};
        } catch (const Error& e) {
            throw SceneError(assignment.json_path, e.what());
        }
        const std::vector<double> row = block.material->parameters_from_lame(lame.mu, lame.lambda);
        const std::string problem = block.material->check_parameters(row.data());
        if (!problem.empty()) throw SceneError(assignment.json_path, problem);
        const materials::SmallStrainModuli moduli = block.material->small_strain_moduli(row.data());
        stiffness_scale = std::max(stiffness_scale, moduli.bulk + 4 * moduli.shear / 3);
        block.parameters.resize(static_cast<Eigen::Index>(block.elements.size()), static_cast<Eigen::Index>(row.size()));
        for (Eigen::Index i = 0; i < block.parameters.rows(); ++i)
            block.parameters.row(i) = Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<Eigen::Index>(row.size()));
        for (int e : block.elements) m_density[e] = assignment.density;
        blocks.push_back(std::move(block));
    }

    m_mass = std::make_unique<fem::Mass>(m_mesh.T, nv, rest.volume, m_density, scene.time.mass);
    const double total_volume = rest.volume.sum();

    // Fixed DOFs: the scene's fixed and prescribed vertices, and vertices used by no tet
    // (they carry no mass and no stiffness; some real meshes have them).
    std::vector<bool> fixed(3 * static_cast<std::size_t>(nv), false);
    std::vector<bool> used(nv, false);
    for (Eigen::Index i = 0; i < m_mesh.T.size(); ++i) used[m_mesh.T.data()[i]] = true;
    for (int v = 0; v < nv; ++v)
        if (!used[v]) fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = true;
    for (const scene::FixedCondition& condition : scene.fixed)
        for (int v : select_vertices(condition.vertices, m_mesh))
            for (int k = 0; k < 3; ++k) fixed[3 * v + k] = fixed[3 * v + k] || condition.axes[k];
    for (const scene::PrescribedMotion& motion : scene.prescribed) {
        PrescribedGroup group{select_vertices(motion.vertices, m_mesh), motion.center, motion.keyframes, motion.axes};
        for (int v : group.vertices)
            for (int k = 0; k < 3; ++k) fixed[3 * v + k] = fixed[3 * v + k] || motion.axes[k];
        m_prescribed.push_back(std::move(group));
    }
    m_pattern = std::make_unique<fem::HessianPattern>(m_mesh.T, nv, fem::DofMap(fixed));

    m_elastic = &m_potential.add(std::make_unique<energies::ElasticEnergy>(m_mesh.X, m_mesh.T, std::move(rest), std::move(blocks)));
    if (scene.gravity.norm() > 0)
        m_gravity = &m_potential.add(std::make_unique<energies::Gravity>(m_mass->vertex_masses(), scene.gravity));
    m_forces = &m_potential.add(std::make_unique<energies::NodalForces>(nv));
    for (const scene::NodalForce& force : scene.forces) {
        const std::vector<int> vertices = select_vertices(force.vertices, m_mesh);
        for (int v : vertices) m_forces->add_force(v, force.force / double(vertices.size()));
    }
    m_handles = &m_potential.add(std::make_unique<energies::SpringHandles>(nv));
    for (const scene::Spring& spring : scene.springs)
        for (int v : select_vertices(spring.vertices, m_mesh))
            m_handles->attach(v, spring.relative ? Vec3(m_mesh.X.row(v).transpose() + spring.target) : spring.target,
                              spring.stiffness);

    m_system.potential = &m_potential;
    m_system.mass = m_mass.get();
    m_system.pattern = m_pattern.get();
    m_system.rest_positions = &m_rest;
    m_system.length_scale = (m_mesh.X.colwise().maxCoeff() - m_mesh.X.colwise().minCoeff()).norm();
    m_system.stiffness_scale = stiffness_scale;
    m_system.density_scale = m_mass->total() / total_volume;
    m_system.projection = scene.projection;
    m_system.project_on_demand = scene.project_on_demand;
    m_system.prescribe = [this](double t, VecX& q) { prescribe(t, q); };
    m_system.set_load_scale = [this](double scale) {
        if (m_gravity) m_gravity->set_scale(scale);
        m_forces->set_scale(scale);
    };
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
