#pragma once
/// @file
/// The state a time integrator advances, and what one step reports.

#include <cstring>
#include <string>

#include <sinew/optimization/report.hpp>
#include <sinew/common/types.hpp>

namespace sinew::time_integration {

/// Positions and velocities at time t (3#V each, interleaved, docs/conventions.md).
struct State {
    VecX q;
    VecX v;
    double t = 0;
};

/// Whether two states are the same, bit for bit: a scheme's test that the state it is given is
/// the one it produced. (A process of a body spread over processes holds NaN in the entries it
/// does not hold, which == never finds equal.)
inline bool same_bits(const State& a, const State& b)
{
    const auto same = [](const VecX& x, const VecX& y) {
        return x.size() == y.size() &&
               (x.size() == 0 || std::memcmp(x.data(), y.data(), static_cast<std::size_t>(x.size()) * sizeof(double)) == 0);
    };
    return a.t == b.t && same(a.q, b.q) && same(a.v, b.v);
}

enum class StepStatus {
    OK,             ///< the step's solve converged (or the scheme is explicit)
    NOT_CONVERGED,  ///< the solve stopped early; the state holds its last iterate
    DIVERGED,       ///< the state became non-finite or ran away; the state is unchanged
};

const char* to_string(StepStatus status);

struct StepReport {
    StepStatus status = StepStatus::OK;
    optimization::MinimizeReport solve;  ///< empty for explicit schemes
    double wall_seconds = 0;
    std::string message;                 ///< why, when status is not OK
    /// The scheme's local error estimate, as an RMS position error over the body size L;
    /// negative when the scheme gives none (first-order schemes, starting steps).
    double error_estimate = -1;
    int substeps = 1;                    ///< steps of h/2ᵏ this step was split into
    /// Full positions where a DIVERGED or NOT_CONVERGED attempt gave up (its last iterate,
    /// possibly non-finite), for the failure diagnostic; empty when the scheme has none.
    VecX failed_positions;

    bool ok() const { return status == StepStatus::OK; }
};

}  // namespace sinew::time_integration
