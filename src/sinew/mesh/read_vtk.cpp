#include <sinew/mesh/read_vtk.hpp>

#include <bit>
#include <cstdint>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/scanner.hpp>
#include <sinew/mesh/vtk_cells.hpp>

namespace sinew::mesh {
namespace {

using detail::Scanner;
using detail::VtkArray;
using detail::VtkCells;

/// Bytes of one value of a legacy VTK data type in binary files; 0 for an unknown type.
int type_bytes(std::string_view type)
{
    if (type == "unsigned_char" || type == "char") return 1;
    if (type == "unsigned_short" || type == "short") return 2;
    if (type == "unsigned_int" || type == "int" || type == "float") return 4;
    if (type == "unsigned_long" || type == "long" || type == "double" || type == "vtktypeint64" ||
        type == "vtktypeuint64" || type == "vtkIdType")
        return 8;
    return 0;
}

class LegacyReader {
public:
    LegacyReader(std::string_view text, const std::filesystem::path& source)
        : m_s(source, text), m_text(text)
    {
    }

    TetMesh read(const ReadOptions& options)
    {
        try {
            return parse(options);
        } catch (const InputError& e) {
            // Inside binary data line numbers mean nothing; the byte offset finds the spot.
            if (!m_binary_seen || e.line() > 0 || e.problem().starts_with("byte offset")) throw;
            throw InputError(e.file(), 0, fmt::format("byte offset {}: {}", m_s.position(), e.problem()));
        }
    }

private:
    TetMesh parse(const ReadOptions& options)
    {
        // Header: "# vtk DataFile Version x.y", a title line, ASCII or BINARY.
        const std::string_view first = m_s.rest_of_line();
        if (!first.starts_with("# vtk DataFile Version"))
            m_s.fail("not a legacy VTK file: the first line must be '# vtk DataFile Version x.y'");
        const std::string_view version = first.substr(std::string_view("# vtk DataFile Version").size());
        m_version = m_s.real(trim(version), "file version");
        m_s.skip_rest_of_line();
        m_s.end_text_line();
        m_s.skip_rest_of_line();  // the title
        m_s.end_text_line();
        m_s.skip_space();
        const std::string_view encoding = m_s.token_on_line();
        if (encoding == "BINARY")
            m_binary = true;
        else if (encoding != "ASCII")
            m_s.fail("the third line must be ASCII or BINARY, not {}", detail::quote_token(encoding));
        m_s.set_swap_bytes(std::endian::native == std::endian::little);  // legacy binary is big-endian

        Points X;
        bool have_points = false;
        VtkCells cells;
        bool have_cells = false;
        bool have_types = false;
        std::vector<VtkArray> cell_arrays;
        long long num_cell_data = -1;
        enum class Attributes { NONE, CELL, POINT } attributes = Attributes::NONE;
        long long attribute_count = 0;
        bool have_dataset = false;

        for (;;) {
            m_s.skip_space();
            if (m_s.at_end()) break;
            const std::string_view keyword = m_s.token();
            if (keyword == "DATASET") {
                const std::string_view type = m_s.token_on_line();
                if (type != "UNSTRUCTURED_GRID")
                    m_s.fail("DATASET {}: only UNSTRUCTURED_GRID holds tetrahedra", detail::quote_token(type));
                have_dataset = true;
            } else if (keyword == "POINTS") {
                require_dataset(have_dataset, keyword);
                const int n = m_s.count(m_s.token_on_line(), "point count");
                const std::string type(m_s.token_on_line());
                const std::vector<double> xyz = values(type, 3LL * n, "POINTS", "coordinates", true);
                X = Eigen::Map<const Points>(xyz.data(), n, 3);
                if (!X.allFinite()) m_s.fail("POINTS holds a non-finite coordinate");
                have_points = true;
            } else if (keyword == "CELLS") {
                require_dataset(have_dataset, keyword);
                read_cells(cells);
                have_cells = true;
            } else if (keyword == "CELL_TYPES") {
                const int n = m_s.count(m_s.token_on_line(), "cell type count");
                const std::vector<double> t = values("int", n, "CELL_TYPES", "cell types", false);
                cells.types.assign(t.begin(), t.end());
                have_types = true;
            } else if (keyword == "CELL_DATA" || keyword == "POINT_DATA") {
                attribute_count = m_s.count(m_s.token_on_line(), "attribute count");
                attributes = keyword == "CELL_DATA" ? Attributes::CELL : Attributes::POINT;
                if (attributes == Attributes::CELL) num_cell_data = attribute_count;
            } else if (keyword == "FIELD") {
                m_s.token_on_line();  // the field's name
                const int arrays = m_s.count(m_s.token_on_line(), "array count");
                for (int a = 0; a < arrays; ++a) {
                    m_s.skip_space();
                    VtkArray array;
                    array.name = std::string(m_s.token());
                    array.components = m_s.count(m_s.token_on_line(), "component count");
                    const int tuples = m_s.count(m_s.token_on_line(), "tuple count");
                    const std::string type(m_s.token_on_line());
                    array.values = values(type, static_cast<long long>(array.components) * tuples,
                                          "FIELD", "values", true);
                    if (attributes == Attributes::CELL && tuples == attribute_count)
                        cell_arrays.push_back(std::move(array));
                }
            } else if (keyword == "SCALARS") {
                require_attributes(attributes != Attributes::NONE, keyword);
                VtkArray array;
                array.name = std::string(m_s.token_on_line());
                const std::string type(m_s.token_on_line());
                const std::string_view components = m_s.token_on_line();
                array.components = components.empty() ? 1 : m_s.count(components, "component count");
                m_s.skip_space();
                const Scanner::Mark mark = m_s.mark();
                if (m_s.token() == "LOOKUP_TABLE")
                    m_s.token_on_line();
                else
                    m_s.reset(mark);
                array.values = values(type, attribute_count * array.components, "SCALARS", "values", true);
                if (attributes == Attributes::CELL) cell_arrays.push_back(std::move(array));
            } else if (keyword == "VECTORS" || keyword == "NORMALS" || keyword == "TENSORS" ||
                       keyword == "TENSORS6") {
                require_attributes(attributes != Attributes::NONE, keyword);
                m_s.token_on_line();
                const std::string type(m_s.token_on_line());
                const int per = keyword == "TENSORS" ? 9 : keyword == "TENSORS6" ? 6 : 3;
                values(type, attribute_count * per, keyword, "values", true);
            } else if (keyword == "TEXTURE_COORDINATES") {
                require_attributes(attributes != Attributes::NONE, keyword);
                m_s.token_on_line();
                const int dimension = m_s.count(m_s.token_on_line(), "dimension");
                const std::string type(m_s.token_on_line());
                values(type, attribute_count * dimension, keyword, "values", true);
            } else if (keyword == "COLOR_SCALARS") {
                require_attributes(attributes != Attributes::NONE, keyword);
                m_s.token_on_line();
                const int components = m_s.count(m_s.token_on_line(), "component count");
                values(m_binary ? "unsigned_char" : "float", attribute_count * components, keyword, "values", true);
            } else if (keyword == "LOOKUP_TABLE") {
                m_s.token_on_line();
                const int size = m_s.count(m_s.token_on_line(), "table size");
                values(m_binary ? "unsigned_char" : "float", 4LL * size, keyword, "colours", true);
            } else if (keyword == "METADATA") {
                // VTK 5 writes METADATA blocks (array information) ended by an empty line.
                m_s.skip_rest_of_line();
                m_s.end_text_line();
                while (!m_s.at_end() && !trim(m_s.rest_of_line()).empty()) {
                    m_s.skip_rest_of_line();
                    if (!m_s.at_end()) m_s.end_text_line();
                }
            } else {
                m_s.fail("unknown legacy VTK keyword {}", detail::quote_token(keyword));
            }
        }
        if (!have_points) m_s.fail("the file has no POINTS section");
        if (!have_cells) m_s.fail("the file has no CELLS section");
        if (!have_types) m_s.fail("the file has no CELL_TYPES section");
        const long long num_cells = static_cast<long long>(cells.offsets.size()) - 1;
        if (static_cast<long long>(cells.types.size()) != num_cells)
            m_s.fail("CELL_TYPES has {} entries for {} CELLS", cells.types.size(), num_cells);
        if (num_cell_data >= 0 && num_cell_data != num_cells)
            m_s.fail("CELL_DATA has {} entries for {} cells", num_cell_data, num_cells);
        return detail::tets_from_vtk(m_s.file(), std::move(X), cells, cell_arrays, options);
    }

    void read_cells(VtkCells& cells)
    {
        const int first = m_s.count(m_s.token_on_line(), "cell count");
        const int second = m_s.count(m_s.token_on_line(), "cell list size");
        if (m_version >= 5) {
            // 5.x: CELLS #offsets #connectivity, then OFFSETS and CONNECTIVITY arrays.
            if (first < 1) m_s.fail("CELLS needs at least one offset, the count is {}", first);
            m_s.skip_space();
            if (m_s.token() != "OFFSETS") m_s.fail("CELLS (version 5) must be followed by OFFSETS");
            const std::string offset_type(m_s.token_on_line());
            const std::vector<double> offsets = values(offset_type, first, "OFFSETS", "offsets", false);
            m_s.skip_space();
            if (m_s.token() != "CONNECTIVITY") m_s.fail("OFFSETS must be followed by CONNECTIVITY");
            const std::string connectivity_type(m_s.token_on_line());
            const std::vector<double> connectivity =
                values(connectivity_type, second, "CONNECTIVITY", "vertex indices", false);
            cells.offsets.assign(offsets.begin(), offsets.end());
            cells.connectivity.assign(connectivity.begin(), connectivity.end());
            if (cells.offsets.front() != 0) m_s.fail("OFFSETS must start at 0");
            return;
        }
        // Up to 4.x: CELLS #cells #ints, each cell "n i₀ … iₙ₋₁".
        const std::vector<double> list = values("int", second, "CELLS", "cell entries", false);
        cells.offsets.assign(1, 0);
        cells.connectivity.clear();
        cells.connectivity.reserve(list.size());
        std::size_t i = 0;
        for (int c = 0; c < first; ++c) {
            if (i >= list.size()) m_s.fail("CELLS: cell {} of {} starts past the {} entries given", c, first, list.size());
            const double n = list[i++];
            if (n < 0 || i + static_cast<std::size_t>(n) > list.size())
                m_s.fail("CELLS: cell {} claims {} vertices, past the end of the list", c, n);
            for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
                cells.connectivity.push_back(static_cast<std::int64_t>(list[i++]));
            cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
        }
        if (i != list.size()) m_s.fail("CELLS: the list has {} entries, its {} cells use {}", list.size(), first, i);
    }

    /// `count` values of `type` (binary: big-endian; ASCII: tokens) as doubles.
    std::vector<double> values(const std::string& type, long long count, std::string_view section,
                               std::string_view items, bool real)
    {
        if (type == "bit") m_s.fail("{}: the 'bit' data type is not supported", section);
        const int bytes = type_bytes(type);
        if (bytes == 0) m_s.fail("{}: unknown data type {}", section, detail::quote_token(type));
        std::vector<double> out;
        if (m_binary) {
            m_s.end_text_line();
            m_binary_seen = true;
            m_s.begin_binary();
            m_s.require_bytes(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(bytes), section, items);
            out.resize(static_cast<std::size_t>(count));
            for (double& v : out) v = binary_value(type);
            return out;
        }
        // Each ASCII value takes at least two bytes (a digit and a separator): a count beyond
        // that is a lie, found before allocating for it.
        if (static_cast<std::uint64_t>(count) > m_s.remaining() / 2 + 1)
            m_s.fail("{}: {} {} cannot fit in the {} bytes left in the file", section, count, items, m_s.remaining());
        out.resize(static_cast<std::size_t>(count));
        for (double& v : out) {
            m_s.skip_space();
            const std::string_view token = m_s.token();
            if (token.empty()) m_s.fail("{}: the file ends before its {} {}", section, count, items);
            v = real ? m_s.real(token, items) : static_cast<double>(m_s.integer(token, items));
        }
        return out;
    }

    double binary_value(const std::string& type)
    {
        if (type == "unsigned_char") return m_s.binary<std::uint8_t>(type);
        if (type == "char") return m_s.binary<std::int8_t>(type);
        if (type == "unsigned_short") return m_s.binary<std::uint16_t>(type);
        if (type == "short") return m_s.binary<std::int16_t>(type);
        if (type == "unsigned_int") return m_s.binary<std::uint32_t>(type);
        if (type == "int") return m_s.binary<std::int32_t>(type);
        if (type == "float") return m_s.binary<float>(type);
        if (type == "double") return m_s.binary<double>(type);
        if (type == "unsigned_long" || type == "vtktypeuint64")
            return static_cast<double>(m_s.binary<std::uint64_t>(type));
        return static_cast<double>(m_s.binary<std::int64_t>(type));
    }

    void require_dataset(bool have, std::string_view keyword)
    {
        if (!have) m_s.fail("{} before DATASET UNSTRUCTURED_GRID", keyword);
    }
    void require_attributes(bool have, std::string_view keyword)
    {
        if (!have) m_s.fail("{} outside CELL_DATA or POINT_DATA", keyword);
    }
    static std::string_view trim(std::string_view s)
    {
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
        return s;
    }

    Scanner m_s;
    std::string_view m_text;
    double m_version = 0;
    bool m_binary = false;
    bool m_binary_seen = false;
};

}  // namespace

TetMesh parse_vtk(std::string_view text, const std::filesystem::path& source, const ReadOptions& options)
{
    return LegacyReader(text, source).read(options);
}

TetMesh read_vtk(const std::filesystem::path& path, const ReadOptions& options)
{
    const std::string text = detail::read_file_contents(path);
    return parse_vtk(text, path, options);
}

}  // namespace sinew::mesh
