#include <sinew/time_integration/time_integrator.hpp>

#include <fmt/ranges.h>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/backward_euler.hpp>
#include <sinew/time_integration/bdf2.hpp>
#include <sinew/time_integration/explicit_euler.hpp>
#include <sinew/time_integration/implicit_midpoint.hpp>
#include <sinew/time_integration/newmark.hpp>
#include <sinew/time_integration/quasi_static.hpp>

namespace sinew::time_integration {

const char* to_string(StepStatus status)
{
    switch (status) {
    case StepStatus::OK: return "ok";
    case StepStatus::NOT_CONVERGED: return "not_converged";
    case StepStatus::DIVERGED: return "diverged";
    }
    return "unknown";
}

std::vector<std::string> available_integrators()
{
    return {"backward_euler", "bdf2", "newmark", "implicit_midpoint", "quasi_static", "forward_euler",
            "symplectic_euler"};
}

std::unique_ptr<TimeIntegrator> make_integrator(std::string_view name, const IntegratorOptions& options)
{
    if (name == "backward_euler")
        return std::make_unique<BackwardEuler>(options.optimizer, options.initial_guess);
    if (name == "bdf2") return std::make_unique<Bdf2>(options.optimizer);
    if (name == "newmark")
        return std::make_unique<Newmark>(options.optimizer, options.newmark_beta, options.newmark_gamma);
    if (name == "implicit_midpoint") return std::make_unique<ImplicitMidpoint>(options.optimizer);
    if (name == "quasi_static")
        return std::make_unique<QuasiStatic>(options.optimizer, options.load_increments);
    if (name == "forward_euler") return std::make_unique<ExplicitEuler>(ExplicitEuler::Variant::FORWARD);
    if (name == "symplectic_euler")
        return std::make_unique<ExplicitEuler>(ExplicitEuler::Variant::SYMPLECTIC);
    fail("unknown integrator '{}'; available: {}", name, fmt::join(available_integrators(), ", "));
}

bool state_is_sane(const MechanicalSystem& system, const State& state)
{
    return state_within(system, state.q, state.v, 1e3 * system.length_scale);
}

bool accept_if_sane(const MechanicalSystem& system, const State& next, StepReport& report)
{
    if (state_is_sane(system, next)) return true;
    report.status = StepStatus::DIVERGED;
    report.message = "the state became non-finite or ran away";
    report.failed_positions = next.q;
    return false;
}

}  // namespace sinew::time_integration
