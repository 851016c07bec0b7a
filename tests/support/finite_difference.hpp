#pragma once
/// @file
/// The one finite-difference helper every derivative test uses: central differences of a
/// function R^n → R or R^n → R^m, compared to an analytic derivative in a relative norm that
/// is robust when the derivative is near zero.

#include <functional>
#include <string>

#include <sinew/common/types.hpp>

namespace sinew::testing {

/// Central-difference gradient of f at x with step h (per entry).
VecX fd_gradient(const std::function<double(const VecX&)>& f, const VecX& x, double h = 1e-6);

/// Central-difference Jacobian (m×n) of g: R^n → R^m at x.
MatX fd_jacobian(const std::function<VecX(const VecX&)>& g, const VecX& x, double h = 1e-6);

/// ‖a − b‖ / max(‖a‖, ‖b‖, floor): 0 for identical, ~1 for unrelated.
double relative_error(const MatX& a, const MatX& b, double floor = 1e-8);

/// Random 3×3 deformation gradient: rotation × (I + strain) with strain entries of size
/// `strain`; if `near_inverted`, one singular value is pushed to ±0.05 (either sign).
Mat3 random_deformation_gradient(unsigned seed, double strain = 0.3, bool near_inverted = false);

/// Readable dump of a matrix for failure messages.
std::string describe(const MatX& A);

}  // namespace sinew::testing
