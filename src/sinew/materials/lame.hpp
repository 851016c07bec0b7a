#pragma once
/// @file
/// Lamé parameters and their conversion from and to Young's modulus and Poisson's ratio (for
/// isotropic linear elasticity; every model's parameters_from_lame() starts from them):
///     mu = E / (2(1 + nu)),            lambda = E nu / ((1 + nu)(1 − 2 nu))
///     E  = mu (3 lambda + 2 mu) / (lambda + mu),   nu = lambda / (2 (lambda + mu))
/// Shear modulus G = mu, bulk modulus K = lambda + 2 mu / 3 = E / (3(1 − 2 nu)).

#include <string>

namespace sinew::materials {

/// Lamé parameters of isotropic linear elasticity, in Pa.
struct Lame {
    double mu;      ///< shear modulus μ (second Lamé parameter)
    double lambda;  ///< first Lamé parameter λ
};

/// Young's modulus and Poisson's ratio.
struct YoungPoisson {
    double young_modulus;   ///< E, in Pa
    double poisson_ratio;   ///< ν, dimensionless
};

/// Lamé parameters of (E, ν).
/// @param E   Young's modulus in Pa; must be finite and > 0
/// @param nu  Poisson's ratio; must be finite and in (−1, 0.5). ν = 0.5 is incompressible,
///            which Sinew's compressible models cannot represent.
/// @throws Error naming the parameter (young_modulus or poisson_ratio) and its value otherwise.
Lame lame_from_young_poisson(double E, double nu);

/// (E, ν) of Lamé parameters; the inverse of lame_from_young_poisson().
/// @param lame  mu finite and > 0; lambda finite with bulk modulus lambda + 2 mu / 3 > 0
/// @throws Error naming the parameter (mu or lambda) and its value otherwise.
YoungPoisson young_poisson_from_lame(const Lame& lame);

/// Empty if (mu, lambda) are finite with shear modulus mu > 0 and bulk modulus
/// lambda + 2 mu / 3 > 0; else a message naming the bad parameter and its value.
/// @param mu_name, lambda_name  how the two parameters are called in the message
std::string lame_problem(double mu, double lambda, const char* mu_name = "mu",
                         const char* lambda_name = "lambda");

}  // namespace sinew::materials
