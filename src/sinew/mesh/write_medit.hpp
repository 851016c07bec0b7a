#pragma once
/// @file
/// Writer for ASCII MEDIT .mesh files, the inverse of read_medit.

#include <filesystem>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Writes `mesh` as an ASCII MEDIT file: vertices (ref 0), tets with 1-based indices and their
/// region tag as ref. Coordinates are written in the shortest form that reads back to the same
/// double, so read_medit(write_medit(m)) reproduces X, T and region exactly. The file is
/// replaced atomically (write_file_atomically).
/// @param path  destination .mesh file; missing parent folders are created
/// @param mesh  the mesh; region may be empty (written as 0) or have #T entries
/// @throws Error when the file cannot be written
void write_medit(const std::filesystem::path& path, const TetMesh& mesh);

}  // namespace sinew::mesh
