#pragma once
/// @file
/// Readers for VTK unstructured grids: the legacy format (.vtk, ASCII or binary) and the XML
/// format (.vtu: ascii, base64 binary, zlib-compressed, appended raw or base64 data).

#include <filesystem>
#include <string_view>

#include <sinew/mesh/read_options.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Reads the tetrahedra of a legacy VTK file (versions 2.0 to 5.1, ASCII or BINARY; binary data
/// is big-endian, as the format specifies).
///
/// - DATASET must be UNSTRUCTURED_GRID. Cells of type 10 (tetra) are kept; 0-, 1- and 2-D cells
///   are skipped; type 24 (quadratic tetra) becomes its corner tet when options.corner_tets,
///   else it is an error; any other 3-D cell (hexahedra, wedges, …) is an error naming it.
/// - CELL_DATA: every one-component SCALARS or FIELD array goes to TetMesh::cell_data (restricted
///   to the kept tets); the region tags come from the array options.region_array names.
///   POINT_DATA and dataset FIELD blocks are skipped.
///
/// @return the mesh with 0-based indices, unvalidated (read_mesh validates)
/// @throws InputError naming the file, line (or byte offset in binary data) and the problem
TetMesh read_vtk(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses legacy VTK text already in memory (any bytes), by the rules of read_vtk.
TetMesh parse_vtk(std::string_view text, const std::filesystem::path& source,
                  const ReadOptions& options = {});

/// Reads the tetrahedra of a VTK XML UnstructuredGrid (.vtu) file: the first Piece; DataArrays
/// in format ascii, binary (base64, UInt32 or UInt64 headers, either byte order) or appended
/// (raw or base64), optionally compressed with vtkZLibDataCompressor. Cells and cell data are
/// treated as by read_vtk.
/// @throws InputError naming the file, line (or byte offset in appended data) and the problem,
///         e.g. bad base64, a zlib block that does not inflate, counts that do not match
TetMesh read_vtu(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses .vtu text already in memory, by the rules of read_vtu.
TetMesh parse_vtu(std::string_view text, const std::filesystem::path& source,
                  const ReadOptions& options = {});

}  // namespace sinew::mesh
