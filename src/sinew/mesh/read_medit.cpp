#include <sinew/mesh/read_medit.hpp>

#include <algorithm>
#include <climits>
#include <string_view>
#include <vector>

#include <sinew/mesh/scanner.hpp>

namespace sinew::mesh {
namespace {

using detail::is_keyword;
using detail::quote_token;
using detail::Scanner;

// Each entry needs at least one character and one separator per number, so a count larger
// than this bound cannot be honest; reserving only up to it keeps a hostile count from
// allocating gigabytes before the reader notices the file is short.
std::size_t plausible(int count, std::size_t remaining, std::size_t numbers_per_entry)
{
    return std::min<std::size_t>(static_cast<std::size_t>(count),
                                 remaining / (2 * numbers_per_entry) + 1);
}

// Volume cells other than linear tets: skipping them would silently lose part of the body.
bool is_other_volume_section(std::string_view keyword)
{
    return (keyword.rfind("Tetrahedra", 0) == 0 && keyword != "Tetrahedra") ||
           keyword.rfind("Hexahedra", 0) == 0 || keyword.rfind("Prisms", 0) == 0 ||
           keyword.rfind("Pyramids", 0) == 0;
}

// Skips the entries of a section this reader does not use: everything up to the next keyword.
// Token-based rather than line-based, so no table of entry sizes per section is needed.
void skip_section(Scanner& s)
{
    for (;;) {
        const Scanner::Mark before = s.mark();
        const std::string_view token = s.token();
        if (token.empty()) return;
        if (is_keyword(token)) {
            s.reset(before);
            return;
        }
    }
}

// Reads the line of entry `index` (0-based) of the `count` in `section` into `tokens`; fails
// when the file or the section ends early or the line does not hold `expected` numbers.
void entry_line(Scanner& s, std::string_view section, std::string_view what_plural, int index,
                int count, std::string_view* tokens, std::size_t expected,
                std::string_view expected_text)
{
    s.skip_space();
    if (s.at_end())
        s.fail("unexpected end of file in {}: {} of {} {} read", section, index, count,
               what_plural);
    const std::size_t found = s.tokens_on_line(tokens, expected);
    if (is_keyword(tokens[0]))
        s.fail("the {} section ends at {} after {} of {} {}: its count is wrong or the file is "
               "truncated",
               section, quote_token(tokens[0]), index, count, what_plural);
    if (found != expected)
        s.fail("{} {}: expected {}, found {} numbers", section == "Vertices" ? "vertex" : "tet",
               index + 1, expected_text, found);
}

}  // namespace

TetMesh read_medit(const std::filesystem::path& path)
{
    return parse_medit(detail::read_file_contents(path), path);
}

TetMesh parse_medit(std::string_view text, const std::filesystem::path& source)
{
    Scanner s(source, text, '#');

    const std::string_view first = s.token();
    if (first.empty()) s.fail("the file is empty");
    if (first != "MeshVersionFormatted")
        s.fail("not an ASCII MEDIT mesh: expected 'MeshVersionFormatted' at the start, found {}",
               quote_token(first));
    // Versions 1–4 differ only in the widths of binary (.meshb) values, not in ASCII.
    const long long version = s.integer(s.token(), "the MeshVersionFormatted number");
    if (version < 1 || version > 4)
        s.fail("unsupported MeshVersionFormatted {}: expected 1, 2, 3 or 4", version);

    std::vector<double> xyz;
    std::vector<int> tets;
    std::vector<int> refs;
    int num_vertices = -1;
    bool have_tets = false;
    for (;;) {
        const std::string_view keyword = s.token();
        if (keyword.empty() || keyword == "End") break;
        if (!is_keyword(keyword))
            s.fail("expected a MEDIT keyword such as 'Vertices' or 'Tetrahedra', found {}",
                   quote_token(keyword));

        if (keyword == "Dimension") {
            const long long dimension = s.integer(s.token(), "the dimension");
            if (dimension != 3)
                s.fail("Dimension {} is not supported: Sinew reads 3-D meshes (Dimension 3)",
                       dimension);
        } else if (keyword == "Vertices") {
            if (num_vertices >= 0) s.fail("a second 'Vertices' section");
            const int n = s.count(s.token(), "the number of vertices");
            xyz.reserve(3 * plausible(n, s.remaining(), 4));
            std::string_view tok[4];
            for (int i = 0; i < n; ++i) {
                entry_line(s, "Vertices", "vertices", i, n, tok, 4,
                           "3 coordinates and a reference number");
                for (int k = 0; k < 3; ++k) xyz.push_back(s.real(tok[k], "a coordinate"));
                s.integer(tok[3], "the vertex reference number");
            }
            num_vertices = n;
        } else if (keyword == "Tetrahedra") {
            if (num_vertices < 0)
                s.fail("'Tetrahedra' comes before 'Vertices'; the vertices must come first");
            if (have_tets) s.fail("a second 'Tetrahedra' section");
            const int n = s.count(s.token(), "the number of tetrahedra");
            tets.reserve(4 * plausible(n, s.remaining(), 5));
            refs.reserve(plausible(n, s.remaining(), 5));
            std::string_view tok[5];
            for (int i = 0; i < n; ++i) {
                entry_line(s, "Tetrahedra", "tetrahedra", i, n, tok, 5,
                           "4 vertex indices and a reference number");
                for (int k = 0; k < 4; ++k) {
                    const long long v = s.integer(tok[k], "vertex index");
                    if (v < 1 || v > num_vertices)
                        s.fail("tet {} refers to vertex {} but the file has {} vertices (MEDIT "
                               "numbers them from 1)",
                               i + 1, v, num_vertices);
                    tets.push_back(static_cast<int>(v - 1));
                }
                const long long ref = s.integer(tok[4], "the tet reference number");
                if (ref < INT_MIN || ref > INT_MAX)
                    s.fail("tet {}: reference number {} is out of range", i + 1, ref);
                refs.push_back(static_cast<int>(ref));
            }
            have_tets = true;
        } else if (is_other_volume_section(keyword)) {
            const int n = s.count(s.token(), fmt::format("the number of {}", keyword));
            const bool higher_order_tets = keyword.rfind("Tetrahedra", 0) == 0;
            if (n > 0)
                s.fail("the file has {} '{}' cell{}, which Sinew does not support: it simulates "
                       "linear tetrahedra ('Tetrahedra') only; {}",
                       n, keyword, n == 1 ? "" : "s",
                       higher_order_tets ? "export a first-order mesh"
                                         : "convert the mesh to tetrahedra");
        } else {
            skip_section(s);
        }
    }

    if (num_vertices < 0) throw InputError(source, 0, "the file has no 'Vertices' section");
    if (!have_tets)
        throw InputError(source, 0,
                         "the file has no 'Tetrahedra' section: it holds no volume mesh (a "
                         "surface mesh needs to be tetrahedralized first)");
    if (tets.empty()) throw InputError(source, 0, "the 'Tetrahedra' section is empty");

    TetMesh mesh;
    mesh.X = Eigen::Map<const Points>(xyz.data(), num_vertices, 3);
    mesh.T = Eigen::Map<const Tets>(tets.data(), static_cast<Eigen::Index>(refs.size()), 4);
    mesh.region = Eigen::Map<const VecXi>(refs.data(), static_cast<Eigen::Index>(refs.size()));
    return mesh;
}

}  // namespace sinew::mesh
