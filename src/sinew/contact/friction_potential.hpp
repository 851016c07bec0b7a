#pragma once
/// @file
/// Smoothed, lagged Coulomb friction against obstacles (IPC, Li et al. 2020, §5):
///     D(x) = Σ_k μ_k λ_k f₀(‖u_k‖),   u_k = T_kᵀ (x_v − x_vᵗ − δ_k)
/// λ_k (normal force magnitude κ|b′(d)|), the tangent basis T_k (3×2) and the obstacle's own
/// motion δ_k at the contact point are lagged: computed at the start of each step from the
/// contact pairs then. f₀ replaces |y| by a C¹ quadratic-cubic blend below the sliding
/// threshold ε_v h, so static friction is a stiff spring instead of a kink:
///     f₀(y) = −y³/(3ε²) + y²/ε + ε/3 for y < ε = ε_v h,  y otherwise.
/// Its force −∇D is at most μλ in magnitude and opposes the tangential displacement.

#include <functional>
#include <vector>

#include <sinew/contact/contact_potential.hpp>

namespace sinew::contact {

class FrictionPotential final : public energies::PotentialTerm {
public:
    /// @param epsilon_v  sliding-velocity threshold ε_v (m/s), > 0
    explicit FrictionPotential(double epsilon_v);

    std::string_view name() const override { return "friction"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;
    bool acts_on_step_end() const override { return true; }

    struct Pair {
        int vertex;
        double mu_lambda;  ///< μ λ (N)
        Eigen::Matrix<double, 3, 2> T;
        Vec3 anchor;       ///< x_vᵗ + δ: where the vertex would be if it stuck to the obstacle
    };
    /// Lags the pairs: `pairs` from contact.active_pairs(xᵗ), with each obstacle's motion of
    /// the contact point over the step in `obstacle_motion` (one per pair).
    /// @param h  the step (for the threshold ε_v h)
    void lag(const ContactPotential& contact, const std::vector<ContactPotential::Pair>& pairs,
             const std::vector<Vec3>& obstacle_motion, const VecX& x_start, double h);
    const std::vector<Pair>& pairs() const { return m_pairs; }
    /// From the next lag() on, keeps only the pairs whose vertex `keeps` accepts: a rank of a
    /// distributed run keeps the vertices it owns, and the ranks' parts sum to the whole
    /// body's friction (distributed/surface_share.hpp). Empty: every pair (the default).
    void keep_pairs_of(std::function<bool(int vertex)> keeps) { m_keeps = std::move(keeps); }
    double epsilon_v() const { return m_epsilon_v; }

private:
    std::vector<Pair> m_pairs;
    std::function<bool(int vertex)> m_keeps;
    double m_epsilon_v;
    double m_epsilon = 1;  // ε_v h
};

/// f₀ and the pieces of its derivatives that stay finite at y = 0 (exposed for tests).
double friction_f0(double y, double epsilon);
double friction_f1_over_y(double y, double epsilon);
double friction_f1_derivative(double y, double epsilon);

}  // namespace sinew::contact
