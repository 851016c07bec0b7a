#pragma once
/// @file
/// VTK XML UnstructuredGrid (.vtu) of a tet mesh with point and cell fields, binary
/// (base64-encoded, UInt64 block headers) so ParaView and meshio read it exactly and fast.

#include <filesystem>
#include <string>
#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::output {

/// A named field: one value (1 component) or vector (3 components) per point or cell.
struct Field {
    std::string name;
    int components = 1;      ///< 1 or 3 (or 9 for tensors)
    std::vector<double> values;  ///< entries × components, entry-major
};

struct IntField {
    std::string name;
    std::vector<int> values;
};

/// Writes `path` atomically.
/// @param x  #V×3 positions;  @param T  #T×4 tets
/// @param point_fields  each with #V entries;  @param cell_fields, cell_int_fields  #T entries
void write_vtu(const std::filesystem::path& path, const Points& x, const Tets& T,
               const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
               const std::vector<IntField>& cell_int_fields);

/// A ParaView .pvd collection: (time, file relative to the .pvd) per frame. Written atomically.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& frames);

}  // namespace sinew::output
