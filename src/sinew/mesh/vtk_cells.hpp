#pragma once
/// @file
/// What the legacy and XML VTK readers share: turning VTK cells and cell arrays into a linear
/// tet mesh. Internal to the mesh module (namespace detail).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sinew/mesh/read_options.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh::detail {

/// Cells as VTK stores them: cell c has vertices connectivity[offsets[c] … offsets[c + 1]).
struct VtkCells {
    std::vector<std::int64_t> offsets;       ///< #cells + 1, offsets[0] = 0, non-decreasing
    std::vector<std::int64_t> connectivity;  ///< vertex indices (0-based)
    std::vector<std::int64_t> types;         ///< #cells VTK cell types
};

/// A data array: `components` values per entry, entry-major.
struct VtkArray {
    std::string name;
    int components = 1;
    std::vector<double> values;
};

/// Builds the tet mesh: tetra (10) kept, quadratic tetra (24) → corner tet when
/// options.corner_tets (then unused vertices are dropped), 0–2-D cells skipped, any other cell
/// type an error naming the first such cell; one-component cell arrays (restricted to the kept
/// tets) → cell_data; region from options.region_array (or the first conventional name).
/// Throws InputError(source, 0, …) naming the cell at fault.
TetMesh tets_from_vtk(const std::filesystem::path& source, Points X, const VtkCells& cells,
                      const std::vector<VtkArray>& cell_arrays, const ReadOptions& options);

}  // namespace sinew::mesh::detail
