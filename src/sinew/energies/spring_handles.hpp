#pragma once
/// @file
/// Zero-rest-length springs pulling vertices toward targets: V_s(x) = Σ ½ kᵢ ‖x_vᵢ − tᵢ‖².
/// The mechanism behind mouse dragging: handles are attached, moved and released between steps.

#include <map>

#include <sinew/energies/vertex_term.hpp>

namespace sinew::energies {

class SpringHandles final : public VertexTerm {
public:
    struct Handle {
        int vertex;
        Vec3 target;
        double stiffness;  ///< N/m
    };

    /// @param num_vertices  #V, for checking the vertices handles attach to
    explicit SpringHandles(int num_vertices) : VertexTerm(num_vertices) {}

    std::string_view name() const override { return "springs"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;

    /// Attaches a spring from `vertex` to `target`; returns its id. Throws if stiffness ≤ 0.
    int attach(int vertex, const Vec3& target, double stiffness);
    /// Moves the target of handle `id`. Throws if there is no such handle.
    void move(int id, const Vec3& target);
    /// Removes handle `id`. Throws if there is no such handle.
    void release(int id);
    const std::map<int, Handle>& handles() const { return m_handles; }

private:
    std::map<int, Handle> m_handles;  // ordered, so sums are deterministic
    int m_next_id = 0;
};

}  // namespace sinew::energies
