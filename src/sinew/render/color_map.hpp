#pragma once
/// @file
/// Colour maps for scalar fields on a surface.

#include <array>
#include <string>

namespace sinew::render {

/// How values become colours.
enum class ColorMap {
    SEQUENTIAL,   ///< perceptually ordered dark blue → green → yellow (magnitudes, energy density)
    DIVERGING,    ///< blue → white → red around the middle of the range (J around 1)
    CATEGORICAL,  ///< distinct colours for integer ids (regions, materials)
};

/// An RGB colour, components in [0, 1].
using Color = std::array<float, 3>;

/// The colour of `t` under `map`.
/// @param t  SEQUENTIAL, DIVERGING: position in the range, clamped to [0, 1];
///           CATEGORICAL: the id (rounded; any integer, negative ones too)
Color color_of(ColorMap map, double t);

/// "sequential", "diverging" or "categorical".
std::string to_string(ColorMap map);

}  // namespace sinew::render
