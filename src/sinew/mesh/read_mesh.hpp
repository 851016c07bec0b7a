#pragma once
/// @file
/// The one entry point for loading a tetrahedral mesh from a file, whatever its format.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <sinew/mesh/read_options.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// The file extensions read_mesh understands, with the format of each, e.g.
/// {".mesh", "MEDIT"}; for help texts and error messages.
std::vector<std::pair<std::string, std::string>> supported_mesh_formats();

/// Reads a tetrahedral mesh, choosing the reader by extension (case-insensitive): .mesh →
/// read_medit, .msh → read_msh, .node or .ele → read_tetgen, .vtk → read_vtk, .vtu →
/// read_vtu; surface files (.obj, .off, .stl, .ply) are read with read_surface and filled with
/// tets by tetrahedralize (through options.cache_directory when set). Then it validates the
/// mesh (validate_mesh: reorients negative tets with a warning, rejects degenerate ones).
///
/// @param path  the mesh file
/// @param options  quadratic cells, VTK region array, surface welding and meshing, cache
/// @return a mesh satisfying TetMesh's invariants
/// @throws InputError when the file is missing or unreadable, its extension is not one of
///         supported_mesh_formats() (the message lists them), or its contents are invalid
TetMesh read_mesh(const std::filesystem::path& path, const ReadOptions& options);
/// read_mesh(path, ReadOptions{}).
TetMesh read_mesh(const std::filesystem::path& path);

/// The file a tetrahedralization of `surface_file` with `options` is cached in, inside
/// options.cache_directory: named after the surface and a hash of its contents and of the
/// options, so that editing either remeshes.
std::filesystem::path tetrahedralization_cache_file(const std::filesystem::path& surface_file,
                                                    const ReadOptions& options);

}  // namespace sinew::mesh
