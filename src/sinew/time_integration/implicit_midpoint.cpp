#include <sinew/time_integration/implicit_midpoint.hpp>

#include <algorithm>
#include <chrono>
#include <memory>

#include <sinew/energies/term_view.hpp>

namespace sinew::time_integration {

double TermAtStepEnd::value(const VecX& x) const { return m_term.value(end(x)); }

void TermAtStepEnd::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    m_term.add_gradient(end(x), 2 * weight, gradient);
}

void TermAtStepEnd::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                         const fem::HessianPattern& pattern, std::span<double> values,
                                         materials::PsdProjection projection) const
{
    // One call adds the gradient and the Hessian with one weight: 4w for the Hessian, whose
    // gradient part is then halved.
    VecX part = VecX::Zero(gradient.size());
    m_term.add_gradient_hessian(end(x), 4 * weight, part, pattern, values, projection);
    gradient += 0.5 * part;
}

double TermAtStepEnd::max_step_size(const VecX& x, const VecX& dx) const
{
    return m_term.max_step_size(end(x), 2 * dx);
}

StepReport ImplicitMidpoint::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    VecX q_mid_target = state.q;  // first the positions prescribed at the step's end
    if (system.prescribe) system.prescribe(state.t + h, q_mid_target);
    q_mid_target = 0.5 * (state.q + q_mid_target);

    // Contact and friction act on the step's end: a barrier evaluated at the midpoint keeps the
    // midpoint clear of the obstacles but not the end, 2 x_mid − qₙ, which then stood inside
    // one (an infinite barrier, and no feasible start for the next step); friction there would
    // see half the step's sliding.
    MechanicalSystem at_midpoint = system;
    energies::Potential potential;
    potential.sum_parts_with(system.potential->part_sums());  // spread over processes as the system's
    const auto& terms = system.potential->terms();
    const bool any_at_end =
        std::any_of(terms.begin(), terms.end(), [](const auto& term) { return term->acts_on_step_end(); });
    if (any_at_end) {
        for (const auto& term : terms) {
            if (term->acts_on_step_end())
                potential.add(std::make_unique<TermAtStepEnd>(*term, state.q));
            else
                potential.add(std::make_unique<energies::TermView>(*term));
        }
        at_midpoint.potential = &potential;
        // The feasible start is one for the end, moved to the midpoint.
        if (system.make_feasible_start)
            at_midpoint.make_feasible_start = [&system](VecX& q) {
                VecX end = q;
                system.make_feasible_start(end);
                q = 0.5 * (q + end);
            };
    }

    ImplicitResult result;
    m_solver.solve(at_midpoint, state.q, state.v, 0.5 * h, 1.0, std::move(q_mid_target), state.v, state.q, result,
                   report);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.status == StepStatus::DIVERGED) return report;
    State next{2 * result.x - state.q, 2 * result.v - state.v, state.t + h};
    if (!accept_if_sane(system, next, report)) return report;
    state = std::move(next);
    return report;
}

}  // namespace sinew::time_integration
