#include <sinew/mesh/read_tetgen.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/mesh/scanner.hpp>

namespace sinew::mesh {
namespace {

using detail::Scanner;

// The numbers of a header line; an absent trailing number takes its TetGen default.
struct Header {
    long long values[4];
    std::size_t found;
};

Header read_header(Scanner& s, std::size_t max_values, std::string_view what)
{
    s.skip_space();
    if (s.at_end()) s.fail("the {} file is empty", what);
    std::string_view tok[4];
    Header header{{0, 0, 0, 0}, s.tokens_on_line(tok, max_values)};
    if (header.found > max_values)
        s.fail("the {} header has {} numbers; expected at most {}", what, header.found,
               max_values);
    for (std::size_t i = 0; i < header.found; ++i)
        header.values[i] = s.integer(tok[i], fmt::format("a number in the {} header", what));
    return header;
}

// Reads the tokens of one entry line; throws if the file ends or the count differs.
void entry_line(Scanner& s, std::vector<std::string_view>& tok, int index, int count,
                std::string_view what, std::string_view layout)
{
    s.skip_space();
    if (s.at_end()) s.fail("unexpected end of file: {} of {} {} read", index, count, what);
    const std::size_t found = s.tokens_on_line(tok.data(), tok.size());
    if (found != tok.size())
        s.fail("expected {} numbers ({}), found {}", tok.size(), layout, found);
}

}  // namespace

TetMesh read_tetgen(const std::filesystem::path& path)
{
    std::filesystem::path node_path = path;
    std::filesystem::path ele_path = path;
    node_path.replace_extension(".node");
    ele_path.replace_extension(".ele");
    std::string extension = path.extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::filesystem::path& other = extension == ".ele" ? node_path : ele_path;
    if (!std::filesystem::exists(path)) throw InputError(path, 0, "the file does not exist");
    if (!std::filesystem::exists(other))
        throw InputError(path, 0,
                         fmt::format("a TetGen mesh needs both .node and .ele files, but {} "
                                     "does not exist",
                                     other.string()));
    return parse_tetgen(detail::read_file_contents(node_path), node_path,
                        detail::read_file_contents(ele_path), ele_path);
}

TetMesh parse_tetgen(std::string_view node_text, const std::filesystem::path& node_source,
                     std::string_view ele_text, const std::filesystem::path& ele_source)
{
    TetMesh mesh;
    int first_point = 0;
    {
        Scanner s(node_source, node_text, '#');
        const Header header = read_header(s, 4, ".node");
        if (header.values[0] < 0 || header.values[0] > INT_MAX)
            s.fail("invalid number of points: {}", header.values[0]);
        const int n = static_cast<int>(header.values[0]);
        if (n == 0) s.fail("the .node file has no points");
        const long long dimension = header.found > 1 ? header.values[1] : 3;
        if (dimension != 3)
            s.fail("dimension {} is not supported: Sinew reads 3-D meshes", dimension);
        const long long num_attributes = header.values[2];
        const long long num_markers = header.values[3];
        if (num_attributes < 0 || num_attributes > 1000)
            s.fail("invalid number of point attributes: {}", num_attributes);
        if (num_markers != 0 && num_markers != 1)
            s.fail("the number of boundary markers must be 0 or 1, found {}", num_markers);

        std::vector<std::string_view> tok(
            static_cast<std::size_t>(4 + num_attributes + num_markers));
        const std::string layout = fmt::format(
            "index, x, y, z, {} attribute{}, {} boundary marker{}", num_attributes,
            num_attributes == 1 ? "" : "s", num_markers, num_markers == 1 ? "" : "s");
        // A point line takes at least 2 bytes per number: reserve no more than that allows.
        mesh.X.resize(std::min<Eigen::Index>(n, static_cast<Eigen::Index>(s.remaining() / 8 + 1)),
                      3);
        for (int i = 0; i < n; ++i) {
            entry_line(s, tok, i, n, "points", layout);
            const long long index = s.integer(tok[0], "a point index");
            if (i == 0) {
                if (index != 0 && index != 1)
                    s.fail("the first point has index {}; TetGen numbers points from 0 or 1",
                           index);
                first_point = static_cast<int>(index);
            } else if (index != first_point + i) {
                s.fail("point {} is out of sequence: expected index {}", index, first_point + i);
            }
            if (i >= mesh.X.rows()) s.fail("unexpected data: more points than the file can hold");
            for (int k = 0; k < 3; ++k) mesh.X(i, k) = s.real(tok[1 + k], "a coordinate");
            for (std::size_t k = 4; k < tok.size(); ++k) s.real(tok[k], "a point attribute");
        }
    }
    {
        Scanner s(ele_source, ele_text, '#');
        const Header header = read_header(s, 3, ".ele");
        if (header.values[0] < 0 || header.values[0] > INT_MAX)
            s.fail("invalid number of tetrahedra: {}", header.values[0]);
        const int n = static_cast<int>(header.values[0]);
        if (n == 0) s.fail("the .ele file has no tetrahedra");
        const long long nodes_per_tet = header.found > 1 ? header.values[1] : 4;
        if (nodes_per_tet == 10)
            s.fail("second-order tetrahedra (10 nodes per tet) are not supported: Sinew "
                   "simulates linear 4-node tetrahedra; run TetGen without -o2");
        if (nodes_per_tet != 4)
            s.fail("expected 4 nodes per tetrahedron, found {}", nodes_per_tet);
        const long long num_attributes = header.values[2];
        if (num_attributes < 0 || num_attributes > 1000)
            s.fail("invalid number of tet attributes: {}", num_attributes);

        const int nv = static_cast<int>(mesh.X.rows());
        std::vector<std::string_view> tok(static_cast<std::size_t>(5 + num_attributes));
        const std::string layout =
            fmt::format("index, 4 point indices, {} attribute{}", num_attributes,
                        num_attributes == 1 ? "" : "s");
        // A tet line takes at least 10 bytes: reserve no more than that allows.
        const auto rows =
            std::min<Eigen::Index>(n, static_cast<Eigen::Index>(s.remaining() / 10 + 1));
        mesh.T.resize(rows, 4);
        mesh.region = VecXi::Zero(rows);
        long long first_tet = 0;
        for (int i = 0; i < n; ++i) {
            entry_line(s, tok, i, n, "tetrahedra", layout);
            const long long index = s.integer(tok[0], "a tet index");
            if (i == 0) {
                if (index != 0 && index != 1)
                    s.fail("the first tet has index {}; TetGen numbers tets from 0 or 1", index);
                first_tet = index;
            } else if (index != first_tet + i) {
                s.fail("tet {} is out of sequence: expected index {}", index, first_tet + i);
            }
            if (i >= mesh.T.rows()) s.fail("unexpected data: more tets than the file can hold");
            for (int k = 0; k < 4; ++k) {
                const long long v = s.integer(tok[1 + k], "a point index");
                if (v < first_point || v >= first_point + nv)
                    s.fail("tet {} refers to point {} but the .node file numbers its {} points "
                           "from {} to {}",
                           index, v, nv, first_point, first_point + nv - 1);
                mesh.T(i, k) = static_cast<int>(v - first_point);
            }
            if (num_attributes > 0) {
                const double region = s.real(tok[5], "the region attribute");
                if (region != std::floor(region) || std::abs(region) > INT_MAX)
                    s.fail("the region attribute must be an integer, found {}", tok[5]);
                mesh.region(i) = static_cast<int>(region);
            }
            for (std::size_t k = 6; k < tok.size(); ++k) s.real(tok[k], "a tet attribute");
        }
    }
    return mesh;
}

}  // namespace sinew::mesh
