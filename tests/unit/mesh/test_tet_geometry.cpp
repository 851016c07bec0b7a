#include <sinew/mesh/tet_geometry.hpp>

#include <cmath>

#include <gtest/gtest.h>

namespace sinew::mesh {
namespace {

TEST(TetGeometry, SignedVolumeOfTheCornerTet)
{
    const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    EXPECT_DOUBLE_EQ(signed_volume(o, x, y, z), 1.0 / 6.0);
    EXPECT_DOUBLE_EQ(signed_volume(o, y, x, z), -1.0 / 6.0) << "swapping two vertices flips it";
    EXPECT_DOUBLE_EQ(mean_edge_length(o, x, y, z), (3 + 3 * std::sqrt(2.0)) / 6);
}

TEST(TetGeometry, MeanRatioIsOneForARegularTetAndScaleInvariant)
{
    const Vec3 a(1, 1, 1), b(-1, 1, -1), c(1, -1, -1), d(-1, -1, 1);
    ASSERT_GT(signed_volume(a, b, c, d), 0);
    EXPECT_NEAR(mean_ratio(a, b, c, d), 1.0, 1e-14);
    EXPECT_NEAR(mean_ratio(1e-4 * a, 1e-4 * b, 1e-4 * c, 1e-4 * d), 1.0, 1e-12);
    EXPECT_NEAR(mean_ratio(b, a, c, d), -1.0, 1e-14) << "inverted tets score negative";

    // Kuhn tet of a unit cube: edges 1, 1, 1, √2, √2, √3, so Σℓ² = 10 and V = 1/6.
    const Vec3 o(0, 0, 0), x(1, 0, 0), xy(1, 1, 0), xyz(1, 1, 1);
    EXPECT_NEAR(mean_ratio(o, x, xy, xyz), 12 * std::cbrt(0.25) / 10, 1e-14);

    EXPECT_NEAR(mean_ratio(a, b, c, 0.5 * (a + b)), 0.0, 1e-14) << "flat";
    EXPECT_EQ(mean_ratio(a, a, a, a), 0.0);
}

}  // namespace
}  // namespace sinew::mesh
