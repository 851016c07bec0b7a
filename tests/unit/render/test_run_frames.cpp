#include <sinew/render/run_frames.hpp>

#include <fstream>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/box_mesh.hpp>

#include "support/paths.hpp"

namespace sinew::render {
namespace {

TEST(RunFrames, BoundarySurfaceNamesTheTetOfEveryTriangle)
{
    const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 0.5, 0.25), Vec3i(3, 2, 2));
    const BoundarySurface s = boundary_surface(mesh.T);
    ASSERT_EQ(s.owner.size(), s.F.rows());
    EXPECT_EQ(s.F.rows(), 2 * 2 * (3 * 2 + 3 * 2 + 2 * 2));
    for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
        ASSERT_GE(s.owner[f], 0);
        for (int k = 0; k < 3; ++k) {
            const auto tet = mesh.T.row(s.owner[f]);
            EXPECT_TRUE((tet.array() == s.F(f, k)).any()) << "triangle " << f;
        }
    }
}

TEST(RunFrames, ReadsAPvdCollection)
{
    const std::filesystem::path dir = testing::temp_dir("pvd");
    std::ofstream(dir / "frames.pvd") << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                                         "  <Collection>\n"
                                         "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frame_00000.vtu\"/>\n"
                                         "    <DataSet timestep=\"0.04\" group=\"\" part=\"0\" file=\"frame_00001.vtu\"/>\n"
                                         "  </Collection>\n</VTKFile>\n";
    const std::vector<PvdFrame> frames = read_pvd(dir / "frames.pvd");
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_DOUBLE_EQ(frames[1].time, 0.04);
    EXPECT_EQ(frames[1].file, dir / "frame_00001.vtu");
}

TEST(RunFrames, AMissingOrEmptyPvdIsAnErrorNamingIt)
{
    const std::filesystem::path dir = testing::temp_dir("pvd_bad");
    EXPECT_THROW((void)read_pvd(dir / "frames.pvd"), InputError);
    std::ofstream(dir / "empty.pvd") << "<VTKFile><Collection></Collection></VTKFile>\n";
    try {
        (void)read_pvd(dir / "empty.pvd");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("empty.pvd"), std::string::npos);
    }
}

TEST(RunFrames, ColourScalesSpanTheRun)
{
    const ColorScale d = color_scale_of("displacement", {(VecX(2) << 0, 0.1).finished(), (VecX(1) << 0.3).finished()}, {});
    EXPECT_EQ(d.map, ColorMap::SEQUENTIAL);
    EXPECT_DOUBLE_EQ(d.min, 0);
    EXPECT_DOUBLE_EQ(d.max, 0.3);
    const ColorScale j = color_scale_of("J", {(VecX(2) << 0.9, 1.05).finished()}, {});
    EXPECT_EQ(j.map, ColorMap::DIVERGING);
    EXPECT_NEAR(j.min, 0.9, 1e-12);
    EXPECT_NEAR(j.max, 1.1, 1e-12);
    const ColorScale r = color_scale_of("region", {(VecX(3) << 2, 0, 2).finished()}, {});
    EXPECT_EQ(r.map, ColorMap::CATEGORICAL);
    EXPECT_EQ(r.categories, (std::vector<int>{0, 2}));
    const ColorScale ranks = color_scale_of("rank", {(VecX(3) << 1, 0, 1).finished(), (VecX(1) << 3).finished()}, {});
    EXPECT_EQ(ranks.map, ColorMap::CATEGORICAL);
    EXPECT_EQ(ranks.categories, (std::vector<int>{0, 1, 3}));
    const ColorScale fixed = color_scale_of("energy_density", {(VecX(1) << 5).finished()}, std::pair{1.0, 2.0});
    EXPECT_DOUBLE_EQ(fixed.min, 1);
    EXPECT_DOUBLE_EQ(fixed.max, 2);
}

// A distributed run's joined frame pieces carry each tet's rank: each boundary triangle shows
// its tet's; a frame without them (a serial run, or gathered frames) says where they come from.
TEST(RunFrames, TheRankFieldColoursEachTriangleByItsTetsRank)
{
    mesh::TetMesh frame = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 0.5, 0.25), Vec3i(3, 2, 2));
    const BoundarySurface boundary = boundary_surface(frame.T);
    try {
        (void)frame_surface(frame, boundary, "rank", "run/frame_00000.vtu");
        FAIL() << "no rank array";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("run/frame_00000.vtu"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("distributed_frames"), std::string::npos) << e.what();
    }
    VecX rank(frame.num_tets());
    for (Eigen::Index t = 0; t < rank.size(); ++t) rank[t] = static_cast<double>(t % 3);
    frame.cell_data["rank"] = rank;
    const Surface surface = frame_surface(frame, boundary, "rank", "run/frame_00000.vtu");
    EXPECT_EQ(surface.location, FieldLocation::FACE);
    ASSERT_EQ(surface.values.size(), boundary.F.rows());
    for (Eigen::Index f = 0; f < boundary.F.rows(); ++f) EXPECT_EQ(surface.values[f], rank[boundary.owner[f]]);
}

}  // namespace
}  // namespace sinew::render
