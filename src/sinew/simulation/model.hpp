#pragma once
/// @file
/// A scene turned into a discretized body: the mesh on its rest shape, materials per element,
/// mass, fixed and prescribed DOFs with their Hessian pattern, and the potential's terms.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <sinew/energies/elastic_energy.hpp>
#include <sinew/energies/gravity.hpp>
#include <sinew/energies/nodal_forces.hpp>
#include <sinew/energies/potential.hpp>
#include <sinew/contact/contact_potential.hpp>
#include <sinew/contact/friction_potential.hpp>
#include <sinew/energies/spring_handles.hpp>
#include <sinew/mesh/surface_mesh.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/scene/scene.hpp>
#include <sinew/simulation/material_parameters.hpp>
#include <sinew/time_integration/mechanical_system.hpp>
#include <sinew/time_integration/rayleigh_damping.hpp>
#include <sinew/time_integration/state.hpp>

namespace sinew::simulation {

/// Vertices moved rigidly along keyframes.
struct PrescribedGroup {
    std::vector<int> vertices;
    Vec3 center;
    std::vector<scene::Keyframe> keyframes;
    std::array<bool, 3> axes;  ///< coordinates that follow the motion
};

/// A rigid motion x = c + R (X − c) + u of the points X of a kinematic part.
struct RigidMotion {
    Mat3 R = Mat3::Identity();
    Vec3 u = Vec3::Zero();
    Vec3 apply(const Vec3& X, const Vec3& center) const { return center + R * (X - center) + u; }
};

/// The motion at time t along `keyframes`: u and the rotation angle interpolated linearly
/// between keyframes (from the rest pose at t = 0 to the first keyframe, the last keyframe held
/// after it). Consecutive keyframes with the same axis interpolate the angle (so several turns
/// are possible); otherwise the rotations are interpolated along the shortest arc. An empty
/// list is the identity.
RigidMotion keyframe_motion(const std::vector<scene::Keyframe>& keyframes, double t);

/// Position at time t of a prescribed vertex at rest position X.
Vec3 prescribed_position(const PrescribedGroup& group, const Vec3& X, double t);

/// A kinematic obstacle's placement along its keyframes (identity when static).
struct ObstacleMotion {
    Vec3 center;
    std::vector<scene::Keyframe> keyframes;
    /// The obstacle's pose at time t: its local frame is the scene's frame at rest.
    contact::Pose pose(double t) const;
};

/// A spring whose target follows keyframes, or that is released at some time.
struct ScriptedSpring {
    int handle;          ///< id in SpringHandles (−1 once released)
    int vertex;
    Vec3 offset;         ///< rest position when targets are relative, else zero
    std::vector<scene::TargetKeyframe> keyframes;
    double release_time;
    double stiffness;
};

/// How processes that each keep some elements make the whole body's 3#V vector from their
/// elements' contributions: total += the sum over the processes of their `own`, on every
/// process (collective).
using SumOverProcesses = std::function<void(const VecX& own, VecX& total)>;

/// How processes combine a number each computes on its part (collective): the smallest of
/// their values, or their sum, on every process.
using CombineOverProcesses = std::function<double(double value)>;

/// The elements a process keeps (a rank of a distributed run: its partition's) and how the
/// processes sum their parts.
struct KeptElements {
    std::vector<int> elements;  ///< distinct tet indices, in the order elastic() is to have them
    SumOverProcesses sum;
    /// For the once-per-step contact queries of a contact term that evaluates some surface
    /// vertices (ContactPotential::keep_terms_of): the processes' smallest gap and their
    /// count of active pairs. Needed only where the contact term keeps some vertices.
    CombineOverProcesses min;
    CombineOverProcesses total;
    /// For the first contact's barrier stiffness, a ratio of dot products of the body's
    /// forces: `sum` on the process's own vertices alone (those of its elements; total's other
    /// entries are left as they are), and the vertices whose sums the process owns, which it
    /// counts in the dot products (summed over the processes with `total`). Needed only
    /// where the contact term keeps some vertices.
    SumOverProcesses sum_on_own_vertices;
    std::vector<int> owned_vertices;
};

/// Chooses the kept elements once the mesh (on its rest shape, transformed as the scene says)
/// and its DOF map are known, before any element's rest shape or material row is stored.
using ChooseElements = std::function<KeptElements(const mesh::TetMesh& mesh, const fem::DofMap& dofs)>;

/// Loads a T with `load` on one process and returns it on every process (collective).
template <typename T>
using LoadOnOne = std::function<T(const std::function<T()>& load)>;

/// How several processes build one body together (the ranks of a distributed run); empty
/// members: this process alone, the whole body.
struct AcrossProcesses {
    /// How the files the scene names are loaded: the mesh, surfaces (a mesh obstacle's, the
    /// display mesh) and parameter files, each on one process for all (in the same order on
    /// every process); empty: every process loads each itself.
    LoadOnOne<mesh::TetMesh> share_mesh;
    LoadOnOne<mesh::SurfaceMesh> share_surface;
    LoadOnOne<ParameterFile> share_parameter_file;
    /// The elements this process keeps; empty: all of them.
    ChooseElements choose_elements;
};

/// `load()` on this process, or through `share` where the processes share the loading.
template <typename T>
T load_shared(const LoadOnOne<T>& share, const std::function<T()>& load)
{
    return share ? share(load) : load();
}

/// The discretized body. Not copyable or movable: system() points into it.
class Model {
public:
    /// Builds everything from a validated scene. Throws SceneError naming the JSON path of a
    /// selector that selects nothing or a material with impossible parameters, InputError for
    /// an unreadable mesh.
    ///
    /// With `processes`' share functions, the files the scene names are loaded through them
    /// (read once for all the processes). With `processes.choose_elements`, the model keeps the elastic energy of the
    /// chosen elements alone: their
    /// rest shapes, material rows and per-element output arrays (material, density, parameter
    /// fields), never the others', so that a rank of a distributed run holds only its own.
    /// Every element is still checked (a degenerate tet, an impossible parameter anywhere is
    /// refused by every process alike), and the mass, the stiffness and density scales are
    /// the whole body's. The potential and the damping are then this process's part of the
    /// body's; where the model needs the whole body's forces it sums them with the chosen
    /// `sum` (whole_elastic_gradient()) or `sum_on_own_vertices` (the first contact's barrier
    /// stiffness, whose dot products `total` adds).
    /// Throws Error when the chosen elements are out of range or repeated, or `sum` is null.
    explicit Model(const scene::Scene& scene, const AcrossProcesses& processes = {});
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    /// Every element, in mesh order, unless keep_mesh_elements_of_elastic() kept some.
    const mesh::TetMesh& mesh() const { return m_mesh; }
    /// The body's element count, also where mesh() keeps some.
    int num_tets() const { return m_num_tets; }
    /// True while mesh() has every element.
    bool mesh_is_whole() const { return m_mesh_is_whole; }
    /// Where the model keeps some elements and this process writes nothing that needs the
    /// whole mesh's (a rank of a distributed run other than the first, which writes the
    /// frames, the summary and a failure's diagnosis): the mesh keeps the tets, region tags
    /// and cell arrays of elastic_elements() alone, in its order (mesh().T row k is mesh element
    /// elastic_elements()[k]), so the process no longer holds the whole body's elements. Call
    /// once what reads them is built. Throws Error while elastic_is_whole().
    void keep_mesh_elements_of_elastic();
    /// #F×3 boundary triangles, outward.
    const Triangles& boundary() const { return m_boundary; }
    const VecX& rest_positions() const { return m_rest; }
    /// The elastic energy of the elements this process holds: every element, in mesh order,
    /// unless the model was built to keep some (a rank of a distributed run).
    const energies::ElasticEnergy& elastic() const { return *m_elastic; }
    /// True while elastic() has every element, in mesh order.
    bool elastic_is_whole() const { return m_elastic_is_whole; }
    /// The mesh elements of elastic(), in its order (its element k is mesh element
    /// elastic_elements()[k]); empty while elastic_is_whole().
    const std::vector<int>& elastic_elements() const { return m_elastic_elements; }
    /// ∇V_el(q) of the whole body (3#V), on every process: collective when the model keeps
    /// some elements.
    VecX whole_elastic_gradient(const VecX& q) const;
    /// The same on the vertices of this process's elements alone (the whole body's sums there,
    /// zero elsewhere): what a frame piece of its elements writes, with no process receiving
    /// the whole. Collective where the model keeps some elements (then it needs the processes'
    /// sum_on_own_vertices: Error otherwise).
    VecX elastic_gradient_on_kept_vertices(const VecX& q) const;
    /// Whether every term of the potential is the whole body's: false where the model keeps
    /// some elements and its vertex terms count some vertices (energies::VertexTerm::count_only),
    /// a process's part. Throws Error for a mixture of the two.
    bool terms_are_whole() const;
    /// The scene's Rayleigh damping (null without one).
    const time_integration::RayleighDamping* damping() const { return m_damping.get(); }
    energies::SpringHandles& handles() { return *m_handles; }
    energies::NodalForces& nodal_forces() { return *m_forces; }
    const energies::Potential& potential() const { return m_potential; }
    const fem::Mass& mass() const { return *m_mass; }
    const fem::DofMap& dofs() const { return m_pattern->dofs(); }
    /// The next three have one value per tet in mesh order, or per kept element in
    /// elastic_elements()'s order when the model keeps some.
    /// Material assignment index (into the scene's materials) of each tet.
    const VecXi& material_of_element() const { return m_material_of_element; }
    /// Each tet's mass density (kg/m³).
    const VecX& density() const { return m_density; }
    /// Per-tet fields of the material parameters, for output: "parameter_<name>" for each
    /// parameter of each model in the body (NaN on tets of models without it), then
    /// "shear_modulus" and "bulk_modulus" of each tet's small-strain limit (Pa).
    const std::vector<ParameterField>& parameter_fields() const { return m_parameter_fields; }

    /// Writes the positions prescribed at time t into the fixed DOFs of q.
    void prescribe(double t, VecX& q) const;

    /// Prepares a step from `state` of size h: moves scripted spring targets to t + h, lags the
    /// friction pairs at the start of the step, adapts the barrier stiffness, and places the
    /// obstacles at their poses at t + h (where the step's solve must keep the body away).
    void begin_step(const time_integration::State& state, double h);

    /// Clears the path of the obstacles that move during the step begun last: a surface vertex
    /// that an obstacle at its end-of-step pose would reach (closer than at the start, and
    /// within d̂) rides along with it, rigidly, keeping its start distance. The system's
    /// make_feasible_start. Where the model keeps some elements, it moves their surface
    /// vertices alone (those the process's solve reads; the others' are left as they are).
    void make_feasible_start(VecX& q);

    /// Puts every obstacle at its pose at time t (the system's place_obstacles).
    void place_obstacles(double t);

    /// What the contact terms carry from step to step, beyond the state: the barrier stiffness
    /// (adapted at the first contact and as gaps close), whether there was contact, the last
    /// step's smallest gap, and the records of the smallest gap seen and of infeasible
    /// evaluations. A checkpoint holds it, so a resumed run takes the same steps.
    struct ContactState {
        double barrier_stiffness = 0;
        bool had_contact = false;
        double previous_min_distance = 0;
        double min_distance_seen = 0;
        long infeasible_evaluations = 0;
    };
    /// Without contact terms: nothing to keep.
    std::optional<ContactState> contact_state() const;

    /// The whole body's smallest vertex–obstacle gap at q (+∞ without obstacles) and its count
    /// of pairs closer than d̂: the stats' columns and what adapts the barrier stiffness. The
    /// contact term finds them on its term vertices (a process's own, where it keeps some:
    /// ContactPotential::keep_terms_of), and the processes combine theirs, so this is
    /// collective there. Throws Error where the model has no contact terms.
    struct ContactMeasures {
        double min_distance = 0;
        long active_pairs = 0;
    };
    ContactMeasures contact_measures(const VecX& q) const;
    /// Throws Error where the model has no contact terms.
    void restore_contact_state(const ContactState& state);

    /// The contact terms (null without obstacles).
    contact::ContactPotential* contact() { return m_contact; }
    const contact::ContactPotential* contact() const { return m_contact; }
    contact::FrictionPotential* friction() { return m_friction; }
    const contact::FrictionPotential* friction() const { return m_friction; }
    /// The view integrators advance. Valid while the model lives.
    const time_integration::MechanicalSystem& system() const { return m_system; }

private:
    void build_contact(const scene::Scene& scene, const AcrossProcesses& processes);
    /// The whole body's measures from this process's: combined over the processes where the
    /// contact term keeps some vertices.
    ContactMeasures combine(double min_distance, std::size_t active_pairs) const;
    /// The κ that best balances the barrier against the other forces at q, κ = −g_Bᵀg / ‖g_B‖²
    /// over the free DOFs (g_B the barrier gradient at κ = 1, g the other terms'); `kappa`
    /// where it is larger or the barrier exerts nothing.
    double balanced_stiffness(const VecX& q, double kappa) const;

    mesh::TetMesh m_mesh;
    int m_num_tets = 0;
    bool m_mesh_is_whole = true;
    Triangles m_boundary;
    VecX m_rest;
    VecX m_density;
    VecXi m_material_of_element;
    std::vector<ParameterField> m_parameter_fields;
    std::unique_ptr<time_integration::RayleighDamping> m_damping;
    std::unique_ptr<fem::Mass> m_mass;
    std::unique_ptr<fem::HessianPattern> m_pattern;
    energies::Potential m_potential;
    const energies::ElasticEnergy* m_elastic = nullptr;
    bool m_elastic_is_whole = true;
    std::vector<int> m_elastic_elements;  // the kept ones (empty while whole)
    SumOverProcesses m_sum_over_processes;
    CombineOverProcesses m_min_over_processes, m_total_over_processes;
    SumOverProcesses m_sum_on_own_vertices;
    std::vector<int> m_owned_vertices;
    energies::Gravity* m_gravity = nullptr;
    energies::NodalForces* m_forces = nullptr;
    energies::SpringHandles* m_handles = nullptr;
    std::vector<PrescribedGroup> m_prescribed;
    std::vector<ScriptedSpring> m_scripted_springs;
    contact::ContactPotential* m_contact = nullptr;
    contact::FrictionPotential* m_friction = nullptr;
    std::vector<int> m_feasible_start_vertices;  // the surface vertices make_feasible_start moves
    std::vector<ObstacleMotion> m_obstacle_motion;
    /// Adaptive barrier stiffness (docs/contact.md): bounds, and the last minimum distance.
    bool m_adaptive_stiffness = false;
    double m_kappa_min = 0;
    double m_kappa_max = 0;
    double m_previous_min_distance = std::numeric_limits<double>::infinity();
    bool m_had_contact = false;
    double m_step_begin = 0;  ///< the step begun last: [m_step_begin, m_step_end]
    double m_step_end = 0;
    time_integration::MechanicalSystem m_system;
};

}  // namespace sinew::simulation
