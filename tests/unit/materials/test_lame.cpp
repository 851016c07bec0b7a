#include <sinew/materials/lame.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

namespace sinew::materials {
namespace {

// The message of the Error thrown by f, or "" if it did not throw.
template <class Function>
std::string error_message(Function f)
{
    try {
        f();
    } catch (const Error& error) {
        return error.what();
    }
    return "";
}

TEST(Lame, FromYoungPoissonMatchesTheTextbookFormulas)
{
    const Lame lame = lame_from_young_poisson(1e5, 0.3);
    EXPECT_DOUBLE_EQ(lame.mu, 1e5 / 2.6);
    EXPECT_DOUBLE_EQ(lame.lambda, 1e5 * 0.3 / (1.3 * 0.4));
}

TEST(Lame, RoundTrip)
{
    for (double E : {1e3, 2.5e5, 7e9}) {
        for (double nu : {-0.9, -0.2, 0.0, 0.25, 0.45, 0.499}) {
            const YoungPoisson back = young_poisson_from_lame(lame_from_young_poisson(E, nu));
            EXPECT_NEAR(back.young_modulus, E, 1e-12 * E) << "E = " << E << ", nu = " << nu;
            EXPECT_NEAR(back.poisson_ratio, nu, 1e-12) << "E = " << E << ", nu = " << nu;
        }
    }
    const Lame lame{3.0e4, 1.2e5};
    const Lame again = [&] {
        const YoungPoisson yp = young_poisson_from_lame(lame);
        return lame_from_young_poisson(yp.young_modulus, yp.poisson_ratio);
    }();
    EXPECT_NEAR(again.mu, lame.mu, 1e-10 * lame.mu);
    EXPECT_NEAR(again.lambda, lame.lambda, 1e-10 * lame.lambda);
}

TEST(Lame, InvalidYoungPoissonNamesTheParameter)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::string incompressible = error_message([] { lame_from_young_poisson(1e5, 0.5); });
    EXPECT_NE(incompressible.find("poisson_ratio = 0.5 is incompressible"), std::string::npos)
        << incompressible;
    EXPECT_NE(incompressible.find("< 0.5"), std::string::npos) << incompressible;
    for (double nu : {0.7, -1.0, -1.5, nan, inf}) {
        const std::string message = error_message([nu] { lame_from_young_poisson(1e5, nu); });
        EXPECT_NE(message.find("poisson_ratio"), std::string::npos) << nu << ": " << message;
    }
    EXPECT_NE(error_message([] { lame_from_young_poisson(1e5, 0.7); }).find("0.7"),
              std::string::npos);
    for (double E : {0.0, -1e5, nan, inf}) {
        const std::string message = error_message([E] { lame_from_young_poisson(E, 0.3); });
        EXPECT_NE(message.find("young_modulus"), std::string::npos) << E << ": " << message;
    }
}

TEST(Lame, InvalidLameNamesTheParameter)
{
    EXPECT_NE(error_message([] { young_poisson_from_lame({-1.0, 1.0}); }).find("mu = -1"),
              std::string::npos);
    EXPECT_NE(error_message([] { young_poisson_from_lame({3.0, -2.5}); }).find("lambda = -2.5"),
              std::string::npos);
    EXPECT_NE(error_message([] { young_poisson_from_lame({1.0, std::nan("")}); }).find("lambda"),
              std::string::npos);
    EXPECT_EQ(lame_problem(1.0, -0.5), "");  // auxetic but admissible: K = 1/6 > 0
    EXPECT_NE(lame_problem(1.0, -0.7).find("bulk modulus"), std::string::npos);
}

}  // namespace
}  // namespace sinew::materials
