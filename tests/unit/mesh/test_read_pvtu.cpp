// A .pvtu's pieces join into the whole mesh: by vertex_id and element_id (as `sinew run`
// writes pieces) exactly the serial mesh, its numbering included; without them by equal
// points, the same tets up to a renumbering of the vertices. Bad parallel files are refused,
// naming the file and the problem.

#include <sinew/mesh/read_vtk.hpp>

#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/output/vtu_writer.hpp>

#include "support/paths.hpp"

namespace sinew::mesh {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct PieceOptions {
    bool vertex_ids = true;
    bool element_ids = true;
};

/// The whole mesh's fields: a displacement per point, an energy and a region per cell.
struct WholeFrame {
    TetMesh mesh;
    std::vector<double> displacement;  // #V × 3
    std::vector<double> energy;        // #T
};

WholeFrame whole_frame()
{
    WholeFrame f;
    f.mesh = box_mesh({0, 0, 0}, {1, 0.2, 0.2}, {6, 2, 2});
    for (Eigen::Index v = 0; v < f.mesh.X.rows(); ++v)
        for (int c = 0; c < 3; ++c) f.displacement.push_back(0.01 * (c + 1) * f.mesh.X(v, 0) + 1e-3 * v);
    for (Eigen::Index e = 0; e < f.mesh.T.rows(); ++e) f.energy.push_back(1.5 * static_cast<double>(e) + 0.25);
    f.mesh.region = VecXi::Zero(f.mesh.T.rows());
    for (Eigen::Index e = 0; e < f.mesh.T.rows(); ++e) f.mesh.region[e] = e % 3 == 0 ? 7 : 2;
    return f;
}

/// Writes the frame as pieces of these elements each (as Simulation::write_frame does), and
/// the .pvtu naming them; returns the .pvtu.
fs::path write_pieces(const fs::path& dir, const WholeFrame& f, const std::vector<std::vector<int>>& parts,
                      const PieceOptions& options = {})
{
    fs::create_directories(dir / "frame_00003");
    std::vector<std::string> files;
    output::VtuArrays arrays;
    for (std::size_t r = 0; r < parts.size(); ++r) {
        std::vector<int> local_of(static_cast<std::size_t>(f.mesh.num_vertices()), -1), vertices;
        Tets T(static_cast<Eigen::Index>(parts[r].size()), 4);
        for (std::size_t k = 0; k < parts[r].size(); ++k)
            for (int j = 0; j < 4; ++j) {
                const int v = f.mesh.T(parts[r][k], j);
                if (local_of[static_cast<std::size_t>(v)] < 0) {
                    local_of[static_cast<std::size_t>(v)] = static_cast<int>(vertices.size());
                    vertices.push_back(v);
                }
                T(static_cast<Eigen::Index>(k), j) = local_of[static_cast<std::size_t>(v)];
            }
        Points x(static_cast<Eigen::Index>(vertices.size()), 3);
        std::vector<double> u, ids, energy;
        std::vector<int> region, element_id;
        for (std::size_t i = 0; i < vertices.size(); ++i) {
            x.row(static_cast<Eigen::Index>(i)) = f.mesh.X.row(vertices[i]);
            for (int c = 0; c < 3; ++c) u.push_back(f.displacement[3 * static_cast<std::size_t>(vertices[i]) + c]);
            ids.push_back(vertices[i]);
        }
        for (int e : parts[r]) {
            energy.push_back(f.energy[static_cast<std::size_t>(e)]);
            region.push_back(f.mesh.region[e]);
            element_id.push_back(e);
        }
        std::vector<output::Field> point_fields = {{"displacement", 3, u}};
        if (options.vertex_ids) point_fields.push_back({"vertex_id", 1, ids});
        const std::vector<output::Field> cell_fields = {{"energy_density", 1, energy}};
        std::vector<output::IntField> int_fields = {{"region", region}, {"rank", std::vector<int>(region.size(), static_cast<int>(r))}};
        if (options.element_ids) int_fields.push_back({"element_id", element_id});
        files.push_back(fmt::format("frame_00003/piece_{:04d}.vtu", r));
        output::write_vtu(dir / files.back(), x, T, point_fields, cell_fields, int_fields);
        arrays = output::vtu_arrays(point_fields, cell_fields, int_fields);
    }
    output::write_pvtu(dir / "frame_00003.pvtu", arrays, files);
    return dir / "frame_00003.pvtu";
}

/// Elements 0 … #T − 1 dealt to `count` parts in an interleaved way (so each part's elements
/// and points are out of the serial order).
std::vector<std::vector<int>> interleaved(int num_tets, int count)
{
    std::vector<std::vector<int>> parts(static_cast<std::size_t>(count));
    for (int e = 0; e < num_tets; ++e) parts[static_cast<std::size_t>((e / 5) % count)].push_back(e);
    return parts;
}

TEST(ReadPvtu, PiecesWithTheirIdsJoinIntoTheWholeMeshWithItsNumbering)
{
    const fs::path dir = testing::temp_dir("read_pvtu_ids");
    const WholeFrame f = whole_frame();
    const TetMesh joined = read_pvtu(write_pieces(dir, f, interleaved(f.mesh.num_tets(), 3)));

    ASSERT_EQ(joined.num_vertices(), f.mesh.num_vertices());
    ASSERT_EQ(joined.num_tets(), f.mesh.num_tets());
    EXPECT_TRUE(joined.X == f.mesh.X);
    EXPECT_TRUE(joined.T == f.mesh.T);
    EXPECT_TRUE(joined.region == f.mesh.region);
    ASSERT_TRUE(joined.point_data.count("displacement"));
    for (Eigen::Index v = 0; v < joined.X.rows(); ++v)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(joined.point_data.at("displacement")(v, c), f.displacement[3 * static_cast<std::size_t>(v) + c]);
    ASSERT_TRUE(joined.cell_data.count("energy_density"));
    for (Eigen::Index e = 0; e < joined.T.rows(); ++e)
        EXPECT_EQ(joined.cell_data.at("energy_density")[e], f.energy[static_cast<std::size_t>(e)]);
    // The numbering arrays are consumed; the rank stays, for colouring by it.
    EXPECT_FALSE(joined.point_data.count("vertex_id"));
    EXPECT_FALSE(joined.cell_data.count("element_id"));
    ASSERT_TRUE(joined.cell_data.count("rank"));
    EXPECT_EQ(joined.cell_data.at("rank")[5], 1);

    // read_mesh takes .pvtu too (sinew convert, a scene's mesh file), validated.
    const TetMesh through_read_mesh = read_mesh(dir / "frame_00003.pvtu");
    EXPECT_TRUE(through_read_mesh.T == f.mesh.T);
    EXPECT_TRUE(read_vtu_or_pvtu(dir / "frame_00003.pvtu").X == f.mesh.X);
}

TEST(ReadPvtu, PiecesWithoutIdsJoinByEqualPoints)
{
    const fs::path dir = testing::temp_dir("read_pvtu_no_ids");
    const WholeFrame f = whole_frame();
    const TetMesh joined =
        read_pvtu(write_pieces(dir, f, interleaved(f.mesh.num_tets(), 2), {.vertex_ids = false, .element_ids = false}));
    // Every shared point once; the cells in piece order, each with the same corners.
    ASSERT_EQ(joined.num_vertices(), f.mesh.num_vertices());
    const std::vector<std::vector<int>> parts = interleaved(f.mesh.num_tets(), 2);
    Eigen::Index at = 0;
    for (const std::vector<int>& part : parts)
        for (int e : part) {
            for (int j = 0; j < 4; ++j) {
                EXPECT_TRUE(joined.X.row(joined.T(at, j)) == f.mesh.X.row(f.mesh.T(e, j))) << "cell " << e;
                for (int c = 0; c < 3; ++c)
                    EXPECT_EQ(joined.point_data.at("displacement")(joined.T(at, j), c),
                              f.displacement[3 * static_cast<std::size_t>(f.mesh.T(e, j)) + c]);
            }
            EXPECT_EQ(joined.region[at], f.mesh.region[e]);
            ++at;
        }
}

/// The InputError message read_pvtu gives for `path`, or "" when it reads.
std::string error_of(const fs::path& path)
{
    try {
        read_pvtu(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(ReadPvtu, BadParallelFilesAreRefusedNamingTheFileAndTheProblem)
{
    const fs::path dir = testing::temp_dir("read_pvtu_bad");
    const WholeFrame f = whole_frame();
    const std::vector<std::vector<int>> parts = interleaved(f.mesh.num_tets(), 2);
    const fs::path pvtu = write_pieces(dir, f, parts);

    // A missing piece: the .pvtu and the line of its <Piece>.
    fs::rename(dir / "frame_00003" / "piece_0001.vtu", dir / "moved.vtu");
    EXPECT_THAT(error_of(pvtu), HasSubstr("piece_0001.vtu does not exist"));
    EXPECT_THAT(error_of(pvtu), HasSubstr(pvtu.string() + ":"));
    fs::rename(dir / "moved.vtu", dir / "frame_00003" / "piece_0001.vtu");
    EXPECT_EQ(error_of(pvtu), "");

    // An element in two pieces.
    std::vector<std::vector<int>> twice = parts;
    twice[1].push_back(parts[0].front());
    const fs::path overlapping = write_pieces(dir / "twice", f, twice);
    EXPECT_THAT(error_of(overlapping), HasSubstr(fmt::format("element_id {} is also in", parts[0].front())));

    // Pieces that disagree on their arrays.
    write_pieces(dir / "mixed", f, parts);
    write_pieces(dir / "plain", f, parts, {.vertex_ids = false});
    fs::copy_file(dir / "plain" / "frame_00003" / "piece_0001.vtu", dir / "mixed" / "frame_00003" / "piece_0001.vtu",
                  fs::copy_options::overwrite_existing);
    EXPECT_THAT(error_of(dir / "mixed" / "frame_00003.pvtu"), HasSubstr("holds other arrays than the first piece"));

    // Pieces of two different frames: their shared vertices disagree.
    WholeFrame moved = f;
    moved.mesh.X.col(1).array() += 0.01;
    write_pieces(dir / "moved", moved, parts);
    write_pieces(dir / "spliced", f, parts);
    fs::copy_file(dir / "moved" / "frame_00003" / "piece_0001.vtu", dir / "spliced" / "frame_00003" / "piece_0001.vtu",
                  fs::copy_options::overwrite_existing);
    EXPECT_THAT(error_of(dir / "spliced" / "frame_00003.pvtu"), HasSubstr("at another position"));

    // Not a parallel file; a piece without its Source.
    EXPECT_THAT(error_of(dir / "frame_00003" / "piece_0000.vtu"), HasSubstr("a .pvtu is a PUnstructuredGrid"));
    std::ofstream(dir / "no_source.pvtu") << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\">\n"
                                             "<PUnstructuredGrid>\n<Piece/>\n</PUnstructuredGrid>\n</VTKFile>\n";
    EXPECT_THAT(error_of(dir / "no_source.pvtu"), HasSubstr(":4"));
    EXPECT_THAT(error_of(dir / "no_source.pvtu"), HasSubstr("has no Source"));
    std::ofstream(dir / "empty.pvtu") << "<VTKFile type=\"PUnstructuredGrid\"><PUnstructuredGrid/></VTKFile>";
    EXPECT_THAT(error_of(dir / "empty.pvtu"), HasSubstr("no <Piece Source="));
}

}  // namespace
}  // namespace sinew::mesh
