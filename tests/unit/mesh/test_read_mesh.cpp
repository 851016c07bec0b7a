#include <sinew/mesh/read_mesh.hpp>

#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/read_medit.hpp>
#include <sinew/mesh/read_msh.hpp>
#include <sinew/mesh/read_tetgen.hpp>
#include <sinew/mesh/tet_geometry.hpp>
#include <sinew/mesh/validate_mesh.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

// ---- Every tet mesh of the shared folder, with the counts of its README ---------------------

struct SharedMesh {
    const char* file;
    int num_vertices;
    int num_tets;
    int num_boundary_faces;
    double volume;  // NaN where the README gives none
};

constexpr double UNKNOWN = std::numeric_limits<double>::quiet_NaN();

const SharedMesh SHARED_MESHES[] = {
    {"polyfem_cube.msh", 8, 6, 12, 1.0},
    {"polyfem_msh_test_22_ascii.msh", 8, 5, 12, UNKNOWN},
    {"polyfem_msh_test_22_binary.msh", 8, 5, 12, UNKNOWN},
    {"polyfem_msh_test_41_ascii.msh", 8, 5, 12, UNKNOWN},
    {"polyfem_msh_test_41_binary.msh", 8, 5, 12, UNKNOWN},
    {"polyfem_gmsh_physical_sides_3d_v41.msh", 5, 2, 6, UNKNOWN},
    {"polyfem_torus.msh", 200, 491, 400, UNKNOWN},
    {"csc417_arma_6.node", 259, 627, 500, UNKNOWN},
    {"csc417_arma_6.ele", 259, 627, 500, UNKNOWN},
    {"libigl_octopus-low.mesh", 452, 1140, 898, UNKNOWN},
    {"csc417_coarser_bunny.mesh", 500, 1518, 834, UNKNOWN},
    {"polyfem_square_beam.mesh", 739, 2886, 894, 40000.0},
    {"polyfem_bar_bin41.msh", 1088, 3646, 1768, 10.0},
    {"polyfem_mat40x40.msh", 3200, 9126, 6396, UNKNOWN},
    {"polyfem_bunny.msh", 4670, 19379, 6266, UNKNOWN},
    {"libigl_hand.mesh", 7234, 29998, 9556, UNKNOWN},
    {"polyfem_cubes_v22.msh", 7714, 32981, 7610, UNKNOWN},
    {"polyfem_cubes_v41.msh", 7714, 32981, 7610, UNKNOWN},
    {"polyfem_dinosaur_bin22.msh", 13270, 49973, 17212, UNKNOWN},
    {"polyfem_Armadillo13K.msh", 13230, 54985, 17296, UNKNOWN},
    {"polyfem_mat100x100t40.msh", 20000, 58806, 39996, UNKNOWN},
};

std::string test_name(const char* file)
{
    std::string name = file;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

void PrintTo(const SharedMesh& mesh, std::ostream* out) { *out << mesh.file; }

class SharedMeshTest : public ::testing::TestWithParam<SharedMesh> {};

TEST_P(SharedMeshTest, LoadsWithTheReadmeCountsAndNoReorientation)
{
    const SharedMesh& expected = GetParam();
    SINEW_REQUIRE_SHARED_MESH(path, expected.file);

    ScopedLogCapture log;
    const auto start = std::chrono::steady_clock::now();
    TetMesh mesh = read_mesh(path);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The largest shared file is 2.5 MB; a reader that takes a second on it is far too slow.
    EXPECT_LT(seconds, 1.0) << "reading took " << seconds << " s";
    EXPECT_EQ(log.text(), "") << "the README says every shared mesh is positively oriented";

    EXPECT_EQ(mesh.num_vertices(), expected.num_vertices);
    EXPECT_EQ(mesh.num_tets(), expected.num_tets);
    EXPECT_EQ(mesh.region.size(), mesh.T.rows());
    EXPECT_EQ(boundary_faces(mesh.T).rows(), expected.num_boundary_faces);

    double volume = 0;
    int non_positive = 0;
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) {
        const double v = signed_volume(mesh.X, mesh.T, t);
        volume += v;
        non_positive += v <= 0;
    }
    EXPECT_EQ(non_positive, 0);
    if (!std::isnan(expected.volume)) {
        EXPECT_NEAR(volume, expected.volume, 1e-9 * expected.volume);
    }
    EXPECT_EQ(validate_mesh(mesh, path), 0) << "validating again must change nothing";
}

INSTANTIATE_TEST_SUITE_P(ReadMesh, SharedMeshTest, ::testing::ValuesIn(SHARED_MESHES),
                         [](const auto& param_info) { return test_name(param_info.param.file); });

// ---- Malformed files: each must give an InputError naming file, line and problem ------------

struct BadFile {
    const char* file;     // in tests/data/mesh/bad/
    long line;            // expected InputError::line(); 0 for whole-file problems
    const char* problem;  // substring of the message
    const char* reported = nullptr;  // file named in the message, when not `file`
};

const BadFile BAD_FILES[] = {
    // MEDIT
    {"medit_truncated_vertices.mesh", 8,
     "unexpected end of file in Vertices: 3 of 4 vertices read"},
    {"medit_index_out_of_range.mesh", 11, "tet 1 refers to vertex 5 but the file has 4 vertices"},
    {"medit_index_negative.mesh", 11, "tet 1 refers to vertex -3 but the file has 4 vertices"},
    {"medit_nan_coordinate.mesh", 6, "coordinate is not a finite number: nan"},
    {"medit_short_tet_line.mesh", 11, "expected 4 vertex indices and a reference number, found 3"},
    {"medit_dimension_2.mesh", 2, "Dimension 2 is not supported"},
    {"medit_no_tets.mesh", 0, "no 'Tetrahedra' section"},
    {"medit_bad_header.mesh", 1, "not an ASCII MEDIT mesh: expected 'MeshVersionFormatted'"},
    {"medit_degenerate_tet.mesh", 0, "tet 0 (vertices 0, 1, 2, 3; indices from 0) is degenerate"},
    {"medit_negative_count.mesh", 4, "the number of vertices is negative: -4"},
    {"medit_wrong_vertex_count.mesh", 9, "ends at 'Tetrahedra' after 4 of 5 vertices"},
    {"medit_huge_plausible_count.mesh", 9, "after 4 of 2000000000 vertices"},
    {"medit_count_too_large.mesh", 4, "the number of vertices is too large: 99999999999"},
    {"medit_garbage_number.mesh", 7, "expected a coordinate (a number), found '1x'"},
    {"medit_repeated_vertex.mesh", 0, "uses vertex 1 twice"},
    {"medit_quadratic.mesh", 10, "1 'TetrahedraP2' cell, which Sinew does not support"},
    {"medit_empty.mesh", 1, "the file is empty"},
    // Gmsh
    {"msh22_truncated_nodes.msh", 9, "unexpected end of file in $Nodes: 3 of 4 nodes read"},
    {"msh22_unknown_node.msh", 13, "element 1 refers to node 9, which $Nodes does not define"},
    {"msh_version_3.msh", 2, "unsupported Gmsh format version '3.0'"},
    {"msh_format_40.msh", 2, "Gmsh format 4.0 is not supported"},
    {"msh22_missing_nodes.msh", 4, "$Elements comes before $Nodes"},
    {"msh41_quadratic.msh", 18,
     "element type 11 (10-node second-order tetrahedron) is not supported"},
    {"msh22_hexahedra.msh", 13, "element type 5 (8-node hexahedron) is not supported"},
    {"msh22_triangles_only.msh", 0,
     "no 4-node tetrahedra (Gmsh element type 4) in $Elements; it holds only 1 of type 2 "
     "(3-node triangle)"},
    {"msh_not_gmsh.msh", 1, "not a Gmsh mesh: expected '$MeshFormat'"},
    {"msh22_missing_end_nodes.msh", 10, "expected '$EndNodes', found '$Elements'"},
    {"msh41_duplicate_node.msh", 15, "node tag 2 appears twice in $Nodes"},
    {"msh41_nan_coordinate.msh", 12, "coordinate is not a finite number: nan"},
    {"msh22_negative_count.msh", 5, "the number of nodes is negative: -4"},
    {"msh41_huge_count.msh", 11, "expected one node tag per line, found 3 numbers"},
    {"msh_empty.msh", 1, "the file is empty"},
    {"msh22_short_tet.msh", 13,
     "element 1: expected 4 node tags for a 4-node tetrahedron, found 3"},
    {"msh22_wrong_element_count.msh", 14,
     "$Elements ends at '$EndElements' after 1 of the 2 elements announced"},
    {"msh41_unknown_entity.msh", 22, "refers to 3-D entity 2, which $Entities does not define"},
    // TetGen
    {"tetgen_out_of_range.node", 2,
     "tet 0 refers to point 4 but the .node file numbers its 4 points from 0 to 3",
     "tetgen_out_of_range.ele"},
    {"tetgen_lonely.node", 0, "needs both .node and .ele files"},
    {"tetgen_quadratic.ele", 1, "second-order tetrahedra (10 nodes per tet) are not supported"},
    {"tetgen_dimension_2.node", 1, "dimension 2 is not supported"},
    {"tetgen_first_index.node", 2, "TetGen numbers points from 0 or 1"},
    {"tetgen_missing_column.node", 2,
     "expected 5 numbers (index, x, y, z, 1 attribute, 0 boundary markers), found 4"},
    // VTK XML. Found by fuzz/fuzz_read_vtu: 3 × NumberOfPoints once overflowed an int.
    {"vtu_points_count_overflows.vtu", 7, "2999999985 values cannot fit in its 59 characters"},
    // Dispatch
    {"points.xyz", 0, "unsupported mesh file extension '.xyz'; supported are .mesh"},
    {"surface.obj", 0, "a closed surface needs at least 4 vertices and 4 triangles"},
    {"does_not_exist.mesh", 0, "the file does not exist"},
};

void PrintTo(const BadFile& bad, std::ostream* out) { *out << bad.file; }

class BadFileTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadFileTest, ThrowsInputErrorNamingFileLineAndProblem)
{
    const BadFile& bad = GetParam();
    const auto path = testing::test_data("mesh/bad") / bad.file;
    const std::string reported = bad.reported ? bad.reported : bad.file;
    try {
        read_mesh(path);
        FAIL() << "expected an InputError for " << bad.file;
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(reported), std::string::npos) << message;
        EXPECT_EQ(e.line(), bad.line) << message;
        if (bad.line > 0) {
            EXPECT_NE(message.find(fmt::format("{}:{}: ", reported, bad.line)), std::string::npos)
                << message;
        }
        EXPECT_NE(e.problem().find(bad.problem), std::string::npos)
            << "message: " << message << "\nexpected: " << bad.problem;
    }
}

INSTANTIATE_TEST_SUITE_P(ReadMesh, BadFileTest, ::testing::ValuesIn(BAD_FILES),
                         [](const auto& param_info) { return test_name(param_info.param.file); });

TEST(ReadMesh, FolderIsAClearError)
{
    const auto folder = testing::temp_dir("folder") / "looks_like.mesh";
    std::filesystem::create_directories(folder);
    try {
        read_mesh(folder);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("looks_like.mesh: this is a folder"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ReadMesh, NoExtensionListsTheSupportedOnes)
{
    const auto path = fixtures::write_bytes(testing::temp_dir("ext") / "mesh", "x");
    try {
        read_mesh(path);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("no extension"), std::string::npos) << message;
        for (const auto& [extension, format] : supported_mesh_formats())
            EXPECT_NE(message.find(extension), std::string::npos) << message;
    }
}

TEST(ReadMesh, ExtensionIsCaseInsensitive)
{
    const auto dir = testing::temp_dir("case");
    std::ifstream in(testing::test_data("mesh/two_tets.mesh"));
    std::stringstream text;
    text << in.rdbuf();
    const TetMesh mesh = read_mesh(fixtures::write_bytes(dir / "TWO.MESH", text.str()));
    EXPECT_EQ(mesh.num_tets(), 2);
}

// ---- Hostile input: truncated and corrupted files never crash, hang or read out of bounds ----
// In memory (parse_*), since thousands of variants are read: writing each to disk would be
// most of the time.

enum class Format { MEDIT, MSH, TETGEN_NODE, TETGEN_ELE };

struct Sample {
    const char* name;
    Format format;
    std::string contents;
};

std::string file_text(const std::string& name)
{
    std::ifstream in(testing::test_data("mesh/" + name), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<Sample> samples()
{
    return {
        {"two_tets.mesh", Format::MEDIT, file_text("two_tets.mesh")},
        {"negative_tet.mesh", Format::MEDIT, file_text("negative_tet.mesh")},
        {"sparse_tags_22.msh", Format::MSH, file_text("sparse_tags_22.msh")},
        {"parametric_41.msh", Format::MSH, file_text("parametric_41.msh")},
        {"binary_22.msh", Format::MSH, fixtures::two_tets_msh22_binary()},
        {"binary_41.msh", Format::MSH, fixtures::two_tets_msh41_binary(true)},
        {"two_tets.node", Format::TETGEN_NODE, file_text("two_tets.node")},
        {"two_tets.ele", Format::TETGEN_ELE, file_text("two_tets.ele")},
    };
}

// Parses and validates `contents` as `sample` would be; anything but success or an InputError
// fails the test.
void expect_read_or_input_error(const Sample& sample, const std::string& contents,
                                const std::string& what)
{
    static const std::string node = file_text("two_tets.node");
    static const std::string ele = file_text("two_tets.ele");
    try {
        TetMesh mesh;
        switch (sample.format) {
        case Format::MEDIT: mesh = parse_medit(contents, sample.name); break;
        case Format::MSH: mesh = parse_msh(contents, sample.name); break;
        case Format::TETGEN_NODE: mesh = parse_tetgen(contents, "m.node", ele, "m.ele"); break;
        case Format::TETGEN_ELE: mesh = parse_tetgen(node, "m.node", contents, "m.ele"); break;
        }
        validate_mesh(mesh, sample.name);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
        ADD_FAILURE() << sample.name << " " << what << ": unexpected " << typeid(e).name()
                      << ": " << e.what();
    }
}

TEST(ReadMesh, TruncatedAtEveryByteReadsOrThrowsInputError)
{
    ScopedLogCapture quiet;
    for (const Sample& sample : samples())
        for (std::size_t size = 0; size < sample.contents.size(); ++size)
            expect_read_or_input_error(sample, sample.contents.substr(0, size),
                                       fmt::format("truncated to {} bytes", size));
}

TEST(ReadMesh, CorruptedBytesReadOrThrowInputError)
{
    ScopedLogCapture quiet;
    std::mt19937 random(12345);
    // Bytes that steer parsers into interesting places: digits, signs, separators, keywords'
    // first letters, 0xff (huge binary counts) and 0.
    const std::string interesting = std::string("0123456789-+.eE \n\t$#\"nNiIVTE\xff") + '\0';
    for (const Sample& sample : samples()) {
        for (int trial = 0; trial < 2000; ++trial) {
            std::string contents = sample.contents;
            const int changes = 1 + static_cast<int>(random() % 3);
            std::string what = "with bytes changed at";
            for (int c = 0; c < changes; ++c) {
                const std::size_t at = random() % contents.size();
                const char byte = trial % 2 ? static_cast<char>(random() % 256)
                                            : interesting[random() % interesting.size()];
                contents[at] = byte;
                what += fmt::format(" {}={}", at, int(byte));
            }
            expect_read_or_input_error(sample, contents, what);
        }
    }
}

}  // namespace
}  // namespace sinew::mesh
