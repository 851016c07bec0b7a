#include <sinew/render/image.hpp>

#include <fstream>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include "support/paths.hpp"

namespace sinew::render {
namespace {

Image gradient(int w, int h)
{
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            image.pixel(x, y)[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
            image.pixel(x, y)[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
            image.pixel(x, y)[2] = static_cast<std::uint8_t>((x + y) % 256);
        }
    return image;
}

TEST(Png, RoundTripsEveryPixel)
{
    const Image image = gradient(37, 23);
    const std::filesystem::path path = testing::temp_dir("png_round_trip") / "a.png";
    write_png(path, image);
    const Image back = read_png(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgb, image.rgb);
}

TEST(Png, TheSameImageGivesTheSameBytes)
{
    const Image image = gradient(64, 48);
    const std::string a = encode_png(image);
    EXPECT_EQ(a, encode_png(image));
    ASSERT_GT(a.size(), 8u);
    EXPECT_EQ(a.substr(1, 3), "PNG");
}

TEST(Png, ReadingAFileThatIsNoPngNamesIt)
{
    const std::filesystem::path path = testing::temp_dir("png_bad") / "not.png";
    std::ofstream(path) << "hello";
    try {
        (void)read_png(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("not.png"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("PNG"), std::string::npos) << e.what();
    }
}

TEST(Png, ABadImageSizeIsAnError)
{
    Image image(4, 4);
    image.rgb.pop_back();
    EXPECT_THROW((void)encode_png(image), Error);
}

}  // namespace
}  // namespace sinew::render
