#pragma once
/// @file
/// Backtracking line search with the sufficient-decrease (Armijo) test, robust in the
/// round-off regime near a minimum.

#include <sinew/optimization/objective.hpp>
#include <sinew/optimization/settings.hpp>

namespace sinew::optimization {

struct LineSearchResult {
    bool accepted = false;
    double alpha = 0;        ///< accepted step length
    double energy = 0;       ///< E(x + αd)
    int backtracks = 0;
    bool accepted_on_gradient = false;
};

/// Searches along d from x.
/// @param E0  E(x);  @param g  ∇E(x);  @param measure0  stopping measure of g
/// @param d  a descent direction (dᵀg < 0)
/// On acceptance, x_new = x + αd.
/// Round-off: near a minimum E(x + αd) − E(x) falls below what floating point resolves (the
/// elastic energy cancels its O(strain) terms down to O(strain²)). When both the predicted
/// and the observed change are below settings.roundoff_factor·ε·scale, the decision is made
/// on the gradient: the step is accepted if the stopping measure does not increase.
LineSearchResult backtracking_line_search(Objective& objective, const VecX& x, double E0,
                                          const VecX& g, double measure0, const VecX& d,
                                          const LineSearchSettings& settings, VecX& x_new);

}  // namespace sinew::optimization
