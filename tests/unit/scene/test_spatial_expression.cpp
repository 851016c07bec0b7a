#include <sinew/scene/spatial_expression.hpp>

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

namespace sinew::scene {
namespace {

TEST(SpatialExpression, EvaluatesOfThePoint)
{
    const SpatialExpression smooth("1e5 * (1 + x^2) + 10 * sin(_pi * y) - z");
    EXPECT_DOUBLE_EQ(smooth(Vec3(2.0, 0.5, 3.0)), 1e5 * 5 + 10 - 3);
    const SpatialExpression inclusion("(x-0.5)^2 + y^2 + z^2 < 0.04 ? 1e6 : 1e5");
    EXPECT_EQ(inclusion(Vec3(0.5, 0.1, 0.0)), 1e6);
    EXPECT_EQ(inclusion(Vec3(0.0, 0.0, 0.0)), 1e5);
}

TEST(SpatialExpression, SurvivesAMoveWithItsVariables)
{
    SpatialExpression original("x + 2*y + 3*z");
    SpatialExpression moved = std::move(original);
    EXPECT_EQ(moved(Vec3(1, 1, 1)), 6.0);
}

TEST(SpatialExpression, SyntaxErrorsAndUnknownNamesAreErrorsQuotingTheExpression)
{
    for (const std::string text : {"1e5 * (1 + x", "youngs * x", "x +* 2", ""}) {
        try {
            (void)SpatialExpression(text);
            FAIL() << text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("expression '" + text + "'"), std::string::npos) << e.what();
        }
    }
}

TEST(SpatialExpression, NonFiniteValuesAreReturnedForTheCallerToCheck)
{
    EXPECT_FALSE(std::isfinite(SpatialExpression("1/x")(Vec3::Zero())));
}

}  // namespace
}  // namespace sinew::scene
