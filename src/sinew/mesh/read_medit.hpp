#pragma once
/// @file
/// Reader for MEDIT .mesh files (ASCII), the format of libigl, TetGen's -g and many remeshers.

#include <filesystem>
#include <string_view>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Reads the tetrahedra of an ASCII MEDIT .mesh file.
///
/// Understood: `MeshVersionFormatted` (first), `Dimension 3`, `Vertices` (x y z ref per
/// line), `Tetrahedra` (four 1-based vertex indices and a ref per line; the ref becomes the
/// region tag), `End` (optional), `#` comments. Every other section (Triangles, Edges, Corners,
/// Normals, …) is skipped, including empty ones such as "Triangles 0". Sections of other
/// volume cells (Hexahedra, Prisms, Pyramids, TetrahedraP2, …) are an error when non-empty,
/// since dropping them would silently lose part of the body.
///
/// @param path  the .mesh file
/// @return the mesh with 0-based indices, unvalidated (read_mesh validates); every index is
///         already checked to be in range
/// @throws InputError naming the file, the 1-based line and the problem
TetMesh read_medit(const std::filesystem::path& path);

/// Parses the contents of a MEDIT file already in memory, by the rules of read_medit.
/// @param text  the whole file contents
/// @param source  the file name to give in error messages
TetMesh parse_medit(std::string_view text, const std::filesystem::path& source);

}  // namespace sinew::mesh
