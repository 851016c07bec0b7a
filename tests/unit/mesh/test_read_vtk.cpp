#include <sinew/mesh/read_vtk.hpp>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/read_mesh.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::Bytes;

using testing::read_text;

void expect_two_tets(const TetMesh& mesh)
{
    ASSERT_EQ(mesh.num_vertices(), 5);
    ASSERT_EQ(mesh.num_tets(), 2);
    EXPECT_EQ(mesh.X, fixtures::two_tets_X());
    EXPECT_EQ(mesh.T, fixtures::two_tets_T());
}

// ---- Legacy VTK ------------------------------------------------------------------------------

TEST(ReadVtk, AsciiKeepsTetsSkipsTrianglesAndReadsCellData)
{
    ScopedLogCapture log;
    const TetMesh mesh = read_mesh(testing::test_data("mesh/two_tets.vtk"));
    expect_two_tets(mesh);
    EXPECT_EQ(mesh.region, (VecXi(2) << 7, 9).finished()) << "MaterialIds restricted to the tets";
    ASSERT_EQ(mesh.cell_data.count("youngs_modulus"), 1u);
    EXPECT_EQ(mesh.cell_data.at("youngs_modulus"), (VecX(2) << 1e5, 2.5e6).finished());
    EXPECT_EQ(mesh.cell_data.count("velocity"), 0u) << "only one-component arrays are kept";
    EXPECT_NE(log.text().find("skipped 1 cells of dimension 0–2"), std::string::npos) << log.text();
}

TEST(ReadVtk, RegionArrayCanBeChosen)
{
    ReadOptions options;
    options.region_array = "youngs_modulus";
    EXPECT_EQ(read_vtk(testing::test_data("mesh/two_tets.vtk"), options).region,
              (VecXi(2) << 100000, 2500000).finished());
    options.region_array = "nope";
    try {
        read_vtk(testing::test_data("mesh/two_tets.vtk"), options);
        FAIL() << "a missing region array must be an error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no one-component cell array 'nope' for the regions (the file has "
                                             "'MaterialIds', 'youngs_modulus')"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ReadVtk, Version51OffsetsAndConnectivity)
{
    expect_two_tets(read_mesh(testing::test_data("mesh/two_tets_v51.vtk")));
}

/// The two-tet mesh as legacy binary VTK: big-endian, as the format requires.
std::string two_tets_vtk_binary(int cell_entries = 10)
{
    Bytes b(true);
    b.text("# vtk DataFile Version 3.0\nbinary two tets\nBINARY\nDATASET UNSTRUCTURED_GRID\n");
    b.text("FIELD FieldData 1\nTIME 1 1 double\n").f64(0.5).text("\n");
    b.text("POINTS 5 double\n");
    const Points X = fixtures::two_tets_X();
    for (int v = 0; v < 5; ++v) b.f64(X(v, 0)).f64(X(v, 1)).f64(X(v, 2));
    b.text(fmt::format("\nCELLS 2 {}\n", cell_entries));
    b.i32(4).i32(0).i32(1).i32(2).i32(3).i32(4).i32(1).i32(2).i32(3).i32(4);
    b.text("\nCELL_TYPES 2\n").i32(10).i32(10);
    b.text("\nCELL_DATA 2\nSCALARS region int 1\nLOOKUP_TABLE default\n").i32(5).i32(6);
    b.text("\n");
    return b.str();
}

TEST(ReadVtk, BinaryIsBigEndian)
{
    const TetMesh mesh = parse_vtk(two_tets_vtk_binary(), "binary.vtk");
    expect_two_tets(mesh);
    EXPECT_EQ(mesh.region, (VecXi(2) << 5, 6).finished());
}

TEST(ReadVtk, SharedPostVtkHasTheReadmeCounts)
{
    SINEW_REQUIRE_SHARED_MESH(path, "vtkdata_post.vtk");
    const TetMesh mesh = read_mesh(path);
    EXPECT_EQ(mesh.num_vertices(), 2288);
    EXPECT_EQ(mesh.num_tets(), 8750);
    EXPECT_EQ(boundary_faces(mesh.T).rows(), 1980);
}

// ---- VTU: every encoding of the same mesh ----------------------------------------------------

struct VtuEncoding {
    const char* name;
    std::string format;  // ascii, binary, appended
    bool base64_appended = false;
    bool uint64_header = false;
    bool compressed = false;
    bool big_endian = false;
    bool one_stream = false;  // header and data in one base64 stream
};
// What ctest prints for GetParam().
void PrintTo(const VtuEncoding& encoding, std::ostream* os) { *os << encoding.name; }

std::string base64(const std::string& bytes)
{
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const auto v = static_cast<std::uint32_t>((std::uint8_t(bytes[i]) << 16) | (std::uint8_t(bytes[i + 1]) << 8) |
                                                  std::uint8_t(bytes[i + 2]));
        for (int k = 3; k >= 0; --k) out += digits[(v >> (6 * k)) & 63];
    }
    if (i < bytes.size()) {
        std::uint32_t v = std::uint8_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= std::uint8_t(bytes[i + 1]) << 8;
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

/// Writes a VTU of the two-tet mesh (region 3, 4) in `e`'s encoding, the way VTK does.
std::string two_tets_vtu(const VtuEncoding& e)
{
    const Points X = fixtures::two_tets_X();
    struct Array {
        const char* section;
        const char* type;
        const char* name;
        int components;
        std::string raw;  // values in the file's byte order
    };
    std::vector<Array> arrays;
    {
        Bytes p(e.big_endian);
        for (int v = 0; v < 5; ++v) p.f64(X(v, 0)).f64(X(v, 1)).f64(X(v, 2));
        arrays.push_back({"Points", "Float64", "Points", 3, p.str()});
        Bytes c(e.big_endian);
        for (int v : {0, 1, 2, 3, 1, 2, 3, 4}) c.u64(static_cast<std::uint64_t>(v));
        arrays.push_back({"Cells", "Int64", "connectivity", 1, c.str()});
        Bytes o(e.big_endian);
        o.u64(4).u64(8);
        arrays.push_back({"Cells", "Int64", "offsets", 1, o.str()});
        arrays.push_back({"Cells", "UInt8", "types", 1, std::string("\x0a\x0a", 2)});
        Bytes r(e.big_endian);
        r.i32(3).i32(4);
        arrays.push_back({"CellData", "Int32", "region", 1, r.str()});
    }
    auto header = [&](std::uint64_t v) {
        Bytes h(e.big_endian);
        if (e.uint64_header)
            h.u64(v);
        else
            h.i32(static_cast<std::int32_t>(v));
        return h.str();
    };
    auto encode = [&](const std::string& raw, bool as_base64) {
        std::string head;
        std::string data = raw;
        if (e.compressed) {
            uLongf size = compressBound(static_cast<uLong>(raw.size()));
            std::string z(size, '\0');
            compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                     static_cast<uLong>(raw.size()));
            z.resize(size);
            head = header(1) + header(raw.size()) + header(raw.size()) + header(z.size());
            data = z;
        } else {
            head = header(raw.size());
        }
        if (!as_base64) return head + data;
        return e.one_stream ? base64(head + data) : base64(head) + base64(data);
    };
    std::string appended;
    std::string out = fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                                  "byte_order=\"{}\" header_type=\"{}\"{}>\n<UnstructuredGrid>\n"
                                  "<Piece NumberOfPoints=\"5\" NumberOfCells=\"2\">\n",
                                  e.big_endian ? "BigEndian" : "LittleEndian", e.uint64_header ? "UInt64" : "UInt32",
                                  e.compressed ? " compressor=\"vtkZLibDataCompressor\"" : "");
    for (const char* section : {"Points", "Cells", "CellData"}) {
        out += fmt::format("<{}>\n", section);
        for (const Array& a : arrays) {
            if (std::string(a.section) != section) continue;
            out += fmt::format("<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"{}\"", a.type,
                               a.name, a.components, e.format);
            if (e.format == "ascii") {
                out += ">";
                // The ascii encoding is written from the values themselves.
                if (std::string(a.name) == "Points") {
                    for (int v = 0; v < 5; ++v) out += fmt::format("{} {} {} ", X(v, 0), X(v, 1), X(v, 2));
                } else if (std::string(a.name) == "connectivity") {
                    out += "0 1 2 3 1 2 3 4";
                } else if (std::string(a.name) == "offsets") {
                    out += "4 8";
                } else if (std::string(a.name) == "types") {
                    out += "10 10";
                } else {
                    out += "3 4";
                }
                out += "</DataArray>\n";
            } else if (e.format == "binary") {
                out += ">\n  " + encode(a.raw, true) + "\n</DataArray>\n";
            } else {
                out += fmt::format(" offset=\"{}\"/>\n", appended.size());
                appended += encode(a.raw, e.base64_appended);
            }
        }
        out += fmt::format("</{}>\n", section);
    }
    out += "</Piece>\n</UnstructuredGrid>\n";
    if (e.format == "appended")
        out += fmt::format("<AppendedData encoding=\"{}\">\n_", e.base64_appended ? "base64" : "raw") + appended +
               "\n</AppendedData>\n";
    out += "</VTKFile>\n";
    return out;
}

const VtuEncoding VTU_ENCODINGS[] = {
    {"ascii", "ascii"},
    {"binary", "binary"},
    {"binary_uint64", "binary", false, true},
    {"binary_one_stream", "binary", false, false, false, false, true},
    {"binary_big_endian", "binary", false, false, false, true},
    {"binary_zlib", "binary", false, false, true},
    {"binary_zlib_uint64", "binary", false, true, true},
    {"appended_raw", "appended"},
    {"appended_raw_zlib", "appended", false, true, true},
    {"appended_base64", "appended", true},
    {"appended_base64_zlib", "appended", true, false, true},
};

class VtuEncodingTest : public ::testing::TestWithParam<VtuEncoding> {};

TEST_P(VtuEncodingTest, ReadsTheTwoTetsAndTheirRegions)
{
    const TetMesh mesh = parse_vtu(two_tets_vtu(GetParam()), "two.vtu");
    expect_two_tets(mesh);
    EXPECT_EQ(mesh.region, (VecXi(2) << 3, 4).finished());
}

INSTANTIATE_TEST_SUITE_P(ReadVtu, VtuEncodingTest, ::testing::ValuesIn(VTU_ENCODINGS),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(ReadVtu, AsciiFixtureWithBigEndianLabelAndCellData)
{
    const TetMesh mesh = read_mesh(testing::test_data("mesh/two_tets.vtu"));
    expect_two_tets(mesh);
    EXPECT_EQ(mesh.region, (VecXi(2) << 3, 4).finished());
    EXPECT_NEAR(mesh.cell_data.at("density")[1], 1200.5, 1e-12);
}

TEST(ReadVtu, SharedRaptorHasTheReadmeCountsWithUnusedPoints)
{
    SINEW_REQUIRE_SHARED_MESH(path, "sofa_raptorTetra_8418.vtu");
    const TetMesh mesh = read_mesh(path);
    EXPECT_EQ(mesh.num_vertices(), 2996);
    EXPECT_EQ(mesh.num_tets(), 8418);
    EXPECT_EQ(boundary_faces(mesh.T).rows(), 5750);
}

TEST(ReadVtu, SharedTetra10BracketIsRejectedUnlessCornersAreAskedFor)
{
    SINEW_REQUIRE_SHARED_MESH(path, "vtkdata_kiefer_bracket_tet10.vtu");
    try {
        read_mesh(path);
        FAIL() << "quadratic tets must be rejected by default";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("quadratic tetrahedron (VTK type 24)"), std::string::npos) << e.what();
    }
    ReadOptions options;
    options.corner_tets = true;
    const TetMesh mesh = read_mesh(path, options);
    EXPECT_EQ(mesh.num_vertices(), 16468) << "the corner nodes only";
    EXPECT_EQ(mesh.num_tets(), 56786);
    EXPECT_EQ(boundary_faces(mesh.T).rows(), 25696);
    ASSERT_EQ(mesh.cell_data.count("Equivalent (von-Mises) Stress (psi)"), 1u);
    EXPECT_EQ(mesh.cell_data.at("Equivalent (von-Mises) Stress (psi)").size(), 56786);
}

// ---- Malformed files -------------------------------------------------------------------------

struct BadVtk {
    const char* name;
    std::string text;
    const char* extension;  // ".vtk" or ".vtu"
    long line;              // expected InputError::line()
    const char* problem;    // substring of the message
};

std::string replace(std::string s, const std::string& from, const std::string& to)
{
    const std::size_t at = s.find(from);
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
}

std::vector<BadVtk> bad_vtk_files()
{
    const std::string ascii = read_text(testing::test_data("mesh/two_tets.vtk"));
    const std::string vtu = read_text(testing::test_data("mesh/two_tets.vtu"));
    const std::string binary = two_tets_vtk_binary();
    const std::string zlib = two_tets_vtu({"z", "binary", false, false, true});
    const std::string raw = two_tets_vtu({"r", "appended"});
    std::string bad_zlib = zlib;
    bad_zlib[bad_zlib.find("eJ") + 2] = 'A';  // corrupt the zlib stream's header
    std::vector<BadVtk> bad = {
        {"truncated_binary", binary.substr(0, 300), ".vtk", 0, "byte offset"},
        {"binary_cells_count", two_tets_vtk_binary(12), ".vtk", 0, "CELLS: the list has 12 entries, its 2 cells use 10"},
        {"not_vtk", "hello\n", ".vtk", 1, "not a legacy VTK file"},
        {"polydata", replace(ascii, "UNSTRUCTURED_GRID", "POLYDATA"), ".vtk", 4, "only UNSTRUCTURED_GRID"},
        {"too_few_points", replace(ascii, "0 0 1  1 1 1", "0 0 1"), ".vtk", 8, "expected coordinates (a number), found 'CELLS'"},
        {"huge_count", replace(ascii, "POINTS 5", "POINTS 2000000000"), ".vtk", 5, "cannot fit in the"},
        {"negative_count", replace(ascii, "POINTS 5", "POINTS -5"), ".vtk", 5, "point count is negative"},
        {"cell_types_count", replace(ascii, "CELL_TYPES 3\n10\n5\n10", "CELL_TYPES 2\n10\n5"), ".vtk", 0,
         "CELL_TYPES has 2 entries for 3 CELLS"},
        {"quadratic", replace(replace(ascii, "CELLS 3 14\n4 0 1 2 3", "CELLS 3 20\n10 0 1 2 3 4 0 1 2 3 4"),
                              "CELL_TYPES 3\n10", "CELL_TYPES 3\n24"),
         ".vtk", 0, "cell 0 is a quadratic tetrahedron (VTK type 24)"},
        {"hexahedron", replace(replace(ascii, "CELLS 3 14\n4 0 1 2 3", "CELLS 3 18\n8 0 1 2 3 4 0 1 2"),
                               "CELL_TYPES 3\n10", "CELL_TYPES 3\n12"),
         ".vtk", 0, "cell 0 is a hexahedron (VTK type 12); only tetrahedra"},
        {"short_tet", replace(ascii, "CELLS 3 14\n4 0 1 2 3", "CELLS 3 13\n3 0 1 2"), ".vtk", 0,
         "cell 0 (VTK type 10) has 3 vertices, not 4"},
        {"index_out_of_range", replace(ascii, "4 1 2 3 4", "4 1 2 3 7"), ".vtk", 0,
         "cell 2 uses vertex 7, but there are 5 points"},
        {"unknown_keyword", replace(ascii, "CELL_TYPES", "CELL_TYPOS"), ".vtk", 12, "unknown legacy VTK keyword"},
        {"vtu_not_xml", "garbage", ".vtu", 1, "no <VTKFile> element"},
        {"vtu_bad_base64", replace(zlib, "eJ", "e*"), ".vtu", 0, "invalid base64 character"},
        {"vtu_bad_zlib", bad_zlib, ".vtu", 0, "does not inflate"},
        {"vtu_wrong_count", replace(vtu, "NumberOfPoints=\"5\"", "NumberOfPoints=\"6\""), ".vtu", 0,
         "holds 15 values, 18 expected"},
        {"vtu_huge_count", replace(vtu, "NumberOfPoints=\"5\"", "NumberOfPoints=\"2000000000\""), ".vtu", 0,
         "cannot fit in its"},
        {"vtu_no_piece", replace(vtu, "<Piece", "<Peace"), ".vtu", 0, "does not close"},
        {"vtu_image", replace(vtu, "type=\"UnstructuredGrid\"", "type=\"ImageData\""), ".vtu", 3,
         "only UnstructuredGrid"},
        {"vtu_truncated_appended", raw.substr(0, raw.find('_', raw.find("<AppendedData")) + 40), ".vtu", 0, "byte offset"},
        {"vtu_bad_type", replace(vtu, "type=\"Float32\" NumberOfComponents", "type=\"Float128\" NumberOfComponents"),
         ".vtu", 0, "unknown type \"Float128\""},
    };
    return bad;
}

TEST(ReadVtk, MalformedFilesGiveInputErrorsNamingFileLineAndProblem)
{
    const auto dir = testing::temp_dir("bad_vtk");
    for (const BadVtk& bad : bad_vtk_files()) {
        SCOPED_TRACE(bad.name);
        const auto path = fixtures::write_bytes(dir / (std::string(bad.name) + bad.extension), bad.text);
        try {
            read_mesh(path);
            ADD_FAILURE() << "expected an InputError";
        } catch (const InputError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
            EXPECT_NE(message.find(bad.problem), std::string::npos) << message;
            if (bad.line > 0) {
                EXPECT_EQ(e.line(), bad.line) << message;
            }
        }
    }
}

}  // namespace
}  // namespace sinew::mesh
