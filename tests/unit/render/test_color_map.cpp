#include <sinew/render/color_map.hpp>

#include <gtest/gtest.h>

namespace sinew::render {
namespace {

float luminance(const Color& c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

TEST(ColorMap, SequentialLightnessRisesMonotonically)
{
    float previous = -1;
    for (int i = 0; i <= 100; ++i) {
        const float l = luminance(color_of(ColorMap::SEQUENTIAL, i / 100.0));
        EXPECT_GT(l, previous) << "at t = " << i / 100.0;
        previous = l;
    }
}

TEST(ColorMap, ValuesOutsideTheRangeAreClamped)
{
    EXPECT_EQ(color_of(ColorMap::SEQUENTIAL, -3), color_of(ColorMap::SEQUENTIAL, 0));
    EXPECT_EQ(color_of(ColorMap::SEQUENTIAL, 7), color_of(ColorMap::SEQUENTIAL, 1));
    EXPECT_EQ(color_of(ColorMap::DIVERGING, 2), color_of(ColorMap::DIVERGING, 1));
}

TEST(ColorMap, DivergingIsNeutralInTheMiddle)
{
    const Color c = color_of(ColorMap::DIVERGING, 0.5);
    EXPECT_NEAR(c[0], c[1], 1e-6);
    EXPECT_NEAR(c[1], c[2], 1e-6);
    EXPECT_GT(color_of(ColorMap::DIVERGING, 0)[2], color_of(ColorMap::DIVERGING, 0)[0]);  // blue low
    EXPECT_GT(color_of(ColorMap::DIVERGING, 1)[0], color_of(ColorMap::DIVERGING, 1)[2]);  // red high
}

TEST(ColorMap, CategoricalNeighboursDiffer)
{
    for (int id = -3; id < 12; ++id) EXPECT_NE(color_of(ColorMap::CATEGORICAL, id), color_of(ColorMap::CATEGORICAL, id + 1));
}

}  // namespace
}  // namespace sinew::render
