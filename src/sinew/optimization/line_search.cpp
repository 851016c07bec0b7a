#include <sinew/optimization/line_search.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sinew::optimization {

LineSearchResult backtracking_line_search(Objective& objective, const VecX& x, double E0,
                                          const VecX& g, double measure0, const VecX& d,
                                          const LineSearchSettings& settings, VecX& x_new)
{
    LineSearchResult result;
    const double slope = objective.dot(d, g);
    double alpha = std::min(settings.alpha_max, objective.max_step_size(x, d));
    const double roundoff = settings.roundoff_factor * std::numeric_limits<double>::epsilon() *
                            objective.value_scale(x, E0);
    VecX g_new;
    while (alpha >= settings.alpha_min) {
        x_new = x + alpha * d;
        const double E = objective.value(x_new);
        if (std::isfinite(E)) {
            // When neither the predicted nor the observed change of E rises above round-off,
            // the Armijo test would only read noise: decide on the gradient instead.
            if (std::abs(alpha * slope) <= roundoff && std::abs(E - E0) <= roundoff) {
                objective.gradient(x_new, g_new);
                if (objective.stopping_measure(x_new, g_new) <= measure0) {
                    result = {true, alpha, E, result.backtracks, true};
                    return result;
                }
            } else if (E <= E0 + settings.sufficient_decrease * alpha * slope) {
                result = {true, alpha, E, result.backtracks, false};
                return result;
            }
        }
        alpha *= settings.shrink;
        ++result.backtracks;
    }
    result.accepted = false;
    return result;
}

}  // namespace sinew::optimization
