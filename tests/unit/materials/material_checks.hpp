#pragma once
/// @file
/// Helpers shared by the materials tests: sample deformation gradients, parameter rows, the
/// finite-difference checks of P and ∂²ψ/∂F² (through tests/support/finite_difference.hpp),
/// and the linear-elasticity tensor in the vec(F) convention.

#include <cmath>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/LU>

#include <sinew/common/types.hpp>
#include <sinew/materials/material.hpp>

#include "support/finite_difference.hpp"

namespace sinew::materials::testing {

using sinew::testing::describe;
using sinew::testing::fd_gradient;
using sinew::testing::fd_jacobian;
using sinew::testing::random_deformation_gradient;
using sinew::testing::relative_error;

/// Tolerance of the FD checks (central differences with h = 1e-6).
inline constexpr double FD_TOLERANCE = 1e-6;
inline constexpr double FD_STEP = 1e-6;

/// A deformation gradient to test at, with the seed that made it (for failure messages).
struct Sample {
    unsigned seed;
    bool near_inverted;
    Mat3 F;
};

/// 20 moderately strained F (seeds 1..20) and 40 near-inverted ones (seeds 101..140: one
/// singular value ±0.05). Those with J ≤ 0 are kept only if `with_negative_J`.
inline std::vector<Sample> sample_deformations(bool with_negative_J)
{
    std::vector<Sample> samples;
    for (unsigned seed = 1; seed <= 20; ++seed)
        samples.push_back({seed, false, random_deformation_gradient(seed, 0.3, false)});
    for (unsigned seed = 101; seed <= 140; ++seed) {
        const Mat3 F = random_deformation_gradient(seed, 0.3, true);
        if (F.determinant() > 0.0 || with_negative_J) samples.push_back({seed, true, F});
    }
    return samples;
}

/// A rotation matrix (the strain-free case of the shared random F).
inline Mat3 random_rotation(unsigned seed) { return random_deformation_gradient(seed, 0.0); }

/// A parameter row of `material` from Lamé values that vary with `seed` (μ in [0.5, 2],
/// λ in [0.3, 9.3], all admissible). Parameters that the Lamé mapping leaves at a neutral
/// value (the stiffening rate b of fung; the fibres of holzapfel_gasser_ogden, slack there)
/// are set to seed-dependent values too, so that the checks exercise them.
inline std::vector<double> sample_row(const Material& material, unsigned seed)
{
    const auto fraction = [seed](double step, double offset) {
        return std::fmod(step * seed + offset, 1.0);
    };
    const double mu = 0.5 + 1.5 * fraction(0.618034, 0.0);
    const double lambda = 0.3 + 9.0 * fraction(0.414214, 0.2);
    std::vector<double> row = material.parameters_from_lame(mu, lambda);
    const auto names = material.parameter_names();
    const Vec3 fibre = random_deformation_gradient(seed + 500, 0.0).col(0);
    const Vec3 fibre2 = random_deformation_gradient(seed + 600, 0.0).col(1);
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string_view name = names[i];
        if (name == "b") row[i] = 0.2 + 2.0 * fraction(0.31831, 0.1);
        if (name == "k1") row[i] = mu * (0.5 + 2.0 * fraction(0.707107, 0.3));
        if (name == "k2") row[i] = 0.1 + 3.0 * fraction(0.57735, 0.5);
        if (name == "dispersion") row[i] = 0.3 * fraction(0.223607, 0.0);
        if (name.starts_with("fibre_")) row[i] = 2.0 * fibre[name.back() - 'x'];
        if (name.starts_with("fibre2_")) row[i] = seed % 3 == 0 ? 0.0 : fibre2[name.back() - 'x'];
    }
    if (material.name() == "fung") {  // keep the small-strain bulk modulus λ + 2μ/3 positive
        row[2] = lambda - 2.0 * mu * row[1];
    }
    return row;
}

/// "F = …, row = (…)" for failure messages.
inline std::string describe_input(const Mat3& F, std::span<const double> row)
{
    std::ostringstream out;
    out.precision(17);
    out << "F =\n" << describe(F) << "\nJ = " << F.determinant() << "\nrow = (";
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? ", " : "") << row[i];
    out << ")";
    return out.str();
}

/// ‖vec(P) − FD gradient of ψ‖ relative.
inline double P_error(const Material& material, const Mat3& F, std::span<const double> row)
{
    const auto psi = [&](const VecX& x) { return material.psi(unvec(x), row); };
    const VecX fd = fd_gradient(psi, vec(F), FD_STEP);
    return relative_error(vec(material.P(F, row)), fd);
}

/// ‖∂²ψ/∂F² − FD Jacobian of vec(P)‖ relative.
inline double hessian_error(const Material& material, const Mat3& F,
                            std::span<const double> row)
{
    const auto P = [&](const VecX& x) -> VecX { return vec(material.P(unvec(x), row)); };
    const MatX fd = fd_jacobian(P, vec(F), FD_STEP);
    return relative_error(material.d2psi_dF2(F, row), fd);
}

/// The isotropic linear-elasticity tensor C_ijkl = G(δ_ik δ_jl + δ_il δ_jk) + (K − 2G/3) δ_ij δ_kl
/// as a 9×9 matrix in the vec convention: entry (i + 3j, k + 3l).
inline Mat9 linear_elasticity_tensor(double G, double K)
{
    const auto delta = [](int a, int b) { return a == b ? 1.0 : 0.0; };
    Mat9 C;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                for (int l = 0; l < 3; ++l)
                    C(i + 3 * j, k + 3 * l) =
                        G * (delta(i, k) * delta(j, l) + delta(i, l) * delta(j, k)) +
                        (K - 2.0 * G / 3.0) * delta(i, j) * delta(k, l);
    return C;
}

}  // namespace sinew::materials::testing
