#include <sinew/mesh/read_medit.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::two_tets_T;
using fixtures::two_tets_X;

TEST(ReadMedit, SkipsOtherSectionsAndCommentsAndReadsRefsAsRegions)
{
    const TetMesh mesh = read_medit(testing::test_data("mesh/two_tets.mesh"));
    EXPECT_EQ(mesh.X, two_tets_X());
    EXPECT_EQ(mesh.T, two_tets_T()) << "1-based indices become 0-based";
    EXPECT_EQ(mesh.region, (VecXi(2) << 3, 5).finished());
    EXPECT_TRUE(mesh.region_names.empty());
}

TEST(ReadMedit, WindowsLineEndings)
{
    std::ifstream in(testing::test_data("mesh/two_tets.mesh"));
    std::string text, line;
    while (std::getline(in, line)) text += line + "\r\n";
    const auto path = fixtures::write_bytes(testing::temp_dir("crlf") / "crlf.mesh", text);
    const TetMesh mesh = read_medit(path);
    EXPECT_EQ(mesh.X, two_tets_X());
    EXPECT_EQ(mesh.T, two_tets_T());
}

TEST(ReadMedit, ErrorLineCountsCommentsAndBlankLines)
{
    // Line 7 holds the bad vertex; the comment and blank line before it must be counted.
    const std::string text = "MeshVersionFormatted 2\n# comment\n\nDimension 3\nVertices 2\n"
                             "0 0 0 0\n0 0 zero 0\n";
    const auto path = fixtures::write_bytes(testing::temp_dir("lines") / "lines.mesh", text);
    try {
        read_medit(path);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 7) << e.what();
        EXPECT_NE(e.problem().find("'zero'"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sinew::mesh
