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

/// One data array of a .vtu as a parallel file (.pvtu) declares it: its VTK type, name and
/// component count.
struct ArrayInfo {
    std::string type;  ///< "Float64" or "Int32", as write_vtu writes the field
    std::string name;
    int components = 1;
};

/// The arrays write_vtu writes for these fields: point arrays, then cell arrays (the Float64
/// cell fields, then the Int32 ones), each in the given order. Values are not looked at.
struct VtuArrays {
    std::vector<ArrayInfo> point;
    std::vector<ArrayInfo> cell;
};
VtuArrays vtu_arrays(const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
                     const std::vector<IntField>& cell_int_fields);

/// Writes a parallel unstructured grid (.pvtu) atomically: the arrays every piece holds
/// (PPoints, PPointData, PCellData) and one Piece per file. ParaView loads the pieces
/// together as one dataset.
/// @param path  the .pvtu;  @param arrays  what each piece holds (vtu_arrays of its fields)
/// @param pieces  the piece .vtu files, relative to the .pvtu's folder (forward slashes)
/// @throws Error when a piece path is empty, absolute, or holds a character that XML would
///         need to escape (", &, <, >)
void write_pvtu(const std::filesystem::path& path, const VtuArrays& arrays, const std::vector<std::string>& pieces);

/// A ParaView .pvd collection: (time, file relative to the .pvd) per frame. Written atomically.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& frames);

}  // namespace sinew::output
