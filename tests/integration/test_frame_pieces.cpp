// Frames written as pieces (output.distributed_frames = "pieces") in one process: one piece is
// the whole frame, value for value, with a .pvtu naming it in frames.pvd; a piece of some
// elements holds exactly those elements and the points they use; the key is refused, naming
// it, where it cannot apply.

#include <fstream>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/error.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

#include "support/paths.hpp"

namespace sinew::simulation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::read_text;

/// Every Source / file attribute of `tag` elements in `xml`, in order.
std::vector<std::string> attributes(const std::string& xml, const std::string& tag, const std::string& attribute)
{
    const std::regex pattern("<" + tag + "[^>]* " + attribute + "=\"([^\"]+)\"");
    std::vector<std::string> values;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), pattern); it != std::sregex_iterator(); ++it)
        values.push_back((*it)[1]);
    return values;
}

json patched(json document, const json& patch)
{
    document.merge_patch(patch);
    return document;
}

RunOptions into(const fs::path& directory, bool write_outputs = true, bool write_frame_piece = false)
{
    RunOptions options;
    options.output_directory = directory;
    options.write_outputs = write_outputs;
    options.write_frame_piece = write_frame_piece;
    return options;
}

/// A beam sagging under gravity for 2 steps, with stresses in the frames (point fields that
/// average over the elements around a vertex).
json beam(const std::string& distributed_frames)
{
    return patched(json::parse(R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [1, 0.2, 0.2], "cells": [5, 2, 2]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "loads": {"gravity": [0, -9.81, 0]},
        "time": {"dt": 0.02, "duration": 0.04},
        "output": {"obj": false}
    })"),
                   json{{"output", {{"distributed_frames", distributed_frames}}}});
}

TEST(FramePieces, OneProcessWritesOnePieceThatIsTheWholeFrame)
{
    const fs::path dir = testing::temp_dir("frame_pieces_one");
    Simulation gather(scene::scene_from_json(beam("gather")));
    gather.run(into(dir / "gather"));
    Simulation pieces(scene::scene_from_json(beam("pieces")));
    pieces.run(into(dir / "pieces"));

    EXPECT_FALSE(fs::exists(dir / "pieces" / "frame_00002.vtu")) << "no whole frames";
    EXPECT_TRUE(fs::exists(dir / "pieces" / "stats.csv"));
    EXPECT_EQ(attributes(read_text(dir / "pieces" / "frames.pvd"), "DataSet", "file"),
              (std::vector<std::string>{"frame_00000.pvtu", "frame_00001.pvtu", "frame_00002.pvtu"}));
    for (int frame = 0; frame <= 2; ++frame) {
        SCOPED_TRACE(frame);
        const std::string stem = fmt::format("frame_{:05d}", frame);
        const std::string pvtu = read_text(dir / "pieces" / (stem + ".pvtu"));
        ASSERT_EQ(attributes(pvtu, "Piece", "Source"), std::vector<std::string>{stem + "/piece_0000.vtu"});
        const mesh::TetMesh whole = mesh::read_vtu(dir / "gather" / (stem + ".vtu"));
        const mesh::TetMesh piece = mesh::read_vtu(dir / "pieces" / stem / "piece_0000.vtu");
        // All elements use all points, so the piece is the frame in its own numbering.
        EXPECT_EQ(piece.X, whole.X);
        EXPECT_EQ(piece.T, whole.T);
        ASSERT_EQ(piece.point_data.size(), whole.point_data.size() + 1) << "the frame's and vertex_id";
        for (const auto& [name, values] : whole.point_data) EXPECT_EQ(piece.point_data.at(name), values) << name;
        const MatX& vertex_ids = piece.point_data.at("vertex_id");
        for (Eigen::Index v = 0; v < vertex_ids.rows(); ++v) EXPECT_EQ(vertex_ids(v, 0), static_cast<double>(v));
        // Read back as a .pvtu, it is the whole frame.
        const mesh::TetMesh joined = mesh::read_pvtu(dir / "pieces" / (stem + ".pvtu"));
        EXPECT_EQ(joined.X, whole.X);
        EXPECT_EQ(joined.T, whole.T);
        for (const auto& [name, values] : whole.point_data) EXPECT_EQ(joined.point_data.at(name), values) << name;
        for (const auto& [name, values] : whole.cell_data) EXPECT_EQ(piece.cell_data.at(name), values) << name;
        const VecX& ids = piece.cell_data.at("element_id");
        for (Eigen::Index e = 0; e < ids.size(); ++e) EXPECT_EQ(ids[e], static_cast<double>(e));
        EXPECT_EQ(piece.cell_data.at("rank"), VecX(VecX::Zero(ids.size())));
        // The .pvtu declares every array the piece holds.
        for (const auto& [name, values] : piece.point_data)
            EXPECT_THAT(pvtu, ::testing::HasSubstr("Name=\"" + name + "\"")) << name;
        for (const auto& [name, values] : piece.cell_data)
            EXPECT_THAT(pvtu, ::testing::HasSubstr("Name=\"" + name + "\"")) << name;
    }
}

TEST(FramePieces, APieceHoldsItsElementsAndTheirPointsOnly)
{
    const fs::path dir = testing::temp_dir("frame_pieces_part");
    Simulation gather(scene::scene_from_json(beam("gather")));
    gather.run(into(dir / "gather"));

    // Piece 1 of 2, the elements on the far half of the beam, written by a process that writes
    // nothing else (another rank of a distributed run).
    Simulation pieces(scene::scene_from_json(beam("pieces")));
    const mesh::TetMesh& rest = pieces.model().mesh();
    std::vector<int> far;
    for (int e = 0; e < rest.num_tets(); ++e)
        if (rest.X.row(rest.T(e, 0)).x() + rest.X.row(rest.T(e, 1)).x() > 1.0) far.push_back(e);
    ASSERT_GT(far.size(), 0u);
    ASSERT_LT(far.size(), static_cast<std::size_t>(rest.num_tets()));
    pieces.set_frame_piece({.index = 1, .count = 2, .elements = far, .wait_for_pieces = {}});
    pieces.run(into(dir / "pieces", false, true));
    for (const char* name : {"frames.pvd", "frame_00002.pvtu", "stats.csv", "frame_00002/piece_0000.vtu"})
        EXPECT_FALSE(fs::exists(dir / "pieces" / name)) << name;

    const mesh::TetMesh whole = mesh::read_vtu(dir / "gather" / "frame_00002.vtu");
    const mesh::TetMesh piece = mesh::read_vtu(dir / "pieces" / "frame_00002" / "piece_0001.vtu");
    ASSERT_EQ(piece.num_tets(), static_cast<int>(far.size()));
    const VecX& ids = piece.cell_data.at("element_id");
    std::vector<bool> used(static_cast<std::size_t>(piece.num_vertices()), false);
    for (int i = 0; i < piece.num_tets(); ++i) {
        const int e = far[static_cast<std::size_t>(i)];
        EXPECT_EQ(ids[i], e);
        EXPECT_EQ(piece.cell_data.at("rank")[i], 1);
        EXPECT_EQ(piece.cell_data.at("J")[i], whole.cell_data.at("J")[e]);
        for (int a = 0; a < 4; ++a) {
            used[static_cast<std::size_t>(piece.T(i, a))] = true;
            EXPECT_EQ(piece.X.row(piece.T(i, a)), whole.X.row(whole.T(e, a)));
            EXPECT_EQ(piece.point_data.at("displacement").row(piece.T(i, a)),
                      whole.point_data.at("displacement").row(whole.T(e, a)));
        }
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "a point no element of the piece uses";

    EXPECT_THROW(pieces.set_frame_piece({.index = 2, .count = 2, .elements = far, .wait_for_pieces = {}}), Error);
    EXPECT_THROW(pieces.set_frame_piece({.index = 0, .count = 1, .elements = {3, 2}, .wait_for_pieces = {}}), Error);
    EXPECT_THROW(pieces.set_frame_piece({.index = 0, .count = 1, .elements = {rest.num_tets()}, .wait_for_pieces = {}}),
                 Error);
}

TEST(FramePieces, RefusedNamingTheKeyWhereNoVtuFramesAreWhole)
{
    auto refused = [](const json& change) {
        try {
            scene::scene_from_json(patched(beam("pieces"), change));
        } catch (const SceneError& e) {
            return e.json_path();
        }
        return std::string("accepted");
    };
    EXPECT_EQ(refused(json::object()), "accepted");
    EXPECT_EQ(refused({{"output", {{"vtu", false}}}}), "/output/distributed_frames");
    // Pictures during the run draw the joined .pvtu frames (rank 0 renders them as they appear).
    EXPECT_EQ(refused({{"output", {{"render", json::object()}}}}), "accepted");
    EXPECT_EQ(refused({{"output", {{"distributed_frames", "scatter"}}}}), "/output/distributed_frames");
}

}  // namespace
}  // namespace sinew::simulation
