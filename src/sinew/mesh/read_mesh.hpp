#pragma once
/// @file
/// The one entry point for loading a tetrahedral mesh from a file, whatever its format.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// The file extensions read_mesh understands, with the format of each, e.g.
/// {".mesh", "MEDIT"}; for help texts and error messages.
std::vector<std::pair<std::string, std::string>> supported_mesh_formats();

/// Reads a tetrahedral mesh, choosing the reader by extension (case-insensitive): .mesh →
/// read_medit, .msh → read_msh, .node or .ele → read_tetgen; then validates it
/// (validate_mesh: reorients negative tets with a warning, rejects degenerate ones).
///
/// @param path  the mesh file
/// @return a mesh satisfying TetMesh's invariants
/// @throws InputError when the file is missing or unreadable, its extension is not one of
///         supported_mesh_formats() (the message lists them), or its contents are invalid
TetMesh read_mesh(const std::filesystem::path& path);

}  // namespace sinew::mesh
