#pragma once
/// @file
/// The explicit schemes over the same energies, with a = M⁻¹(−∇V(qᵗ)) on the free DOFs:
///   forward Euler:    qᵗ⁺¹ = qᵗ + h q̇ᵗ,   q̇ᵗ⁺¹ = q̇ᵗ + h a   (unstable for any h on an
///                     undamped oscillator: its amplitude grows by √(1 + (ωh)²) per step)
///   symplectic Euler: q̇ᵗ⁺¹ = q̇ᵗ + h a,   qᵗ⁺¹ = qᵗ + h q̇ᵗ⁺¹ (energy bounded for ωh < 2)
/// With a consistent mass, M_ff is factorized once per pattern. Fixed DOFs follow their
/// prescribed motion (coupling of prescribed accelerations through a consistent mass is
/// neglected: exact for fixed DOFs at rest).

#include <memory>

#include <sinew/time_integration/acceleration.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class ExplicitEuler final : public TimeIntegrator {
public:
    enum class Variant { FORWARD, SYMPLECTIC };
    explicit ExplicitEuler(Variant variant) : m_variant(variant) {}

    std::string_view name() const override
    {
        return m_variant == Variant::FORWARD ? "forward_euler" : "symplectic_euler";
    }
    bool is_implicit() const override { return false; }
    int order() const override { return 1; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;

private:
    Variant m_variant;
    AccelerationSolver m_acceleration;
};

}  // namespace sinew::time_integration
