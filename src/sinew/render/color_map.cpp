#include <sinew/render/color_map.hpp>

#include <algorithm>
#include <cmath>

namespace sinew::render {
namespace {

/// Piecewise-linear interpolation between evenly spaced stops.
template <std::size_t N>
Color interpolate(const std::array<Color, N>& stops, double t)
{
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    const double s = t * static_cast<double>(N - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(s), N - 2);
    const auto w = static_cast<float>(s - static_cast<double>(i));
    Color c{};
    for (int k = 0; k < 3; ++k) c[k] = (1 - w) * stops[i][k] + w * stops[i + 1][k];
    return c;
}

// Stops sampled along a viridis-like ramp: lightness rises monotonically, hue turns from
// blue through green to yellow, so the order reads the same in grey scale.
constexpr std::array<Color, 9> SEQUENTIAL_STOPS = {{{0.267f, 0.005f, 0.329f},
                                                    {0.283f, 0.141f, 0.458f},
                                                    {0.254f, 0.265f, 0.530f},
                                                    {0.207f, 0.372f, 0.553f},
                                                    {0.164f, 0.471f, 0.558f},
                                                    {0.128f, 0.567f, 0.551f},
                                                    {0.135f, 0.659f, 0.518f},
                                                    {0.478f, 0.821f, 0.318f},
                                                    {0.993f, 0.906f, 0.144f}}};

constexpr std::array<Color, 5> DIVERGING_STOPS = {{{0.230f, 0.299f, 0.754f},
                                                   {0.552f, 0.690f, 0.996f},
                                                   {0.865f, 0.865f, 0.865f},
                                                   {0.958f, 0.604f, 0.482f},
                                                   {0.706f, 0.016f, 0.150f}}};

// Ten distinct, moderately saturated colours that stay apart under shading.
constexpr std::array<Color, 10> CATEGORICAL_COLORS = {{{0.122f, 0.467f, 0.706f},
                                                       {1.000f, 0.498f, 0.055f},
                                                       {0.173f, 0.627f, 0.173f},
                                                       {0.839f, 0.153f, 0.157f},
                                                       {0.580f, 0.404f, 0.741f},
                                                       {0.549f, 0.337f, 0.294f},
                                                       {0.890f, 0.467f, 0.761f},
                                                       {0.498f, 0.498f, 0.498f},
                                                       {0.737f, 0.741f, 0.133f},
                                                       {0.090f, 0.745f, 0.812f}}};

}  // namespace

Color color_of(ColorMap map, double t)
{
    switch (map) {
    case ColorMap::SEQUENTIAL: return interpolate(SEQUENTIAL_STOPS, t);
    case ColorMap::DIVERGING: return interpolate(DIVERGING_STOPS, t);
    case ColorMap::CATEGORICAL: {
        const long id = std::isfinite(t) ? std::lround(t) : 0;
        const long n = static_cast<long>(CATEGORICAL_COLORS.size());
        return CATEGORICAL_COLORS[static_cast<std::size_t>(((id % n) + n) % n)];
    }
    }
    return {0.5f, 0.5f, 0.5f};
}

std::string to_string(ColorMap map)
{
    switch (map) {
    case ColorMap::SEQUENTIAL: return "sequential";
    case ColorMap::DIVERGING: return "diverging";
    case ColorMap::CATEGORICAL: return "categorical";
    }
    return "?";
}

}  // namespace sinew::render
