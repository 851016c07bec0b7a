#pragma once
/// @file
/// Reader for Gmsh .msh files: format 2.2 and 4.1, ASCII and binary.

#include <filesystem>
#include <string_view>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Reads the linear tetrahedra of a Gmsh .msh file, format 2.2 or 4.1, ASCII or binary.
///
/// - Binary files must use data size 8; their endianness is taken from the check integer in
///   $MeshFormat, so big-endian files are read too.
/// - Vertices are the nodes of $Nodes ordered by node tag (so the four encodings of one mesh
///   give the same X); tags need not be contiguous. Nodes used by no tet are kept.
/// - Tets are the elements of type 4, ordered by element tag. Points, lines, triangles and
///   quadrangles are skipped. Any other 3-D element (second-order tets such as type 11,
///   hexahedra, prisms, pyramids) is an error naming its type: dropping it would silently lose
///   part of the body.
/// - Region of a tet: its physical tag (2.2: the first tag of the element; 4.1: the first
///   physical tag of its volume entity in $Entities); 0 when there is none.
/// - region_names: the 3-D groups of $PhysicalNames (2-D names are boundary groups, whose tags
///   may collide with region tags, so they are not mixed in).
/// - Unknown sections ($Comments, $NodeData, $Periodic, …) are skipped. Partitioned meshes
///   ($PartitionedEntities) and formats 1.0, 4.0 are errors saying so.
///
/// @param path  the .msh file
/// @return the mesh with 0-based indices, unvalidated (read_mesh validates)
/// @throws InputError naming the file, the 1-based line (0 inside binary data) and the problem
TetMesh read_msh(const std::filesystem::path& path);

/// Parses the contents of a .msh file already in memory, by the rules of read_msh.
/// @param text  the whole file contents (binary files included: any bytes)
/// @param source  the file name to give in error messages
TetMesh parse_msh(std::string_view text, const std::filesystem::path& source);

}  // namespace sinew::mesh
