#pragma once
/// @file
/// Writer for Gmsh .msh files (format 2.2, ASCII), the format every mesh tool reads.

#include <filesystem>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Writes `mesh` (optionally on positions `x` instead of its rest positions) as Gmsh 2.2 ASCII:
/// nodes 1…#V, tets 1…#T (element type 4) with their region as physical and elementary tag,
/// and $PhysicalNames for named regions. Coordinates round-trip exactly (shortest form).
/// The file is replaced atomically.
/// @param path  destination .msh file; missing parent folders are created
/// @param mesh  the tets and regions (region may be empty: written as 0)
/// @param x  #V×3 positions to write, or nullptr for mesh.X
/// @throws Error when the file cannot be written
void write_msh(const std::filesystem::path& path, const TetMesh& mesh, const Points* x = nullptr);

}  // namespace sinew::mesh
