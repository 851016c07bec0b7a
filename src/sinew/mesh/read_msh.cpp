#include <sinew/mesh/read_msh.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <sinew/mesh/scanner.hpp>

namespace sinew::mesh {
namespace {

using detail::quote_token;
using detail::Scanner;

// Gmsh element types (Gmsh reference manual, "MSH file format", element types).
struct ElementType {
    int type;
    int num_nodes;
    int dimension;
    const char* name;
};

constexpr ElementType ELEMENT_TYPES[] = {
    {1, 2, 1, "2-node line"},
    {2, 3, 2, "3-node triangle"},
    {3, 4, 2, "4-node quadrangle"},
    {4, 4, 3, "4-node tetrahedron"},
    {5, 8, 3, "8-node hexahedron"},
    {6, 6, 3, "6-node prism"},
    {7, 5, 3, "5-node pyramid"},
    {8, 3, 1, "3-node second-order line"},
    {9, 6, 2, "6-node second-order triangle"},
    {10, 9, 2, "9-node second-order quadrangle"},
    {11, 10, 3, "10-node second-order tetrahedron"},
    {12, 27, 3, "27-node second-order hexahedron"},
    {13, 18, 3, "18-node second-order prism"},
    {14, 14, 3, "14-node second-order pyramid"},
    {15, 1, 0, "1-node point"},
    {16, 8, 2, "8-node second-order quadrangle"},
    {17, 20, 3, "20-node second-order hexahedron"},
    {18, 15, 3, "15-node second-order prism"},
    {19, 13, 3, "13-node second-order pyramid"},
    {20, 9, 2, "9-node third-order incomplete triangle"},
    {21, 10, 2, "10-node third-order triangle"},
    {22, 12, 2, "12-node fourth-order incomplete triangle"},
    {23, 15, 2, "15-node fourth-order triangle"},
    {24, 15, 2, "15-node fifth-order incomplete triangle"},
    {25, 21, 2, "21-node fifth-order triangle"},
    {26, 4, 1, "4-node third-order line"},
    {27, 5, 1, "5-node fourth-order line"},
    {28, 6, 1, "6-node fifth-order line"},
    {29, 20, 3, "20-node third-order tetrahedron"},
    {30, 35, 3, "35-node fourth-order tetrahedron"},
    {31, 56, 3, "56-node fifth-order tetrahedron"},
    {92, 64, 3, "64-node third-order hexahedron"},
    {93, 125, 3, "125-node fourth-order hexahedron"},
};

constexpr int TET4 = 4;

const ElementType* element_type(long long type)
{
    for (const ElementType& entry : ELEMENT_TYPES)
        if (entry.type == type) return &entry;
    return nullptr;
}

bool is_tetrahedron(long long type) { return type == 11 || (type >= 29 && type <= 31); }

class MshReader {
public:
    MshReader(const std::filesystem::path& path, std::string_view text) : m_s(path, text) {}
    TetMesh read();

private:
    void read_format();
    void read_physical_names();
    void read_entities();
    void read_nodes();
    void read_nodes_22();
    void read_nodes_41();
    void finish_nodes();
    void read_elements_22();
    void read_elements_41();
    void expect(std::string_view end_marker, std::string_view hint = {});

    void add_node(std::uint64_t tag, const double* xyz);
    std::uint64_t node_tag(std::string_view token) const;
    std::uint64_t element_tag(std::string_view token) const;
    int node_index(std::uint64_t element, std::uint64_t node) const;
    void add_tet(std::uint64_t element, const std::array<std::uint64_t, 4>& nodes,
                 long long region);
    int entity_region(long long dimension, long long entity) const;
    [[noreturn]] void unsupported(long long type) const;
    void skipped(long long type, long long count) { m_skipped[type] += count; }
    [[noreturn]] void ended_early(std::string_view section, std::string_view token, long long read,
                                  long long total, std::string_view items) const;

    Scanner m_s;
    bool m_v41 = false;
    bool m_binary = false;

    std::vector<std::uint64_t> m_node_tags;  // file order
    std::vector<double> m_node_xyz;          // file order
    bool m_have_nodes = false;
    // After $Nodes: tags in increasing order; the vertex index of a tag is its rank.
    std::vector<std::uint64_t> m_sorted_tags;
    std::vector<int> m_dense_index;  // tag − first tag → vertex index or −1, when tags are dense
    Points m_X;

    bool m_have_elements = false;
    std::vector<std::uint64_t> m_tet_tags;
    std::vector<int> m_tets;
    std::vector<int> m_regions;
    std::map<long long, long long> m_skipped;  // element type → count, for the no-tet message

    bool m_have_entities = false;
    std::map<std::pair<long long, long long>, int> m_entity_physical;  // (dim, tag) → physical
    std::map<int, std::string> m_names;
};

TetMesh MshReader::read()
{
    read_format();
    for (;;) {
        const std::string_view section = m_s.token();
        if (section.empty()) break;
        if (section[0] != '$')
            m_s.fail("expected a section header such as '$Nodes' or '$Elements', found {}",
                     quote_token(section));
        if (section == "$PhysicalNames") {
            read_physical_names();
        } else if (section == "$Entities" && m_v41) {
            read_entities();
        } else if (section == "$PartitionedEntities") {
            m_s.fail("partitioned meshes are not supported: re-export the mesh without "
                     "partitions");
        } else if (section == "$Nodes") {
            if (m_have_nodes) m_s.fail("a second $Nodes section");
            read_nodes();
        } else if (section == "$Elements") {
            if (!m_have_nodes) m_s.fail("$Elements comes before $Nodes");
            if (m_have_elements) m_s.fail("a second $Elements section");
            if (m_v41)
                read_elements_41();
            else
                read_elements_22();
            m_have_elements = true;
        } else if (section == "$MeshFormat") {
            m_s.fail("a second $MeshFormat section");
        } else {
            const std::string end = "$End" + std::string(section.substr(1));
            if (!m_s.skip_past(end))
                m_s.fail("section {} has no closing {}", quote_token(section), quote_token(end));
        }
    }

    const auto& file = m_s.file();
    if (!m_have_nodes) throw InputError(file, 0, "the file has no $Nodes section");
    if (!m_have_elements) throw InputError(file, 0, "the file has no $Elements section");
    if (m_tet_tags.empty()) {
        std::string found;
        for (const auto& [type, count] : m_skipped) {
            const ElementType* info = element_type(type);
            found += fmt::format("{}{} of type {}{}", found.empty() ? "" : ", ", count, type,
                                 info ? fmt::format(" ({})", info->name) : "");
        }
        throw InputError(file, 0,
                         fmt::format("no 4-node tetrahedra (Gmsh element type 4) in $Elements; "
                                     "it holds {}. Sinew needs a volume mesh",
                                     found.empty() ? "no elements" : "only " + found));
    }

    TetMesh mesh;
    mesh.X = std::move(m_X);
    const auto nt = static_cast<Eigen::Index>(m_tet_tags.size());
    mesh.T.resize(nt, 4);
    mesh.region.resize(nt);
    // Gmsh writes elements grouped by entity; ordering by tag makes 2.2 and 4.1 files of one
    // mesh agree and matches the numbering the user sees in Gmsh.
    std::vector<Eigen::Index> order(m_tet_tags.size());
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    if (!std::is_sorted(m_tet_tags.begin(), m_tet_tags.end()))
        std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
            return m_tet_tags[a] < m_tet_tags[b];
        });
    for (Eigen::Index t = 0; t < nt; ++t) {
        for (int k = 0; k < 4; ++k) mesh.T(t, k) = m_tets[4 * order[t] + k];
        mesh.region(t) = m_regions[order[t]];
    }
    mesh.region_names = std::move(m_names);
    return mesh;
}

void MshReader::read_format()
{
    const std::string_view first = m_s.token();
    if (first.empty()) m_s.fail("the file is empty");
    if (first == "$NOD" || first == "$NOE")
        m_s.fail("this is the Gmsh 1.0 format ('{}'), which is not supported: re-export the "
                 "mesh in format 2.2 or 4.1",
                 first);
    if (first != "$MeshFormat")
        m_s.fail("not a Gmsh mesh: expected '$MeshFormat' at the start, found {}",
                 quote_token(first));

    const std::string_view version = m_s.token();
    if (version == "2.2" || version == "2.1" || version == "2.0" || version == "2") {
        m_v41 = false;
    } else if (version == "4.1") {
        m_v41 = true;
    } else if (version == "4" || version == "4.0") {
        m_s.fail("Gmsh format 4.0 is not supported: re-export the mesh in format 4.1 or 2.2");
    } else {
        m_s.fail("unsupported Gmsh format version {}: Sinew reads 2.2 and 4.1",
                 quote_token(version));
    }
    const long long file_type = m_s.integer(m_s.token(), "the file type (0 ASCII, 1 binary)");
    if (file_type != 0 && file_type != 1)
        m_s.fail("the file type must be 0 (ASCII) or 1 (binary), found {}", file_type);
    m_binary = file_type == 1;
    const long long data_size = m_s.integer(m_s.token(), "the data size");
    if (m_binary && data_size != 8)
        m_s.fail("binary data size {} is not supported: Sinew reads binary files with data size "
                 "8 (64-bit)",
                 data_size);
    if (m_binary) {
        m_s.end_text_line();
        const auto one = m_s.binary<std::int32_t>("the endianness check");
        if (one != 1) {
            std::uint32_t swapped = 0;
            const auto bits = static_cast<std::uint32_t>(one);
            for (int i = 0; i < 4; ++i) swapped |= ((bits >> (8 * i)) & 0xffu) << (8 * (3 - i));
            if (swapped != 1)
                m_s.fail("the binary endianness check must be the integer 1, found {}", one);
            m_s.set_swap_bytes(true);
        }
    }
    // skip_space before the end marker also copes with files that have no newline after the
    // binary check integer (some writers omit it).
    expect("$EndMeshFormat");
}

void MshReader::expect(std::string_view end_marker, std::string_view hint)
{
    const std::string_view token = m_s.token();
    if (token != end_marker)
        m_s.fail("expected '{}', found {}{}", end_marker,
                 token.empty() ? "the end of the file" : quote_token(token), hint);
}

void MshReader::ended_early(std::string_view section, std::string_view token, long long read,
                            long long total, std::string_view items) const
{
    m_s.fail("{} ends at {} after {} of the {} {} announced: the count in its header is wrong or "
             "the file is truncated",
             section, quote_token(token), read, total, items);
}

void MshReader::read_physical_names()
{
    const int n = m_s.count(m_s.token(), "the number of physical names");
    for (int i = 0; i < n; ++i) {
        m_s.skip_space();
        if (m_s.at_end())
            m_s.fail("unexpected end of file in $PhysicalNames: {} of {} names read", i, n);
        const std::string_view dim_token = m_s.token_on_line();
        if (dim_token[0] == '$') ended_early("$PhysicalNames", dim_token, i, n, "names");
        const long long dimension = m_s.integer(dim_token, "the dimension of a physical group");
        const long long tag = m_s.integer(m_s.token_on_line(), "a physical tag");
        std::string_view rest = m_s.rest_of_line();
        const auto start = rest.find_first_not_of(" \t\r");
        rest = start == std::string_view::npos ? std::string_view{} : rest.substr(start);
        std::string name;
        if (!rest.empty() && rest[0] == '"') {
            const auto close = rest.find('"', 1);
            if (close == std::string_view::npos)
                m_s.fail("the name of physical group {} has no closing quote", tag);
            name = std::string(rest.substr(1, close - 1));
        } else {
            name = std::string(rest.substr(0, rest.find_first_of(" \t\r")));
        }
        m_s.skip_rest_of_line();
        if (dimension == 3 && tag >= INT_MIN && tag <= INT_MAX)
            m_names[static_cast<int>(tag)] = name;
    }
    expect("$EndPhysicalNames");
}

void MshReader::read_entities()
{
    m_have_entities = true;
    std::array<std::uint64_t, 4> counts{};
    if (m_binary) {
        m_s.end_text_line();
        m_s.begin_binary();
        for (auto& c : counts) c = m_s.binary<std::uint64_t>("the entity counts");
    } else {
        const char* names[4] = {"points", "curves", "surfaces", "volumes"};
        for (int d = 0; d < 4; ++d)
            counts[d] = static_cast<std::uint64_t>(
                m_s.count(m_s.token(), fmt::format("the number of {} in $Entities", names[d])));
    }
    // Every entity takes at least one byte, so each loop below ends (by reading or by failing
    // at the end of the file) however large a hostile count is.
    for (int d = 0; d < 4; ++d) {
        for (std::uint64_t i = 0; i < counts[d]; ++i) {
            const int num_box = d == 0 ? 3 : 6;  // a point has x y z, others a bounding box
            long long tag = 0;
            long long physical = 0;
            if (m_binary) {
                tag = m_s.binary<std::int32_t>("an entity tag");
                m_s.skip_bytes(8 * num_box, "an entity's bounding box");
                const auto num_physical = m_s.binary<std::uint64_t>("a physical tag count");
                m_s.require_bytes(num_physical, 4, "$Entities", "physical tags");
                for (std::uint64_t j = 0; j < num_physical; ++j) {
                    const auto p = m_s.binary<std::int32_t>("a physical tag");
                    if (j == 0) physical = p;
                }
                if (d > 0) {
                    const auto num_bounding = m_s.binary<std::uint64_t>("a bounding count");
                    m_s.require_bytes(num_bounding, 4, "$Entities", "bounding entity tags");
                    m_s.skip_bytes(4 * num_bounding, "bounding entity tags");
                }
            } else {
                tag = m_s.integer(m_s.token(), "an entity tag");
                for (int k = 0; k < num_box; ++k) m_s.real(m_s.token(), "an entity coordinate");
                const int num_physical = m_s.count(m_s.token(), "the number of physical tags");
                for (int j = 0; j < num_physical; ++j) {
                    const long long p = m_s.integer(m_s.token(), "a physical tag");
                    if (j == 0) physical = p;
                }
                if (d > 0) {
                    const int num_bounding = m_s.count(m_s.token(), "the number of bounding "
                                                                    "entities");
                    for (int j = 0; j < num_bounding; ++j)
                        m_s.integer(m_s.token(), "a bounding entity tag");
                }
            }
            if (physical < INT_MIN || physical > INT_MAX)
                m_s.fail("physical tag {} is out of range", physical);
            m_entity_physical[{d, tag}] = static_cast<int>(physical);
        }
    }
    expect("$EndEntities", ": the entity counts in its header may be wrong");
}

void MshReader::add_node(std::uint64_t tag, const double* xyz)
{
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(xyz[k]))
            m_s.fail("a coordinate of node {} is not a finite number: {}", tag, xyz[k]);
    m_node_tags.push_back(tag);
    m_node_xyz.insert(m_node_xyz.end(), xyz, xyz + 3);
}

std::uint64_t MshReader::node_tag(std::string_view token) const
{
    const long long tag = m_s.integer(token, "a node tag");
    if (tag <= 0) m_s.fail("node tags must be positive, found {}", tag);
    return static_cast<std::uint64_t>(tag);
}

std::uint64_t MshReader::element_tag(std::string_view token) const
{
    const long long tag = m_s.integer(token, "an element tag");
    if (tag <= 0) m_s.fail("element tags must be positive, found {}", tag);
    return static_cast<std::uint64_t>(tag);
}

void MshReader::read_nodes()
{
    if (m_v41)
        read_nodes_41();
    else
        read_nodes_22();
    expect("$EndNodes", ": the node count in the $Nodes header may be wrong");
    finish_nodes();
    m_have_nodes = true;
}

void MshReader::read_nodes_22()
{
    const int n = m_s.count(m_s.token(), "the number of nodes");
    if (m_binary) {
        m_s.end_text_line();
        m_s.begin_binary();
        constexpr std::size_t bytes_per_node = 4 + 3 * 8;  // int tag, 3 doubles
        if (m_s.remaining() / bytes_per_node < static_cast<std::size_t>(n))
            m_s.fail("unexpected end of file in $Nodes: {} of {} nodes read",
                     m_s.remaining() / bytes_per_node, n);
        m_node_tags.reserve(n);
        m_node_xyz.reserve(3 * static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const auto tag = m_s.binary<std::int32_t>("a node tag");
            if (tag <= 0) m_s.fail("node tags must be positive, found {}", tag);
            double xyz[3];
            for (double& x : xyz) x = m_s.binary<double>("a node coordinate");
            add_node(static_cast<std::uint64_t>(tag), xyz);
        }
        return;
    }
    // Reserve no more than the file can hold ("t x y z" takes at least 8 bytes).
    m_node_tags.reserve(std::min<std::size_t>(n, m_s.remaining() / 8 + 1));
    m_node_xyz.reserve(3 * m_node_tags.capacity());
    std::string_view tok[4];
    for (int i = 0; i < n; ++i) {
        m_s.skip_space();
        if (m_s.at_end()) m_s.fail("unexpected end of file in $Nodes: {} of {} nodes read", i, n);
        const std::size_t found = m_s.tokens_on_line(tok, 4);
        if (tok[0][0] == '$') ended_early("$Nodes", tok[0], i, n, "nodes");
        if (found != 4)
            m_s.fail("expected a node tag and 3 coordinates, found {} numbers", found);
        const std::uint64_t tag = node_tag(tok[0]);
        double xyz[3];
        for (int k = 0; k < 3; ++k) xyz[k] = m_s.real(tok[k + 1], "a coordinate");
        add_node(tag, xyz);
    }
}

void MshReader::read_nodes_41()
{
    std::uint64_t num_blocks = 0;
    std::uint64_t total = 0;
    if (m_binary) {
        m_s.end_text_line();
        m_s.begin_binary();
        num_blocks = m_s.binary<std::uint64_t>("the $Nodes header");
        total = m_s.binary<std::uint64_t>("the $Nodes header");
        m_s.binary<std::uint64_t>("the $Nodes header");  // minimum and maximum tag: unused
        m_s.binary<std::uint64_t>("the $Nodes header");
        if (total > INT_MAX) m_s.fail("the number of nodes is too large: {}", total);
    } else {
        num_blocks = static_cast<std::uint64_t>(
            m_s.count(m_s.token(), "the number of entity blocks in $Nodes"));
        total = static_cast<std::uint64_t>(m_s.count(m_s.token(), "the number of nodes"));
        m_s.integer(m_s.token(), "the smallest node tag");
        m_s.integer(m_s.token(), "the largest node tag");
    }
    // A node takes at least 8 bytes in either encoding; reserve no more than the file can hold.
    m_node_tags.reserve(std::min<std::uint64_t>(total, m_s.remaining() / 8 + 1));
    m_node_xyz.reserve(3 * m_node_tags.capacity());

    std::uint64_t read = 0;
    for (std::uint64_t b = 0; b < num_blocks; ++b) {
        long long dimension = 0;
        long long parametric = 0;
        std::uint64_t m = 0;
        if (m_binary) {
            dimension = m_s.binary<std::int32_t>("a node block header");
            m_s.binary<std::int32_t>("a node block header");  // entity tag: unused for nodes
            parametric = m_s.binary<std::int32_t>("a node block header");
            m = m_s.binary<std::uint64_t>("a node block header");
        } else {
            m_s.skip_space();
            if (m_s.at_end())
                m_s.fail("unexpected end of file in $Nodes: {} of {} nodes read", read, total);
            const Scanner::Mark before = m_s.mark();
            const std::string_view first = m_s.token();
            if (first[0] == '$') {
                m_s.reset(before);
                ended_early("$Nodes", first, static_cast<long long>(read),
                            static_cast<long long>(total), "nodes");
            }
            dimension = m_s.integer(first, "the entity dimension of a node block");
            m_s.integer(m_s.token(), "the entity tag of a node block");
            parametric = m_s.integer(m_s.token(), "the parametric flag of a node block");
            m = static_cast<std::uint64_t>(
                m_s.count(m_s.token(), "the number of nodes in a block"));
        }
        if (dimension < 0 || dimension > 3)
            m_s.fail("a node block has entity dimension {}; expected 0 to 3", dimension);
        if (parametric != 0 && parametric != 1)
            m_s.fail("a node block has parametric flag {}; expected 0 or 1", parametric);
        if (m > total - read)
            m_s.fail("the node blocks hold more nodes than the {} the $Nodes header announces",
                     total);
        // Parametric nodes carry their (u, v, w) on the entity after x y z.
        const std::size_t per_node = 3 + (parametric ? static_cast<std::size_t>(dimension) : 0);
        if (m_binary) {
            m_s.require_bytes(m, 8 * (1 + per_node), "$Nodes", "nodes of a block");
            std::vector<std::uint64_t> tags(m);
            for (auto& tag : tags) {
                tag = m_s.binary<std::uint64_t>("a node tag");
                if (tag == 0) m_s.fail("node tags must be positive, found 0");
            }
            for (std::uint64_t j = 0; j < m; ++j) {
                double values[6];
                for (std::size_t k = 0; k < per_node; ++k)
                    values[k] = m_s.binary<double>("a node coordinate");
                add_node(tags[j], values);
            }
        } else {
            std::string_view tok[6];
            std::vector<std::uint64_t> tags;
            tags.reserve(std::min<std::uint64_t>(m, m_s.remaining() / 2 + 1));
            for (std::uint64_t j = 0; j < m; ++j) {
                m_s.skip_space();
                if (m_s.at_end())
                    m_s.fail("unexpected end of file in $Nodes: {} of {} nodes read", read, total);
                const std::size_t found = m_s.tokens_on_line(tok, 6);
                if (tok[0][0] == '$')
                    ended_early("$Nodes", tok[0], static_cast<long long>(read),
                                static_cast<long long>(total), "nodes");
                // Gmsh writes one tag per line, then the coordinates: a line of several
                // numbers here means the block's node count is wrong.
                if (found != 1)
                    m_s.fail("expected one node tag per line, found {} numbers: the node count "
                             "of this block may be wrong",
                             found);
                tags.push_back(node_tag(tok[0]));
            }
            for (std::uint64_t j = 0; j < m; ++j) {
                m_s.skip_space();
                if (m_s.at_end())
                    m_s.fail("unexpected end of file in $Nodes: {} of {} nodes read", read + j,
                             total);
                const std::size_t found = m_s.tokens_on_line(tok, 6);
                if (tok[0][0] == '$')
                    ended_early("$Nodes", tok[0], static_cast<long long>(read + j),
                                static_cast<long long>(total), "nodes");
                if (found != per_node)
                    m_s.fail("expected {} coordinates for node {}, found {} numbers", per_node,
                             tags[j], found);
                double values[6];
                for (std::size_t k = 0; k < per_node; ++k)
                    values[k] = m_s.real(tok[k], "a coordinate");
                add_node(tags[j], values);
            }
        }
        read += m;
    }
    if (read != total)
        m_s.fail("the $Nodes header announces {} nodes but its blocks hold {}", total, read);
}

void MshReader::finish_nodes()
{
    const std::size_t n = m_node_tags.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    if (!std::is_sorted(m_node_tags.begin(), m_node_tags.end()))
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return m_node_tags[a] < m_node_tags[b]; });
    m_sorted_tags.resize(n);
    m_X.resize(static_cast<Eigen::Index>(n), 3);
    for (std::size_t i = 0; i < n; ++i) {
        m_sorted_tags[i] = m_node_tags[order[i]];
        if (i > 0 && m_sorted_tags[i] == m_sorted_tags[i - 1])
            m_s.fail("node tag {} appears twice in $Nodes", m_sorted_tags[i]);
        for (int k = 0; k < 3; ++k)
            m_X(static_cast<Eigen::Index>(i), k) = m_node_xyz[3 * order[i] + k];
    }
    // A direct lookup table when tags are nearly contiguous (the usual case); otherwise a
    // binary search, so that a few huge tags cannot make the table absurdly large.
    if (n > 0 && m_sorted_tags.back() - m_sorted_tags.front() < 2 * n + 1024) {
        m_dense_index.assign(m_sorted_tags.back() - m_sorted_tags.front() + 1, -1);
        for (std::size_t i = 0; i < n; ++i)
            m_dense_index[m_sorted_tags[i] - m_sorted_tags.front()] = static_cast<int>(i);
    }
    m_node_tags = {};
    m_node_xyz = {};
}

int MshReader::node_index(std::uint64_t element, std::uint64_t node) const
{
    int index = -1;
    if (!m_sorted_tags.empty() && node >= m_sorted_tags.front() && node <= m_sorted_tags.back()) {
        if (!m_dense_index.empty()) {
            index = m_dense_index[node - m_sorted_tags.front()];
        } else {
            const auto it = std::lower_bound(m_sorted_tags.begin(), m_sorted_tags.end(), node);
            if (it != m_sorted_tags.end() && *it == node)
                index = static_cast<int>(it - m_sorted_tags.begin());
        }
    }
    if (index < 0)
        m_s.fail("element {} refers to node {}, which $Nodes does not define", element, node);
    return index;
}

void MshReader::add_tet(std::uint64_t element, const std::array<std::uint64_t, 4>& nodes,
                        long long region)
{
    if (region < INT_MIN || region > INT_MAX)
        m_s.fail("element {}: physical tag {} is out of range", element, region);
    m_tet_tags.push_back(element);
    for (std::uint64_t node : nodes) m_tets.push_back(node_index(element, node));
    m_regions.push_back(static_cast<int>(region));
}

int MshReader::entity_region(long long dimension, long long entity) const
{
    if (!m_have_entities) return 0;
    const auto it = m_entity_physical.find({dimension, entity});
    if (it == m_entity_physical.end())
        m_s.fail("an element block refers to {}-D entity {}, which $Entities does not define",
                 dimension, entity);
    return it->second;
}

void MshReader::unsupported(long long type) const
{
    const ElementType* info = element_type(type);
    const std::string name = info ? fmt::format(" ({})", info->name) : std::string();
    if (is_tetrahedron(type))
        m_s.fail("element type {}{} is not supported: Sinew simulates linear 4-node tetrahedra "
                 "(type 4) only; export a first-order mesh (Gmsh option -order 1)",
                 type, name);
    m_s.fail("element type {}{} is not supported: Sinew simulates 4-node tetrahedra (type 4) "
             "only; convert the mesh to tetrahedra",
             type, name);
}

void MshReader::read_elements_22()
{
    const int n = m_s.count(m_s.token(), "the number of elements");
    if (m_binary) {
        m_s.end_text_line();
        m_s.begin_binary();
        long long read = 0;
        while (read < n) {
            const auto type = m_s.binary<std::int32_t>("an element block header");
            const auto m = m_s.binary<std::int32_t>("an element block header");
            const auto num_tags = m_s.binary<std::int32_t>("an element block header");
            // m ≥ 1 also guarantees that this loop ends.
            if (m < 1 || m > n - read)
                m_s.fail("an element block of {} elements does not fit the {} elements the "
                         "$Elements header announces ({} read)",
                         m, n, read);
            if (num_tags < 0) m_s.fail("an element block has {} tags per element", num_tags);
            const ElementType* info = element_type(type);
            if (!info)
                m_s.fail("unknown element type {} in binary $Elements: its size is unknown, so "
                         "the rest of the file cannot be read",
                         type);
            if (info->dimension == 3 && type != TET4) unsupported(type);
            const std::uint64_t ints_per_element = 1 + static_cast<std::uint64_t>(num_tags) +
                                                   static_cast<std::uint64_t>(info->num_nodes);
            m_s.require_bytes(static_cast<std::uint64_t>(m), 4 * ints_per_element, "$Elements",
                              "elements of a block");
            if (type != TET4) {
                m_s.skip_bytes(4 * ints_per_element * static_cast<std::uint64_t>(m), "elements");
                skipped(type, m);
            } else {
                for (int j = 0; j < m; ++j) {
                    const auto tag = m_s.binary<std::int32_t>("an element tag");
                    if (tag <= 0) m_s.fail("element tags must be positive, found {}", tag);
                    long long region = 0;
                    for (int k = 0; k < num_tags; ++k) {
                        const auto value = m_s.binary<std::int32_t>("an element tag");
                        if (k == 0) region = value;
                    }
                    std::array<std::uint64_t, 4> nodes{};
                    for (auto& node : nodes) {
                        const auto value = m_s.binary<std::int32_t>("a node tag");
                        node = value > 0 ? static_cast<std::uint64_t>(value) : 0;
                    }
                    add_tet(static_cast<std::uint64_t>(tag), nodes, region);
                }
            }
            read += m;
        }
        expect("$EndElements", ": the element count in the $Elements header may be wrong");
        return;
    }

    for (int i = 0; i < n; ++i) {
        m_s.skip_space();
        if (m_s.at_end())
            m_s.fail("unexpected end of file in $Elements: {} of {} elements read", i, n);
        const std::string_view first = m_s.token_on_line();
        if (first[0] == '$') ended_early("$Elements", first, i, n, "elements");
        const std::uint64_t tag = element_tag(first);
        const long long type = m_s.integer(m_s.token_on_line(), "the element type");
        if (type != TET4) {
            const ElementType* info = element_type(type);
            if (is_tetrahedron(type) || (info && info->dimension == 3)) unsupported(type);
            skipped(type, 1);
            m_s.skip_rest_of_line();
            continue;
        }
        const int num_tags = m_s.count(m_s.token_on_line(), "the number of element tags");
        long long region = 0;
        for (int k = 0; k < num_tags; ++k) {
            const long long value = m_s.integer(m_s.token_on_line(), "an element tag");
            if (k == 0) region = value;
        }
        std::array<std::uint64_t, 4> nodes{};
        for (int k = 0; k < 4; ++k) {
            const std::string_view token = m_s.token_on_line();
            if (token.empty())
                m_s.fail("element {}: expected 4 node tags for a 4-node tetrahedron, found {}",
                         tag, k);
            nodes[k] = node_tag(token);
        }
        if (!m_s.token_on_line().empty())
            m_s.fail("element {}: more than 4 node tags for a 4-node tetrahedron", tag);
        add_tet(tag, nodes, region);
    }
    expect("$EndElements", ": the element count in the $Elements header may be wrong");
}

void MshReader::read_elements_41()
{
    std::uint64_t num_blocks = 0;
    std::uint64_t total = 0;
    if (m_binary) {
        m_s.end_text_line();
        m_s.begin_binary();
        num_blocks = m_s.binary<std::uint64_t>("the $Elements header");
        total = m_s.binary<std::uint64_t>("the $Elements header");
        m_s.binary<std::uint64_t>("the $Elements header");  // minimum and maximum tag: unused
        m_s.binary<std::uint64_t>("the $Elements header");
    } else {
        num_blocks = static_cast<std::uint64_t>(
            m_s.count(m_s.token(), "the number of entity blocks in $Elements"));
        total = static_cast<std::uint64_t>(m_s.count(m_s.token(), "the number of elements"));
        m_s.integer(m_s.token(), "the smallest element tag");
        m_s.integer(m_s.token(), "the largest element tag");
    }

    std::uint64_t read = 0;
    for (std::uint64_t b = 0; b < num_blocks; ++b) {
        long long dimension = 0;
        long long entity = 0;
        long long type = 0;
        std::uint64_t m = 0;
        if (m_binary) {
            dimension = m_s.binary<std::int32_t>("an element block header");
            entity = m_s.binary<std::int32_t>("an element block header");
            type = m_s.binary<std::int32_t>("an element block header");
            m = m_s.binary<std::uint64_t>("an element block header");
        } else {
            m_s.skip_space();
            if (m_s.at_end())
                m_s.fail("unexpected end of file in $Elements: {} of {} elements read", read,
                         total);
            const std::string_view first = m_s.token();
            if (first[0] == '$')
                ended_early("$Elements", first, static_cast<long long>(read),
                            static_cast<long long>(total), "elements");
            dimension = m_s.integer(first, "the entity dimension of an element block");
            entity = m_s.integer(m_s.token(), "the entity tag of an element block");
            type = m_s.integer(m_s.token(), "the element type of an element block");
            m = static_cast<std::uint64_t>(
                m_s.count(m_s.token(), "the number of elements in a block"));
        }
        if (m > total - read)
            m_s.fail("the element blocks hold more elements than the {} the $Elements header "
                     "announces",
                     total);
        const ElementType* info = element_type(type);
        const bool volume = dimension == 3 || (info && info->dimension == 3);
        if (type != TET4 && (is_tetrahedron(type) || volume)) unsupported(type);
        const int region = type == TET4 ? entity_region(dimension, entity) : 0;

        if (m_binary) {
            if (!info)
                m_s.fail("unknown element type {} in binary $Elements: its size is unknown, so "
                         "the rest of the file cannot be read",
                         type);
            const auto values_per_element = 1 + static_cast<std::uint64_t>(info->num_nodes);
            m_s.require_bytes(m, 8 * values_per_element, "$Elements", "elements of a block");
            if (type != TET4) {
                m_s.skip_bytes(8 * values_per_element * m, "elements");
            } else {
                for (std::uint64_t j = 0; j < m; ++j) {
                    const auto tag = m_s.binary<std::uint64_t>("an element tag");
                    if (tag == 0) m_s.fail("element tags must be positive, found 0");
                    std::array<std::uint64_t, 4> nodes{};
                    for (auto& node : nodes) node = m_s.binary<std::uint64_t>("a node tag");
                    add_tet(tag, nodes, region);
                }
            }
        } else {
            std::string_view tok[5];
            for (std::uint64_t j = 0; j < m; ++j) {
                m_s.skip_space();
                if (m_s.at_end())
                    m_s.fail("unexpected end of file in $Elements: {} of {} elements read",
                             read + j, total);
                if (type != TET4) {
                    const Scanner::Mark before = m_s.mark();
                    const std::string_view first = m_s.token_on_line();
                    if (first[0] == '$') {
                        m_s.reset(before);
                        ended_early("$Elements", first, static_cast<long long>(read + j),
                                    static_cast<long long>(total), "elements");
                    }
                    m_s.skip_rest_of_line();
                    continue;
                }
                const std::size_t found = m_s.tokens_on_line(tok, 5);
                if (tok[0][0] == '$')
                    ended_early("$Elements", tok[0], static_cast<long long>(read + j),
                                static_cast<long long>(total), "elements");
                if (found != 5)
                    m_s.fail("expected an element tag and 4 node tags for a 4-node "
                             "tetrahedron, found {} numbers",
                             found);
                const std::uint64_t tag = element_tag(tok[0]);
                std::array<std::uint64_t, 4> nodes{};
                for (int k = 0; k < 4; ++k) nodes[k] = node_tag(tok[k + 1]);
                add_tet(tag, nodes, region);
            }
        }
        if (type != TET4) skipped(type, static_cast<long long>(m));
        read += m;
    }
    if (read != total)
        m_s.fail("the $Elements header announces {} elements but its blocks hold {}", total, read);
    expect("$EndElements", ": the element count in the $Elements header may be wrong");
}

}  // namespace

TetMesh read_msh(const std::filesystem::path& path)
{
    return parse_msh(detail::read_file_contents(path), path);
}

TetMesh parse_msh(std::string_view text, const std::filesystem::path& source)
{
    MshReader reader(source, text);
    return reader.read();
}

}  // namespace sinew::mesh
