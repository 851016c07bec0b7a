#pragma once
/// @file
/// A scene turned into a discretized body: the mesh on its rest shape, materials per element,
/// mass, fixed and prescribed DOFs with their Hessian pattern, and the potential's terms.

#include <memory>
#include <vector>

#include <sinew/energies/elastic_energy.hpp>
#include <sinew/energies/gravity.hpp>
#include <sinew/energies/nodal_forces.hpp>
#include <sinew/energies/potential.hpp>
#include <sinew/energies/spring_handles.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/scene/scene.hpp>
#include <sinew/time_integration/mechanical_system.hpp>

namespace sinew::simulation {

/// Vertices moved rigidly along keyframes.
struct PrescribedGroup {
    std::vector<int> vertices;
    Vec3 center;
    std::vector<scene::Keyframe> keyframes;
    std::array<bool, 3> axes;  ///< coordinates that follow the motion
};

/// Position at time t of a prescribed vertex at rest position X: c + R(t)(X − c) + u(t), with
/// u and the rotation angle interpolated linearly between keyframes (from the rest pose at
/// t = 0 to the first keyframe, the last keyframe held after it). Consecutive keyframes with
/// the same axis interpolate the angle (so several turns are possible); otherwise the
/// rotations are interpolated along the shortest arc.
Vec3 prescribed_position(const PrescribedGroup& group, const Vec3& X, double t);

/// The discretized body. Not copyable or movable: system() points into it.
class Model {
public:
    /// Builds everything from a validated scene. Throws SceneError naming the JSON path of a
    /// selector that selects nothing or a material with impossible parameters, InputError for
    /// an unreadable mesh.
    explicit Model(const scene::Scene& scene);
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    const mesh::TetMesh& mesh() const { return m_mesh; }
    /// #F×3 boundary triangles, outward.
    const Triangles& boundary() const { return m_boundary; }
    const VecX& rest_positions() const { return m_rest; }
    const energies::ElasticEnergy& elastic() const { return *m_elastic; }
    energies::SpringHandles& handles() { return *m_handles; }
    energies::NodalForces& nodal_forces() { return *m_forces; }
    const energies::Potential& potential() const { return m_potential; }
    const fem::Mass& mass() const { return *m_mass; }
    const fem::DofMap& dofs() const { return m_pattern->dofs(); }
    /// Material assignment index (into the scene's materials) of each tet.
    const VecXi& material_of_element() const { return m_material_of_element; }
    /// Each tet's mass density (kg/m³).
    const VecX& density() const { return m_density; }

    /// Writes the positions prescribed at time t into the fixed DOFs of q.
    void prescribe(double t, VecX& q) const;
    /// The view integrators advance. Valid while the model lives.
    const time_integration::MechanicalSystem& system() const { return m_system; }

private:
    mesh::TetMesh m_mesh;
    Triangles m_boundary;
    VecX m_rest;
    VecX m_density;
    VecXi m_material_of_element;
    std::unique_ptr<fem::Mass> m_mass;
    std::unique_ptr<fem::HessianPattern> m_pattern;
    energies::Potential m_potential;
    const energies::ElasticEnergy* m_elastic = nullptr;
    energies::Gravity* m_gravity = nullptr;
    energies::NodalForces* m_forces = nullptr;
    energies::SpringHandles* m_handles = nullptr;
    std::vector<PrescribedGroup> m_prescribed;
    time_integration::MechanicalSystem m_system;
};

}  // namespace sinew::simulation
