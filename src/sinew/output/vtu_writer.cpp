#include <sinew/output/vtu_writer.hpp>

#include <cstdint>
#include <cstring>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::output {
namespace {

constexpr char BASE64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void append_base64(std::string& out, const std::uint8_t* data, std::size_t size)
{
    std::size_t i = 0;
    for (; i + 2 < size; i += 3) {
        const std::uint32_t v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
        out += BASE64[(v >> 18) & 63];
        out += BASE64[(v >> 12) & 63];
        out += BASE64[(v >> 6) & 63];
        out += BASE64[v & 63];
    }
    if (i < size) {
        std::uint32_t v = data[i] << 16;
        if (i + 1 < size) v |= data[i + 1] << 8;
        out += BASE64[(v >> 18) & 63];
        out += BASE64[(v >> 12) & 63];
        out += (i + 1 < size) ? BASE64[(v >> 6) & 63] : '=';
        out += '=';
    }
}

/// One binary DataArray: a UInt64 byte count followed by the raw little-endian values, the
/// whole block base64-encoded (VTK's "binary" format with header_type="UInt64").
template <typename T>
void append_array(std::string& out, const char* vtk_type, const std::string& name, int components,
                  const T* values, std::size_t count)
{
    out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">\n          ",
                       vtk_type, name, components);
    const std::uint64_t bytes = count * sizeof(T);
    std::string block(sizeof(bytes) + bytes, '\0');
    std::memcpy(block.data(), &bytes, sizeof(bytes));
    if (bytes > 0) std::memcpy(block.data() + sizeof(bytes), values, bytes);
    append_base64(out, reinterpret_cast<const std::uint8_t*>(block.data()), block.size());
    out += "\n        </DataArray>\n";
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const Points& x, const Tets& T,
               const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
               const std::vector<IntField>& cell_int_fields)
{
    const std::size_t nv = static_cast<std::size_t>(x.rows());
    const std::size_t nt = static_cast<std::size_t>(T.rows());
    for (const Field& f : point_fields)
        if (f.values.size() != nv * f.components) fail("vtu field '{}' has the wrong size", f.name);
    for (const Field& f : cell_fields)
        if (f.values.size() != nt * f.components) fail("vtu field '{}' has the wrong size", f.name);
    for (const IntField& f : cell_int_fields)
        if (f.values.size() != nt) fail("vtu field '{}' has the wrong size", f.name);

    std::string out;
    out.reserve(64 * (nv + nt) + 1024);
    out += "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
           "  <UnstructuredGrid>\n";
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", nv, nt);
    out += "      <Points>\n";
    append_array(out, "Float64", "Points", 3, x.data(), 3 * nv);
    out += "      </Points>\n      <Cells>\n";
    std::vector<std::int64_t> connectivity(T.data(), T.data() + 4 * nt);
    std::vector<std::int64_t> offsets(nt);
    for (std::size_t e = 0; e < nt; ++e) offsets[e] = static_cast<std::int64_t>(4 * (e + 1));
    const std::vector<std::uint8_t> types(nt, 10);  // VTK_TETRA
    append_array(out, "Int64", "connectivity", 1, connectivity.data(), connectivity.size());
    append_array(out, "Int64", "offsets", 1, offsets.data(), offsets.size());
    append_array(out, "UInt8", "types", 1, types.data(), types.size());
    out += "      </Cells>\n      <PointData>\n";
    for (const Field& f : point_fields)
        append_array(out, "Float64", f.name, f.components, f.values.data(), f.values.size());
    out += "      </PointData>\n      <CellData>\n";
    for (const Field& f : cell_fields)
        append_array(out, "Float64", f.name, f.components, f.values.data(), f.values.size());
    for (const IntField& f : cell_int_fields) {
        const std::vector<std::int32_t> values(f.values.begin(), f.values.end());
        append_array(out, "Int32", f.name, 1, values.data(), values.size());
    }
    out += "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomically(path, out);
}

VtuArrays vtu_arrays(const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
                     const std::vector<IntField>& cell_int_fields)
{
    VtuArrays arrays;
    for (const Field& f : point_fields) arrays.point.push_back({"Float64", f.name, f.components});
    for (const Field& f : cell_fields) arrays.cell.push_back({"Float64", f.name, f.components});
    for (const IntField& f : cell_int_fields) arrays.cell.push_back({"Int32", f.name, 1});
    return arrays;
}

void write_pvtu(const std::filesystem::path& path, const VtuArrays& arrays, const std::vector<std::string>& pieces)
{
    for (const std::string& piece : pieces) {
        if (piece.empty() || piece.front() == '/' || std::filesystem::path(piece).is_absolute())
            fail("{}: piece '{}' must be a path relative to the .pvtu's folder", path.string(), piece);
        if (piece.find_first_of("\"&<>") != std::string::npos)
            fail("{}: piece '{}' holds a character XML would need escaped", path.string(), piece);
    }
    auto declare = [](std::string& out, const ArrayInfo& a) {
        out += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n", a.type, a.name,
                           a.components);
    };
    std::string out = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                      "header_type=\"UInt64\">\n"
                      "  <PUnstructuredGrid GhostLevel=\"0\">\n"
                      "    <PPoints>\n";
    declare(out, {"Float64", "Points", 3});
    out += "    </PPoints>\n    <PPointData>\n";
    for (const ArrayInfo& a : arrays.point) declare(out, a);
    out += "    </PPointData>\n    <PCellData>\n";
    for (const ArrayInfo& a : arrays.cell) declare(out, a);
    out += "    </PCellData>\n";
    for (const std::string& piece : pieces) out += fmt::format("    <Piece Source=\"{}\"/>\n", piece);
    out += "  </PUnstructuredGrid>\n</VTKFile>\n";
    write_file_atomically(path, out);
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& frames)
{
    std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [time, file] : frames)
        out += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", time, file);
    out += "  </Collection>\n</VTKFile>\n";
    write_file_atomically(path, out);
}

}  // namespace sinew::output
