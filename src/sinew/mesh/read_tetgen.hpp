#pragma once
/// @file
/// Reader for TetGen's .node/.ele pair.

#include <filesystem>
#include <string_view>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Reads a TetGen mesh: the points of `<stem>.node` and the tets of `<stem>.ele`.
///
/// - `.node`: header `<#points> [<dimension = 3> [<#attributes> [<#boundary markers 0|1>]]]`,
///   then `<index> x y z [attributes…] [marker]` per line.
/// - `.ele`: header `<#tets> [<nodes per tet = 4> [<#attributes>]]`, then
///   `<index> n1 n2 n3 n4 [attributes…]`. The first attribute, when present, is TetGen's region
///   attribute (-A) and becomes the region tag; it must be an integer value.
/// - Points are numbered consecutively from the first index in the .node file, 0 or 1; the
///   .ele file refers to them by that numbering. `#` starts a comment.
/// - Second-order tets (10 nodes per tet, TetGen -o2) are an error.
///
/// @param path  the .node or the .ele file; the other one is found beside it
/// @return the mesh with 0-based indices, unvalidated (read_mesh validates)
/// @throws InputError naming the file (.node or .ele), the 1-based line and the problem
TetMesh read_tetgen(const std::filesystem::path& path);

/// Parses a TetGen mesh already in memory, by the rules of read_tetgen.
/// @param node_text, ele_text  the whole contents of the .node and .ele files
/// @param node_source, ele_source  their file names, given in error messages
TetMesh parse_tetgen(std::string_view node_text, const std::filesystem::path& node_source,
                     std::string_view ele_text, const std::filesystem::path& ele_source);

}  // namespace sinew::mesh
