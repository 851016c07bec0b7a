#pragma once
/// @file
/// Wavefront OBJ of a triangle surface (the boundary of the simulated body, for Blender).

#include <filesystem>

#include <sinew/common/types.hpp>

namespace sinew::output {

/// Writes the triangles F over positions x, keeping only the vertices F uses (renumbered in
/// increasing order), atomically.
/// @param x  #V×3 positions;  @param F  #F×3 triangles (outward by the right-hand rule)
void write_obj(const std::filesystem::path& path, const Points& x, const Triangles& F);

}  // namespace sinew::output
