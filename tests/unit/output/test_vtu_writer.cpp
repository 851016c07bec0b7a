// The parallel (.pvtu) writer: well-formed XML that declares exactly the arrays its pieces
// hold, with the pieces named relative to the .pvtu, and refusal of piece paths ParaView
// could not resolve or that would break the XML.

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/output/vtu_writer.hpp>

#include "support/paths.hpp"

namespace sinew::output {
namespace {

namespace fs = std::filesystem;

using testing::read_text;

/// Checks that `xml` is one well-formed element tree (after the declaration): every tag closes
/// in order, attributes are quoted. Returns "" or what is wrong.
std::string xml_problem(const std::string& xml)
{
    std::vector<std::string> open;
    std::size_t i = xml.find("?>");
    if (xml.rfind("<?xml", 0) != 0 || i == std::string::npos) return "no XML declaration";
    int roots = 0;
    const std::regex attribute(R"(\s+[A-Za-z_][\w.-]*="[^"<&]*")");
    for (i += 2; (i = xml.find('<', i)) != std::string::npos;) {
        const std::size_t close = xml.find('>', i);
        if (close == std::string::npos) return "unclosed tag";
        std::string tag = xml.substr(i + 1, close - i - 1);
        i = close + 1;
        if (tag.front() == '/') {
            if (open.empty() || open.back() != tag.substr(1)) return "mismatched </" + tag.substr(1) + ">";
            open.pop_back();
            continue;
        }
        const bool empty = tag.back() == '/';
        if (empty) tag.pop_back();
        const std::string name = tag.substr(0, tag.find_first_of(" \t\n"));
        const std::string attributes = tag.substr(name.size());
        if (std::regex_replace(attributes, attribute, "").find_first_not_of(" \t\n") != std::string::npos)
            return "bad attributes in <" + name + ">";
        if (open.empty()) ++roots;
        if (!empty) open.push_back(name);
    }
    if (!open.empty()) return "<" + open.back() + "> not closed";
    return roots == 1 ? "" : "not exactly one root element";
}

/// (type, components) of each DataArray/PDataArray name inside the section `section` of `xml`.
std::map<std::string, std::pair<std::string, int>> arrays_in(const std::string& xml, const std::string& section)
{
    std::map<std::string, std::pair<std::string, int>> arrays;
    const std::size_t begin = xml.find("<" + section + ">");
    const std::size_t end = xml.find("</" + section + ">");
    if (begin == std::string::npos || end == std::string::npos) return arrays;
    const std::string body = xml.substr(begin, end - begin);
    const std::regex array(R"re(<P?DataArray type="(\w+)" Name="([^"]+)" NumberOfComponents="(\d+)")re");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), array); it != std::sregex_iterator(); ++it)
        arrays[(*it)[2]] = {(*it)[1], std::stoi((*it)[3])};
    return arrays;
}

TEST(VtuWriter, PvtuDeclaresThePiecesArraysAndNamesThemRelatively)
{
    const fs::path dir = testing::temp_dir("vtu_writer_pvtu");
    // One tet with the kinds of fields a frame has.
    Points x(4, 3);
    x << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    Tets T(1, 4);
    T << 0, 1, 2, 3;
    const std::vector<Field> point_fields = {{"displacement", 3, std::vector<double>(12, 0.5)}};
    const std::vector<Field> cell_fields = {{"J", 1, {1.0}}, {"stress", 9, std::vector<double>(9, 2.0)}};
    const std::vector<IntField> int_fields = {{"region", {3}}, {"rank", {1}}};
    write_vtu(dir / "frame_00001" / "piece_0001.vtu", x, T, point_fields, cell_fields, int_fields);
    const VtuArrays arrays = vtu_arrays(point_fields, cell_fields, int_fields);
    write_pvtu(dir / "frame_00001.pvtu", arrays, {"frame_00001/piece_0000.vtu", "frame_00001/piece_0001.vtu"});

    const std::string pvtu = read_text(dir / "frame_00001.pvtu");
    EXPECT_EQ(xml_problem(pvtu), "") << pvtu;
    EXPECT_THAT(pvtu, ::testing::HasSubstr("<VTKFile type=\"PUnstructuredGrid\""));
    EXPECT_THAT(pvtu, ::testing::HasSubstr("<PUnstructuredGrid GhostLevel=\"0\">"));
    // What the .pvtu declares is what the piece holds, type and components included.
    const std::string piece = read_text(dir / "frame_00001" / "piece_0001.vtu");
    EXPECT_EQ(xml_problem(piece), "");
    for (const char* section : {"Points", "PointData", "CellData"}) {
        const auto declared = arrays_in(pvtu, std::string("P") + section);
        EXPECT_FALSE(declared.empty()) << section;
        EXPECT_EQ(declared, arrays_in(piece, section)) << section;
    }
    EXPECT_EQ(arrays_in(pvtu, "PCellData").at("stress"), (std::pair<std::string, int>("Float64", 9)));
    EXPECT_EQ(arrays_in(pvtu, "PCellData").at("rank"), (std::pair<std::string, int>("Int32", 1)));

    // The pieces in order, relative to the .pvtu's folder.
    const std::regex source(R"re(<Piece Source="([^"]+)"/>)re");
    std::vector<std::string> sources;
    for (auto it = std::sregex_iterator(pvtu.begin(), pvtu.end(), source); it != std::sregex_iterator(); ++it)
        sources.push_back((*it)[1]);
    EXPECT_EQ(sources, (std::vector<std::string>{"frame_00001/piece_0000.vtu", "frame_00001/piece_0001.vtu"}));
    EXPECT_TRUE(fs::exists(dir / sources[1]));
}

TEST(VtuWriter, PvtuRefusesPiecePathsItCannotWrite)
{
    const fs::path dir = testing::temp_dir("vtu_writer_pvtu_bad");
    const VtuArrays arrays = vtu_arrays({}, {}, {});
    EXPECT_THROW(write_pvtu(dir / "a.pvtu", arrays, {"/tmp/piece.vtu"}), Error);
    EXPECT_THROW(write_pvtu(dir / "a.pvtu", arrays, {""}), Error);
    EXPECT_THROW(write_pvtu(dir / "a.pvtu", arrays, {"a\"b.vtu"}), Error);
    EXPECT_THROW(write_pvtu(dir / "a.pvtu", arrays, {"a&b.vtu"}), Error);
    EXPECT_FALSE(fs::exists(dir / "a.pvtu"));
    // No pieces is a valid (empty) dataset.
    write_pvtu(dir / "b.pvtu", arrays, {});
    EXPECT_EQ(xml_problem(read_text(dir / "b.pvtu")), "");
}

}  // namespace
}  // namespace sinew::output
