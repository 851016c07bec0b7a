#pragma once
/// @file
/// Gravity as a potential: V_g(x) = −Σᵢ mᵢ g·xᵢ with the lumped vertex masses (the consistent
/// mass matrix has the same row sums, so its gravity load is the same).

#include <sinew/energies/vertex_term.hpp>

namespace sinew::energies {

class Gravity final : public VertexTerm {
public:
    /// @param vertex_masses  #V lumped masses;  @param g  acceleration of gravity (m/s²)
    Gravity(VecX vertex_masses, const Vec3& g);

    std::string_view name() const override { return "gravity"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;

    /// Scales the load (quasi-static load increments). Default 1.
    void set_scale(double scale) { m_scale = scale; }

private:
    /// The term on the vertices count_only() chose.
    double value_of_counted(const VecX& x) const;
    /// The force on DOF k, m_{k/3} g_{k%3}: formed where it is used instead of stored as a 3#V
    /// vector, which every distributed rank would hold for the whole body.
    double force(Eigen::Index k) const { return m_vertex_masses[k / 3] * m_g[k % 3]; }

    VecX m_vertex_masses;  // #V
    Vec3 m_g;
    double m_scale = 1.0;
};

}  // namespace sinew::energies
