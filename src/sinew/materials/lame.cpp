#include <sinew/materials/lame.hpp>

#include <cmath>

#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::materials {

Lame lame_from_young_poisson(double E, double nu)
{
    if (!std::isfinite(E) || !(E > 0.0))
        fail("young_modulus = {} is invalid: it must be finite and > 0 (Pa)", E);
    if (!std::isfinite(nu))
        fail("poisson_ratio = {} is invalid: it must be finite and in (-1, 0.5)", nu);
    if (nu == 0.5)
        fail("poisson_ratio = 0.5 is incompressible; Sinew's compressible models need ν < 0.5");
    if (!(nu > -1.0 && nu < 0.5))
        fail("poisson_ratio = {} is out of range: it must be in (-1, 0.5)", nu);
    return {E / (2.0 * (1.0 + nu)), E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}

YoungPoisson young_poisson_from_lame(const Lame& lame)
{
    if (const std::string problem = lame_problem(lame.mu, lame.lambda); !problem.empty())
        throw Error(problem);
    const double mu = lame.mu;
    const double lambda = lame.lambda;
    // λ + μ > 0 follows from μ > 0 and λ > −2μ/3.
    return {mu * (3.0 * lambda + 2.0 * mu) / (lambda + mu), lambda / (2.0 * (lambda + mu))};
}

std::string lame_problem(double mu, double lambda, const char* mu_name, const char* lambda_name)
{
    if (!std::isfinite(mu)) return fmt::format("{} = {} is not finite", mu_name, mu);
    if (!std::isfinite(lambda)) return fmt::format("{} = {} is not finite", lambda_name, lambda);
    if (!(mu > 0.0))
        return fmt::format("{} = {} must be > 0 (it is the shear modulus)", mu_name, mu);
    const double bulk = lambda + 2.0 * mu / 3.0;
    if (!(bulk > 0.0))
        return fmt::format("{} = {} must be > -2 {} / 3 = {} (bulk modulus {} + 2 {} / 3 = {} "
                           "must be > 0)",
                           lambda_name, lambda, mu_name, -2.0 * mu / 3.0, lambda_name, mu_name,
                           bulk);
    return {};
}

}  // namespace sinew::materials
