#pragma once
/// @file
/// An 8-bit RGB image and its PNG encoding (libpng), written atomically.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sinew::render {

/// An 8-bit RGB image, rows top to bottom, pixels left to right, 3 bytes per pixel.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  ///< width × height × 3 bytes

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0) {}

    /// Pointer to the 3 bytes of pixel (x, y); (0, 0) is the top-left corner.
    std::uint8_t* pixel(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)); }
    const std::uint8_t* pixel(int x, int y) const
    {
        return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    }
};

/// The PNG file of `image` (8-bit RGB, no interlacing, no time stamp: the same image always
/// gives the same bytes).
std::string encode_png(const Image& image);

/// Writes `image` to `path` as PNG, atomically (write_file_atomically).
/// @throws Error naming the path when it cannot be written
void write_png(const std::filesystem::path& path, const Image& image);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped). For tests and tools.
/// @throws InputError naming the file when it is missing or not such a PNG
Image read_png(const std::filesystem::path& path);

}  // namespace sinew::render
