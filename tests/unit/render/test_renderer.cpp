#include <sinew/render/renderer.hpp>

#include <algorithm>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/render/text.hpp>

#include "render_fixture.hpp"

namespace sinew::render {
namespace {

constexpr int W = 320;
constexpr int H = 180;

bool saturated(const std::uint8_t* p)
{
    return *std::max_element(p, p + 3) - *std::min_element(p, p + 3) > 40;
}

/// The beam [0, 1] × [0, 0.2] × [0, 0.2], coloured by x from 0 to 1.
struct Beam {
    Surface surface = testing::box_surface(Vec3(0, 0, 0), Vec3(1, 0.2, 0.2));
    View view;
    ColorScale scale;
    Beam()
    {
        surface.values = surface.x.col(0);
        view = view_of_box(Vec3(0, 0, 0), Vec3(1, 0.2, 0.2), double(W) / H, Vec3::UnitY());
        scale.min = 0;
        scale.max = 1;
        scale.label = "x (m)";
    }
};

/// The horizontal extent of the colour bar, as draw_color_bar lays it out.
std::pair<int, int> bar_columns(int width, int height)
{
    const int unit = std::max(1, height / 360);
    const int x0 = width - 12 * unit - 20 * unit - text_width("-0.000e+00", unit);
    return {x0, x0 + 12 * unit};
}

TEST(Renderer, TheBodyFillsTheMiddleOfTheImage)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    const Image image = renderer->render(beam.surface, beam.view, beam.scale);
    ASSERT_EQ(image.width, W);
    ASSERT_EQ(image.height, H);
    const int bar_left = bar_columns(W, H).first - 4;
    int count = 0, x_min = W, x_max = 0, y_min = H, y_max = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < bar_left; ++x)
            if (saturated(image.pixel(x, y))) {
                ++count;
                x_min = std::min(x_min, x);
                x_max = std::max(x_max, x);
                y_min = std::min(y_min, y);
                y_max = std::max(y_max, y);
            }
    // A 5:1 beam framed with a margin covers a good part of the picture, centred.
    EXPECT_GT(count, W * H / 20) << "body pixels";
    EXPECT_NEAR(0.5 * (x_min + x_max), W / 2.0, 0.15 * W);
    EXPECT_NEAR(0.5 * (y_min + y_max), H / 2.0, 0.2 * H);
    EXPECT_GT(x_max - x_min, 0.4 * W) << "the long axis spans much of the width";
    // The low-x end is dark blue, the high-x end yellow: the field reaches the image.
    const Color low = color_of(ColorMap::SEQUENTIAL, 0), high = color_of(ColorMap::SEQUENTIAL, 1);
    bool found_low = false, found_high = false;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < bar_left; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            found_high = found_high || (p[0] > 150 && p[1] > 140 && p[2] < 90);
            found_low = found_low || (p[2] > p[1] + 20 && p[0] > p[1] && saturated(p));
        }
    EXPECT_TRUE(found_low) << "no pixel of the map's low end (" << low[0] << ", " << low[1] << ", " << low[2] << ")";
    EXPECT_TRUE(found_high) << "no pixel of the map's high end (" << high[0] << ", " << high[1] << ", " << high[2] << ")";
}

TEST(Renderer, DrawsAColourBarFromLowAtTheBottomToHighAtTheTop)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    const Image image = renderer->render(beam.surface, beam.view, beam.scale);
    const auto [x0, x1] = bar_columns(W, H);
    const int x = (x0 + x1) / 2;
    const int top = (H - H / 2) / 2, bottom = top + H / 2 - 1;
    for (const int y : {top + 1, bottom - 1, (top + bottom) / 2}) {
        const Color c = color_of(ColorMap::SEQUENTIAL, 1.0 - (y - top + 0.5) / (H / 2));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(image.pixel(x, y)[k], 255 * c[static_cast<std::size_t>(k)], 8) << "y " << y << " channel " << k;
    }
    // Labels: dark text pixels to the right of the bar.
    int ink = 0;
    for (int y = top - 10; y <= bottom + 10; ++y)
        for (int px = x1 + 2; px < W; ++px) ink += image.pixel(px, y)[0] < 100;
    EXPECT_GT(ink, 20);

    ColorScale no_bar = beam.scale;
    no_bar.show_bar = false;
    const Image plain = renderer->render(beam.surface, beam.view, no_bar);
    // The bar and its labels are all that differ, at the right edge.
    int differing = 0;
    for (int y = 0; y < H; ++y)
        for (int px = 0; px < W; ++px)
            if (!std::equal(plain.pixel(px, y), plain.pixel(px, y) + 3, image.pixel(px, y))) {
                ++differing;
                EXPECT_GE(px, x0 - 2) << "at y " << y;
            }
    EXPECT_GT(differing, 12 * H / 2);
}

TEST(Renderer, TheGroundShowsAShadow)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    const Image image = renderer->render(beam.surface, beam.view, beam.scale);
    const std::uint8_t* corner = image.pixel(1, 1);  // background
    int shadowed = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < bar_columns(W, H).first - 4; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            if (!saturated(p) && p[1] + 25 < corner[1]) ++shadowed;
        }
    EXPECT_GT(shadowed, 100) << "grey pixels clearly darker than the background";
}

TEST(Renderer, TheSameInputGivesTheSameBytes)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    const Image a = renderer->render(beam.surface, beam.view, beam.scale);
    const Image b = renderer->render(beam.surface, beam.view, beam.scale);
    EXPECT_TRUE(a.rgb == b.rgb) << "two renders of one surface differ";
    std::string reason;
    const auto other = testing::try_renderer(W, H, reason);
    ASSERT_TRUE(other) << reason;
    EXPECT_TRUE(other->render(beam.surface, beam.view, beam.scale).rgb == a.rgb) << "a second renderer differs";
    EXPECT_EQ(encode_png(a), encode_png(b));
}

TEST(Renderer, PerFaceCategoriesShowDistinctColours)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    beam.surface.location = FieldLocation::FACE;
    beam.surface.values = VecX::Zero(beam.surface.F.rows());
    for (Eigen::Index f = 0; f < beam.surface.F.rows(); f += 2) beam.surface.values[f] = 3;
    beam.scale.map = ColorMap::CATEGORICAL;
    beam.scale.categories = {0, 3};
    const Image image = renderer->render(beam.surface, beam.view, beam.scale);
    // Pixels near each category's colour (shading darkens them, so compare hue by channel order).
    auto near_hue = [](const std::uint8_t* p, const Color& c) {
        int order_p = (p[0] > p[1]) + 2 * (p[1] > p[2]) + 4 * (p[0] > p[2]);
        int order_c = (c[0] > c[1]) + 2 * (c[1] > c[2]) + 4 * (c[0] > c[2]);
        return saturated(p) && order_p == order_c;
    };
    int first = 0, second = 0;
    const int bar_left = bar_columns(W, H).first - 4;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < bar_left; ++x) {
            first += near_hue(image.pixel(x, y), color_of(ColorMap::CATEGORICAL, 0));
            second += near_hue(image.pixel(x, y), color_of(ColorMap::CATEGORICAL, 3));
        }
    EXPECT_GT(first, 100);
    EXPECT_GT(second, 100);
}

TEST(Renderer, AFieldOfTheWrongSizeIsAnError)
{
    SINEW_REQUIRE_RENDERER(renderer, W, H);
    Beam beam;
    beam.surface.values = VecX::Zero(5);
    EXPECT_THROW((void)renderer->render(beam.surface, beam.view, beam.scale), Error);
    beam.surface.values.resize(0);
    beam.surface.F(0, 0) = 99;
    EXPECT_THROW((void)renderer->render(beam.surface, beam.view, beam.scale), Error);
}

TEST(Renderer, CornerNormalsAreSmoothOnCurvesAndKeepABoxsEdges)
{
    const Surface box = testing::box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const Points n = corner_normals(box.x, box.F);
    for (Eigen::Index f = 0; f < box.F.rows(); ++f) {
        const Vec3 a = box.x.row(box.F(f, 0)), b = box.x.row(box.F(f, 1)), c = box.x.row(box.F(f, 2));
        const Vec3 face = (b - a).cross(c - a).normalized();
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(n.row(3 * f + k).dot(face), 1.0, 1e-12) << "face " << f;
    }
    // A gentle fold (10°) is smoothed: the corner normals on the fold line agree.
    Points x(4, 3);
    x << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0.18;
    Triangles F(2, 3);
    F << 0, 1, 2, 1, 0, 3;
    const Points m = corner_normals(x, F);
    EXPECT_NEAR((m.row(0) - m.row(4)).norm(), 0, 1e-12);  // vertex 0 in both triangles
}

TEST(Renderer, ABadSizeIsAnError)
{
    EXPECT_THROW(Renderer(4, 4000), Error);
}

}  // namespace
}  // namespace sinew::render
