#pragma once
/// @file
/// Constant nodal forces as a potential: V_f(x) = −Σᵢ fᵢ·xᵢ.

#include <sinew/energies/vertex_term.hpp>

namespace sinew::energies {

class NodalForces final : public VertexTerm {
public:
    /// @param num_vertices  #V (all forces start at zero)
    explicit NodalForces(int num_vertices) : VertexTerm(num_vertices), m_force(VecX::Zero(3 * num_vertices)) {}

    std::string_view name() const override { return "nodal_forces"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;

    /// Adds force f (N) to vertex v.
    void add_force(int v, const Vec3& f) { m_force.segment<3>(3 * v) += f; }
    /// 3#V nodal forces (unscaled).
    const VecX& forces() const { return m_force; }
    /// Scales the load (quasi-static load increments). Default 1.
    void set_scale(double scale) { m_scale = scale; }

private:
    VecX m_force;
    double m_scale = 1.0;
};

}  // namespace sinew::energies
