#pragma once
/// @file
/// Constant nodal forces as a potential: V_f(x) = −Σᵢ fᵢ·xᵢ.

#include <vector>

#include <sinew/energies/vertex_term.hpp>

namespace sinew::energies {

class NodalForces final : public VertexTerm {
public:
    /// @param num_vertices  #V (all forces start at zero). Only the loaded vertices are stored,
    /// so a body without loads holds nothing per vertex here.
    explicit NodalForces(int num_vertices) : VertexTerm(num_vertices) {}

    std::string_view name() const override { return "nodal_forces"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;

    /// Adds force f (N) to vertex v (0 ≤ v < #V, else Error).
    void add_force(int v, const Vec3& f);
    /// The force on vertex v (unscaled; zero where none was added).
    Vec3 force(int v) const;
    /// 3#V nodal forces (unscaled), made on request.
    VecX forces() const;
    /// Scales the load (quasi-static load increments). Default 1.
    void set_scale(double scale) { m_scale = scale; }

private:
    /// The loaded vertices, ascending, and their forces.
    std::vector<int> m_vertices;
    std::vector<Vec3> m_forces;
    double m_scale = 1.0;
};

}  // namespace sinew::energies
