// Per-rank frames under mpirun: with output.distributed_frames = "pieces" each of two ranks
// writes its own elements, rank 0 a .pvtu naming both pieces, and the pieces together are the
// serial run's frame.

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/distributed/partition.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/render/image.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/model.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "unit/distributed/mpirun.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;


using testing::read_text;

std::vector<std::string> matches(const std::string& text, const std::string& pattern)
{
    const std::regex re(pattern);
    std::vector<std::string> found;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
        found.push_back((*it)[1]);
    return found;
}

/// The names of the PDataArrays in `section` of a .pvtu.
std::set<std::string> declared(const std::string& pvtu, const std::string& section)
{
    const std::size_t begin = pvtu.find("<" + section + ">");
    const std::size_t end = pvtu.find("</" + section + ">");
    if (begin == std::string::npos || end == std::string::npos) return {};
    const std::vector<std::string> names = matches(pvtu.substr(begin, end - begin), R"re(<PDataArray [^>]*Name="([^"]+)")re");
    return {names.begin(), names.end()};
}

testing::ProcessResult mpirun(int ranks, const std::vector<std::string>& arguments)
{
    return testing::run_sinew_on_ranks(ranks, arguments, std::chrono::seconds(60));
}

TEST(FramePieces, TwoRanksWriteTheirElementsAndThePiecesMakeTheSerialFrame)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_frame_pieces");
    // The cantilever's box, with region tags that vary from element to element, so that each
    // piece's tags are checked too.
    const fs::path box_scene = testing::test_data("distributed/cantilever.json");
    {
        const simulation::Model box(scene::load_scene(box_scene));
        std::vector<int> tags(static_cast<std::size_t>(box.num_tets()));
        for (std::size_t e = 0; e < tags.size(); ++e) tags[e] = 1 + static_cast<int>(e % 3);
        output::write_vtu(tmp / "tagged.vtu", box.mesh().X, box.mesh().T, {}, {}, {{"region", tags}});
    }
    nlohmann::json scene_json = scene::read_json_file(box_scene);
    scene_json["mesh"] = {{"file", "tagged.vtu"}};
    const fs::path cantilever = tmp / "gathered.json";
    std::ofstream(cantilever) << scene_json.dump(2);
    scene_json["output"]["distributed_frames"] = "pieces";
    std::ofstream(tmp / "pieces.json") << scene_json.dump(2);

    const testing::ProcessResult serial =
        testing::run_sinew({"run", cantilever.string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    const testing::ProcessResult mpi = mpirun(2, {"run", (tmp / "pieces.json").string(), "-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("distributed over 2 ranks")) << mpi.describe();

    // Rank 0's whole-body outputs as before; frames as .pvtu files of pieces.
    const fs::path out = tmp / "mpi";
    for (const char* name : {"stats.csv", "summary.json", "frames.pvd", "frame_00005.pvtu"})
        EXPECT_TRUE(fs::exists(out / name)) << name;
    EXPECT_FALSE(fs::exists(out / "frame_00005.vtu"));
    const std::vector<std::string> listed = matches(read_text(out / "frames.pvd"), R"re(file="([^"]+)")re");
    ASSERT_EQ(listed.size(), 6u);
    EXPECT_EQ(listed.back(), "frame_00005.pvtu");

    const std::string pvtu = read_text(out / "frame_00005.pvtu");
    EXPECT_EQ(pvtu.rfind("<?xml", 0), 0u);
    EXPECT_THAT(pvtu, HasSubstr("<VTKFile type=\"PUnstructuredGrid\""));
    EXPECT_THAT(pvtu, ::testing::EndsWith("</VTKFile>\n"));
    const std::vector<std::string> sources = matches(pvtu, R"re(<Piece Source="([^"]+)"/>)re");
    ASSERT_EQ(sources, (std::vector<std::string>{"frame_00005/piece_0000.vtu", "frame_00005/piece_0001.vtu"}));

    // Each piece holds exactly its rank's elements (the partition every rank computes), and
    // their vertices where the serial run put them.
    const simulation::Model model(scene::load_scene(cantilever));
    const mesh::TetMesh& rest = model.mesh();
    const ElementPartition partition = partition_elements(rest.X, rest.T, 2);
    const mesh::TetMesh serial_frame = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu");
    ASSERT_EQ(serial_frame.num_tets(), rest.num_tets());
    std::vector<int> seen(static_cast<std::size_t>(rest.num_tets()), 0);
    double worst = 0;
    for (int r = 0; r < 2; ++r) {
        SCOPED_TRACE(sources[static_cast<std::size_t>(r)]);
        ASSERT_TRUE(fs::exists(out / sources[static_cast<std::size_t>(r)]));
        const mesh::TetMesh piece = mesh::read_vtu(out / sources[static_cast<std::size_t>(r)]);
        // The serial frame's point fields, declared and present in each piece.
        std::set<std::string> point_fields = {"vertex_id"};  // the whole mesh's numbers, for joining
        for (const auto& [name, values] : serial_frame.point_data) point_fields.insert(name);
        EXPECT_EQ(declared(pvtu, "PPointData"), point_fields);
        for (const auto& [name, values] : piece.point_data) EXPECT_TRUE(declared(pvtu, "PPointData").count(name));
        EXPECT_EQ(piece.point_data.size(), point_fields.size());
        for (const auto& [name, values] : piece.cell_data) EXPECT_TRUE(declared(pvtu, "PCellData").count(name)) << name;
        const VecX& ids = piece.cell_data.at("element_id");
        const VecX& rank = piece.cell_data.at("rank");
        std::vector<int> elements;
        for (int i = 0; i < piece.num_tets(); ++i) {
            const int e = static_cast<int>(ids[i]);
            ASSERT_GE(e, 0);
            ASSERT_LT(e, rest.num_tets());
            elements.push_back(e);
            ++seen[static_cast<std::size_t>(e)];
            EXPECT_EQ(rank[i], r);
            for (int a = 0; a < 4; ++a) {
                worst = std::max(worst, (piece.X.row(piece.T(i, a)) - serial_frame.X.row(serial_frame.T(e, a)))
                                            .cwiseAbs()
                                            .maxCoeff());
                EXPECT_LT((piece.point_data.at("displacement").row(piece.T(i, a)) -
                           serial_frame.point_data.at("displacement").row(serial_frame.T(e, a)))
                              .cwiseAbs()
                              .maxCoeff(),
                          testing::TWO_RANK_POSITION_TOLERANCE);
            }
        }
        EXPECT_EQ(elements, partition.elements[static_cast<std::size_t>(r)]);
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), rest.num_tets()) << "every element in exactly one piece";
    EXPECT_LT(worst, testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GT((serial_frame.X - mesh::read_vtu(tmp / "serial" / "frame_00000.vtu").X).cwiseAbs().maxCoeff(), 1e-3)
        << "the beam must move";

    // The pieces join into the serial frame, numbering included (mesh::read_pvtu), so `sinew
    // convert` and `sinew render` take the run as they take a gathered one.
    const mesh::TetMesh joined = mesh::read_pvtu(out / "frame_00005.pvtu");
    EXPECT_TRUE(joined.T == serial_frame.T);
    EXPECT_TRUE(joined.region == serial_frame.region);
    EXPECT_EQ(serial_frame.region.maxCoeff(), 3) << "the tags the mesh file gives";
    ASSERT_EQ(joined.X.rows(), serial_frame.X.rows());
    EXPECT_LT((joined.X - serial_frame.X).cwiseAbs().maxCoeff(), testing::TWO_RANK_POSITION_TOLERANCE);
    for (const char* name : {"displacement", "velocity"}) {
        ASSERT_TRUE(joined.point_data.count(name)) << name;
        EXPECT_LT((joined.point_data.at(name) - serial_frame.point_data.at(name)).cwiseAbs().maxCoeff(), 1e-6) << name;
    }
    // Each rank computed its piece's element fields alone, and the elastic forces are the
    // whole body's (summed over the ranks) on every piece's points.
    EXPECT_GE(testing::expect_same_element_fields(serial_frame, joined), 6);
    const testing::ProcessResult convert =
        testing::run_sinew({"convert", (out / "frame_00005.pvtu").string(), (tmp / "joined.msh").string()});
    EXPECT_EQ(convert.exit_code, 0) << convert.describe();
    EXPECT_THAT(convert.out, HasSubstr(fmt::format("{} vertices, {} tets", rest.num_vertices(), rest.num_tets())));

    const testing::ProcessResult render_serial = testing::run_sinew(
        {"render", (tmp / "serial").string(), "-o", (tmp / "png_serial").string(), "--width", "160", "--height", "90"},
        std::chrono::seconds(120));
    if (render_serial.exit_code == 1 && render_serial.err.find("no OpenGL available") != std::string::npos)
        GTEST_SKIP() << "no headless OpenGL on this machine: " << render_serial.err;
    ASSERT_EQ(render_serial.exit_code, 0) << render_serial.describe();
    const testing::ProcessResult render_pieces = testing::run_sinew(
        {"render", out.string(), "-o", (tmp / "png_pieces").string(), "--width", "160", "--height", "90"},
        std::chrono::seconds(120));
    ASSERT_EQ(render_pieces.exit_code, 0) << render_pieces.describe();
    // The same picture: positions 1e-8 m apart, far below a pixel.
    const render::Image a = render::read_png(tmp / "png_serial" / "frame_00005.png");
    const render::Image b = render::read_png(tmp / "png_pieces" / "frame_00005.png");
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) differing += std::abs(int(a.rgb[i]) - int(b.rgb[i])) > 8;
    EXPECT_LT(differing, a.rgb.size() / 1000) << "channels that differ by more than 8 of 255";

    // A picture of the partition: the pieces coloured by rank show both ranks' colours (the
    // first two categorical ones, blue and orange); a serial run has no ranks to show.
    const testing::ProcessResult render_ranks = testing::run_sinew(
        {"render", out.string(), "-o", (tmp / "png_ranks").string(), "--width", "160", "--height", "90", "--field", "rank"},
        std::chrono::seconds(120));
    ASSERT_EQ(render_ranks.exit_code, 0) << render_ranks.describe();
    const render::Image ranks = render::read_png(tmp / "png_ranks" / "frame_00005.png");
    int blue = 0, orange = 0;
    for (int y = 0; y < ranks.height; ++y)
        for (int x = 0; x < ranks.width * 3 / 4; ++x) {  // left of the colour bar
            const std::uint8_t* p = ranks.pixel(x, y);
            blue += p[2] > p[1] + 20 && p[1] > p[0] + 20;
            orange += p[0] > p[1] + 20 && p[1] > p[2] + 20;
        }
    EXPECT_GT(blue, 20) << "rank 0's colour";
    EXPECT_GT(orange, 20) << "rank 1's colour";
    const testing::ProcessResult render_serial_ranks = testing::run_sinew(
        {"render", (tmp / "serial").string(), "-o", (tmp / "png_serial_ranks").string(), "--field", "rank"});
    EXPECT_NE(render_serial_ranks.exit_code, 0);
    EXPECT_THAT(render_serial_ranks.err, HasSubstr("distributed_frames")) << render_serial_ranks.describe();
}

TEST(FramePieces, TwoRanksRenderTheJoinedFramesAsTheRunGoes)
{
    // Pictures during a distributed run: rank 0 draws each frame once every rank's piece and
    // the .pvtu are on disk, the same picture the serial run draws of its whole frame.
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_live_render");
    nlohmann::json scene_json = scene::read_json_file(testing::test_data("distributed/cantilever.json"));
    scene_json["output"]["render"] = {{"width", 160}, {"height", 90}};
    std::ofstream(tmp / "gather.json") << scene_json.dump(2);
    scene_json["output"]["distributed_frames"] = "pieces";
    std::ofstream(tmp / "pieces.json") << scene_json.dump(2);

    const testing::ProcessResult serial =
        testing::run_sinew({"run", (tmp / "gather.json").string(), "-o", (tmp / "serial").string(), "--threads", "1"},
                           std::chrono::seconds(120));
    if (serial.exit_code != 0 && serial.err.find("no OpenGL available") != std::string::npos)
        GTEST_SKIP() << "no headless OpenGL on this machine: " << serial.err;
    ASSERT_EQ(serial.exit_code, 0) << serial.describe();
    for (const char* layout : {"gather", "pieces"}) {
        const fs::path out = tmp / layout;
        const testing::ProcessResult mpi =
            mpirun(2, {"run", (tmp / (std::string(layout) + ".json")).string(), "-o", out.string()});
        ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
        EXPECT_THAT(mpi.err, HasSubstr("rendered 6 frames")) << mpi.describe();
        for (int frame : {0, 5}) {
            const std::string name = fmt::format("frame_{:05d}.png", frame);
            const render::Image a = render::read_png(tmp / "serial" / "frames" / name);
            const render::Image b = render::read_png(out / "frames" / name);
            ASSERT_EQ(a.rgb.size(), b.rgb.size()) << layout << " " << name;
            std::size_t differing = 0;
            for (std::size_t i = 0; i < a.rgb.size(); ++i) differing += std::abs(int(a.rgb[i]) - int(b.rgb[i])) > 8;
            EXPECT_LT(differing, a.rgb.size() / 1000) << layout << " " << name << ": channels that differ by more than 8";
        }
    }
}

}  // namespace
}  // namespace sinew::distributed
