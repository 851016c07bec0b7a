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

/// Reads a parallel unstructured grid (.pvtu, as `sinew run` writes with
/// output.distributed_frames = "pieces") as one mesh: each <Piece Source="…">, relative to the
/// .pvtu's folder, read with read_vtu, and the pieces joined.
/// - Points: the pieces' `vertex_id` point array numbers them when present (then the mesh is
///   the serial frame, vertex for vertex); else points with the same position and point data,
///   bit for bit, are one vertex, numbered in piece order. `vertex_id` itself is dropped.
/// - Cells: at their `element_id` cell array when present (each id once, 0 … #T − 1; then the
///   serial frame's order), else in piece order. `element_id` is dropped; `rank` stays.
/// @throws InputError naming the .pvtu (and line) when it is malformed or names a missing
///         piece, or a piece when it is bad itself, holds other arrays than the first, or has
///         an element_id out of range or also in another piece
TetMesh read_pvtu(const std::filesystem::path& path, const ReadOptions& options = {});

/// read_pvtu for a .pvtu path, read_vtu otherwise: a run's frame either way.
TetMesh read_vtu_or_pvtu(const std::filesystem::path& path);

/// Parses .vtu text already in memory, by the rules of read_vtu.
TetMesh parse_vtu(std::string_view text, const std::filesystem::path& source,
                  const ReadOptions& options = {});

}  // namespace sinew::mesh
