#pragma once
/// @file
/// The log barrier of Incremental Potential Contact (Li et al. 2020, eq. 6):
///     b(d) = −(d − d̂)² ln(d / d̂)  for 0 < d < d̂,   0 for d ≥ d̂,   +∞ for d ≤ 0,
/// C² at d̂, unbounded as d → 0, so a minimizer of any energy plus κ·b never reaches contact.

#include <cmath>
#include <limits>

namespace sinew::contact {

inline double barrier(double d, double dhat)
{
    if (d <= 0) return std::numeric_limits<double>::infinity();
    if (d >= dhat) return 0.0;
    return -(d - dhat) * (d - dhat) * std::log(d / dhat);
}

/// db/dd.
inline double barrier_first_derivative(double d, double dhat)
{
    if (d <= 0 || d >= dhat) return 0.0;
    return (dhat - d) * (2 * std::log(d / dhat) - dhat / d + 1);
}

/// d²b/dd² (positive on (0, d̂)).
inline double barrier_second_derivative(double d, double dhat)
{
    if (d <= 0 || d >= dhat) return 0.0;
    return (dhat / d + 2) * (dhat / d) - 2 * std::log(d / dhat) - 3;
}

}  // namespace sinew::contact
