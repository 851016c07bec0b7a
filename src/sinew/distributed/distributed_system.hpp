#pragma once
/// @file
/// A Model's body spread over the ranks of a Session: the element partition, DOF ownership, the
/// distributed Hessian and a MechanicalSystem whose potential is the rank's part of the body's,
/// summed over the ranks once per evaluation (energies::PartSums): its elastic elements,
/// contact and friction on the surface vertices the rank owns (SurfaceShare), and the model's
/// other terms (gravity, nodal forces, springs) evaluated by each rank on
/// the vertices it owns (energies::VertexTerm::count_only); the step objectives' inertia
/// counted on the same vertices (MechanicalSystem::counted_vertices) and summed with the
/// potential's parts (the vertex masses replicated; a consistent mass's M_ff, for the
/// accelerations, assembled in shares and solved over the ranks like the Hessian:
/// MechanicalSystem::make_mass_solver); and Rayleigh damping whose stiffness part is spread
/// over the ranks like the elastic energy (DistributedDamping). A Simulation stepping this
/// system (Simulation::use_system) runs the serial integrators, minimizer, line search and
/// stopping test unchanged: every value and gradient they see is the whole body's, the same on
/// every rank; the Hessian they assemble, on the system's pattern, is the rank's share (its
/// elements, the vertex blocks it owns: hessian_share()), which PETSc sums over the ranks and
/// solves with ("petsc" linear solver). No rank builds the whole body's Hessian pattern. The
/// system's DOF map fixes every DOF the rank does not hold (not its elements' vertices'), and
/// its prescribe() leaves those NaN: the free vectors the serial code steps with (the
/// minimizer's iterate, gradient, direction and trial points) have the length of what the rank
/// holds, not the whole body's.
///
/// Example (on every rank, docs/distributed.md):
///     distributed::Session session(scene.petsc_options, "");
///     const auto settings = distributed::prepare_scene(scene, session.size());  // throws for what
///                                                                              // is not distributed
///     distributed::BodySplit split(session, scene.partitioner);
///     simulation::Simulation sim(scene, split.across_ranks());  // keeps the rank's elements
///     distributed::DistributedSystem body(session, sim.model(), split, settings);
///     sim.use_system(&body.system());
///     sim.set_element_exchange(body.element_exchange());
///     sim.run({.write_outputs = session.rank() == 0});

#include <chrono>
#include <memory>
#include <string>

#include <sinew/distributed/body_split.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/scene/scene.hpp>
#include <sinew/simulation/model.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::distributed {

class DistributedDamping;
class DistributedElastic;
class DistributedHessian;
class SurfaceShare;

/// What prepare_scene() takes out of a scene for the DistributedSystem itself.
struct DistributedSettings {
    /// /solver/reuse_factorization: keep an earlier Newton matrix's preconditioner while CG
    /// still converges quickly with it (DistributedHessian; there is no factorization to reuse).
    bool reuse_preconditioner = false;
    /// Whether the integrator solves Newton systems (every implicit one). The explicit ones
    /// solve none, so no rank preallocates the Newton matrix (about 0.55 kB per own tet);
    /// their consistent mass has a matrix of its own.
    bool newton_solves = true;
    /// Whether the Newton matrices may leave a rigid translation free (quasi_static: no inertia
    /// makes them definite), which each solve's result then loses
    /// (DistributedHessian::remove_free_translations).
    bool remove_free_translations = false;
};

/// Checks that `scene` uses only what the distributed path supports (every integrator: the
/// implicit backward_euler, bdf2, newmark, implicit_midpoint and quasi_static, and the explicit
/// forward_euler and symplectic_euler; elastic energy of any material, gravity, nodal forces,
/// springs, obstacle contact with friction, Rayleigh damping, fixed and prescribed vertices) and
/// sets it up for it: for the implicit integrators the "petsc" linear solver and every Hessian
/// PSD-projected (so CG applies); one thread per rank unless scene.threads says otherwise.
/// Throws SceneError naming the key of the first unsupported feature. Returns what the
/// DistributedSystem itself takes from the scene.
/// @param num_ranks  ranks of the run (the message says so)
DistributedSettings prepare_scene(scene::Scene& scene, int num_ranks);

class DistributedSystem {
public:
    /// @param session, model, split  outlive this. The model must have been built with
    /// split.across_ranks(), so it keeps the elastic energy of the rank's elements alone (Error
    /// otherwise), and its simulation needs element_exchange() for its frames. Registers the
    /// "petsc" linear solver for the lifetime of this object. Collective.
    DistributedSystem(const Session& session, simulation::Model& model, const BodySplit& split,
                      const DistributedSettings& settings = {});
    ~DistributedSystem();
    DistributedSystem(const DistributedSystem&) = delete;
    DistributedSystem& operator=(const DistributedSystem&) = delete;

    /// The view to step (Simulation::use_system).
    const time_integration::MechanicalSystem& system() const { return m_system; }
    const ElementPartition& partition() const { return m_split.partition(); }
    const DofOwnership& ownership() const { return m_split.ownership(); }

    /// How the ranks make a frame's element fields, a failure diagnosis and the state whole
    /// for outputs (Simulation::set_element_exchange): element values gathered on rank 0 in
    /// mesh order, and vertex values, each from its owner. Valid while this object lives.
    simulation::ElementExchange element_exchange() const;

    /// One line per rank (elements, owned and ghost DOFs, seconds in element loops, matrix
    /// assembly and KSP, the vector exchanges, the seconds since set-up and what of them the
    /// parts leave, peak resident memory once set up and so far), gathered on every rank;
    /// for logs, the scaling study and sizing a cluster run.
    std::string rank_report() const;

private:
    const Session& m_session;
    const BodySplit& m_split;
    std::vector<int> m_elements_per_rank;  // the partition's, which need not keep every rank's list
    std::unique_ptr<fem::HessianPattern> m_pattern;  // the rank's share (the system's pattern)
    RankNumbering m_numbering;  // its free DOFs in the distributed numbering (the matrices')
    std::unique_ptr<DistributedHessian> m_hessian;  // the Newton matrix (null for the explicit integrators)
    std::unique_ptr<DistributedHessian> m_mass;  // a consistent mass's M_ff, made at its first acceleration
    const VecX* m_rest_positions = nullptr;      // the model's, for m_mass (set for a consistent mass)
    /// m_mass, made on first use (collective then: every rank's first acceleration).
    DistributedHessian& mass_matrix();
    class RankParts;
    std::unique_ptr<RankParts> m_part_sums;  // the sums of m_potential's parts
    std::vector<int> m_own_vertices;         // what the vertex terms and the inertia count
    std::vector<int> m_own_free_dofs;        // their free DOFs: what the step objectives' dot products count
    std::vector<int> m_held_free_dofs;       // all the system's free DOFs: those of the rank's elements' vertices
    std::vector<int> m_owned_vertices_per_rank;  // how many vertices each rank owns (the state's gathers)
    mutable int m_state_gathers = 0;             // the whole state gathered on rank 0 for outputs
    mutable double m_state_gather_seconds = 0;
    mutable double m_state_gather_doubles_sent = 0;
    energies::Potential m_potential;
    const DistributedElastic* m_elastic = nullptr;
    std::unique_ptr<DistributedDamping> m_damping;
    std::vector<const SurfaceShare*> m_surface_terms;  // contact, friction
    long m_surface_vertices = 0;                       // the whole contact surface's
    time_integration::MechanicalSystem m_system;
    double m_set_up_peak_bytes = 0;  // the process's peak resident memory once this was built
    std::chrono::steady_clock::time_point m_set_up_end;  // for the time the report's parts leave
};

}  // namespace sinew::distributed
