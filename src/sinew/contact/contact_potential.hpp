#pragma once
/// @file
/// Barrier contact between the body's surface vertices and kinematic obstacles, after
/// Incremental Potential Contact (Li et al. 2020):
///     B(x) = κ Σ_{v ∈ surface} Σ_{o ∈ obstacles} b(d_o(x_v)),   b the log barrier (barrier.hpp)
/// and its line-search bound: max_step_size() is a conservative continuous collision check
/// (0.8 × the first time of impact), so no accepted iterate touches an obstacle.
///
/// The obstacles hold their pose at the end of the step being solved; the simulation moves
/// them (and adapts κ) between steps.

#include <memory>
#include <vector>

#include <sinew/contact/obstacle.hpp>
#include <sinew/energies/potential_term.hpp>

namespace sinew::contact {

using materials::PsdProjection;

struct ContactObstacle {
    std::unique_ptr<Obstacle> obstacle;
    double friction = 0;  ///< Coulomb coefficient μ against this obstacle
};

class ContactPotential final : public energies::PotentialTerm {
public:
    /// @param surface_vertices  the vertices that can touch (the body's boundary vertices)
    /// @param dhat  activation distance d̂ (m), > 0
    /// @param stiffness  barrier stiffness κ (N/m), > 0
    ContactPotential(std::vector<int> surface_vertices, double dhat, double stiffness);

    std::string_view name() const override { return "contact"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;
    /// 0.8 × the first time of impact of any surface vertex with any obstacle along dx
    /// (1 when none): the barrier then keeps the iterate away from contact.
    double max_step_size(const VecX& x, const VecX& dx) const override;
    bool acts_on_step_end() const override { return true; }

    /// Adds an obstacle; returns its index.
    int add_obstacle(std::unique_ptr<Obstacle> obstacle, double friction);
    std::vector<ContactObstacle>& obstacles() { return m_obstacles; }
    const std::vector<ContactObstacle>& obstacles() const { return m_obstacles; }
    /// Every vertex that can touch.
    const std::vector<int>& surface_vertices() const { return m_vertices; }

    /// Restricts value, gradients, Hessian and max_step_size (the terms evaluated at every
    /// iterate) and the per-step queries (min_distance, active_pairs, obstacle_forces) to
    /// `vertices`, a subset of surface_vertices(): a rank of a distributed run evaluates the
    /// vertices it owns, and the ranks' parts sum to the whole body's
    /// (distributed/surface_share.hpp), the smallest of their gaps is the body's
    /// (Model::contact_measures). Throws Error for a vertex off the surface or repeated.
    void keep_terms_of(std::vector<int> vertices);
    /// The vertices the terms cover: surface_vertices() unless keep_terms_of() chose some.
    const std::vector<int>& term_vertices() const { return m_kept ? m_term_vertices : m_vertices; }
    bool keeps_all_terms() const { return !m_kept; }

    double dhat() const { return m_dhat; }
    double stiffness() const { return m_kappa; }
    void set_stiffness(double kappa);

    /// Smallest distance from a term vertex to an obstacle at x (+∞ without obstacles or
    /// without term vertices).
    double min_distance(const VecX& x) const;
    /// Smallest distance seen at any gradient evaluation so far (every Newton iterate) and at
    /// how many value evaluations a trial point touched or crossed an obstacle (must stay 0:
    /// the collision check prevents it).
    double min_distance_seen() const { return m_min_seen; }
    long infeasible_evaluations() const { return m_infeasible; }
    /// Replaces both records by the whole body's, where processes that each evaluate some
    /// vertices (keep_terms_of) have combined theirs.
    void adopt_records(double min_distance_seen, long infeasible_evaluations) const;

    /// The force each obstacle's barrier exerts on the term vertices at x (−κ b′(d) ∇d per
    /// pair): on the whole body, the contact force a measuring plate or the ground would feel,
    /// with the opposite sign.
    std::vector<Vec3> obstacle_forces(const VecX& x) const;

    /// The pairs of a term vertex and an obstacle closer than d̂ at x: (vertex, obstacle,
    /// proximity).
    struct Pair {
        int vertex;
        int obstacle;
        Proximity proximity;
    };
    std::vector<Pair> active_pairs(const VecX& x) const;

private:
    /// Gradient g (3) and Hessian H (3×3) of κ Σ_o b(d_o) at vertex position p; false when no
    /// obstacle is within d̂.
    bool vertex_terms(const Vec3& p, Vec3& g, Mat3* H) const;
    void record(double distance) const;

    std::vector<int> m_vertices;
    std::vector<int> m_term_vertices;  // keep_terms_of()'s choice
    bool m_kept = false;
    double m_dhat;
    double m_kappa;
    std::vector<ContactObstacle> m_obstacles;
    mutable double m_min_seen;
    mutable long m_infeasible = 0;
};

}  // namespace sinew::contact
