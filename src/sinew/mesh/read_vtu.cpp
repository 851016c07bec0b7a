#include <sinew/mesh/read_vtk.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <zlib.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/scanner.hpp>
#include <sinew/mesh/vtk_cells.hpp>

namespace sinew::mesh {
namespace {

using detail::VtkArray;
using detail::VtkCells;

/// One <DataArray> of the first Piece: its attributes and where its content starts.
struct ArrayTag {
    std::map<std::string, std::string> attributes;
    std::string section;        // Points, Cells, CellData, PointData, …
    std::size_t content = 0;    // offset of the text after '>'
    std::size_t position = 0;   // offset of '<', for messages

    std::string get(const std::string& key, const std::string& fallback = "") const
    {
        const auto it = attributes.find(key);
        return it == attributes.end() ? fallback : it->second;
    }
    std::string name() const { return get("Name", "(unnamed)"); }
};

/// Bytes per value and whether it is a floating-point type; {0, false} when unknown.
std::pair<int, bool> vtk_type(const std::string& type)
{
    if (type == "Int8" || type == "UInt8" || type == "Char") return {1, false};
    if (type == "Int16" || type == "UInt16") return {2, false};
    if (type == "Int32" || type == "UInt32") return {4, false};
    if (type == "Int64" || type == "UInt64") return {8, false};
    if (type == "Float32") return {4, true};
    if (type == "Float64") return {8, true};
    return {0, false};
}

int base64_value(char c)
{
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

class VtuReader {
public:
    /// @param parallel  read a .pvtu (PUnstructuredGrid): only its pieces' Source attributes
    VtuReader(std::string_view text, const std::filesystem::path& source, bool parallel = false)
        : m_text(text), m_source(source), m_parallel(parallel)
    {
    }

    /// A .pvtu's <Piece Source="…"> values, with the byte position of each tag.
    std::vector<std::pair<std::string, std::size_t>> piece_sources()
    {
        parse_tags();
        if (m_sources.empty()) fail(0, "no <Piece Source=\"…\"> in the <PUnstructuredGrid> (is this a .pvtu file?)");
        return m_sources;
    }

    TetMesh read(const ReadOptions& options)
    {
        parse_tags();
        if (!m_have_piece) fail(0, "no <Piece> in an <UnstructuredGrid> (is this a .vtu file?)");
        const ArrayTag* points = nullptr;
        const ArrayTag* connectivity = nullptr;
        const ArrayTag* offsets = nullptr;
        const ArrayTag* types = nullptr;
        for (const ArrayTag& a : m_arrays) {
            if (a.section == "Points" && !points) points = &a;
            if (a.section == "Cells" && a.get("Name") == "connectivity") connectivity = &a;
            if (a.section == "Cells" && a.get("Name") == "offsets") offsets = &a;
            if (a.section == "Cells" && a.get("Name") == "types") types = &a;
        }
        if (!points) fail(m_piece_position, "the Piece has no <Points> DataArray");
        if (!connectivity || !offsets || !types)
            fail(m_piece_position, "the Piece's <Cells> needs DataArrays named connectivity, offsets and types");

        const std::vector<double> xyz = decode(*points, 3 * static_cast<std::int64_t>(m_num_points));
        if (points->get("NumberOfComponents", "1") != "3")
            fail(points->position, "the Points DataArray must have NumberOfComponents=\"3\"");
        Points X = Eigen::Map<const Points>(xyz.data(), m_num_points, 3);
        if (!X.allFinite()) fail(points->position, "the Points hold a non-finite coordinate");

        VtkCells cells;
        const std::vector<double> ends = decode(*offsets, m_num_cells);
        cells.offsets.assign(1, 0);
        for (double e : ends) cells.offsets.push_back(static_cast<std::int64_t>(e));
        for (std::size_t c = 1; c < cells.offsets.size(); ++c)
            if (cells.offsets[c] < cells.offsets[c - 1])
                fail(offsets->position, fmt::format("the offsets decrease at cell {}", c - 1));
        const std::int64_t num_connectivity = cells.offsets.back();
        const std::vector<double> conn = decode(*connectivity, num_connectivity);
        cells.connectivity.assign(conn.begin(), conn.end());
        const std::vector<double> t = decode(*types, m_num_cells);
        cells.types.assign(t.begin(), t.end());

        std::vector<VtkArray> cell_arrays;
        for (const ArrayTag& a : m_arrays) {
            if (a.section != "CellData") continue;
            VtkArray array;
            array.name = a.name();
            array.components = parse_count(a, "NumberOfComponents", "1");
            array.values = decode(a, static_cast<std::int64_t>(array.components) * m_num_cells);
            cell_arrays.push_back(std::move(array));
        }
        // Point data keeps every vertex (tets_from_vtk renumbers none), so it passes as is.
        std::map<std::string, MatX> point_data;
        for (const ArrayTag& a : m_arrays) {
            if (a.section != "PointData") continue;
            const int components = parse_count(a, "NumberOfComponents", "1");
            const std::vector<double> values = decode(a, static_cast<std::int64_t>(components) * m_num_points);
            point_data[a.name()] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                values.data(), m_num_points, components);
        }
        TetMesh mesh = detail::tets_from_vtk(m_source, std::move(X), cells, cell_arrays, options);
        mesh.point_data = std::move(point_data);
        return mesh;
    }

private:
    long line_at(std::size_t position) const
    {
        const std::size_t end = std::min(position, m_text.size());
        return 1 + static_cast<long>(std::count(m_text.begin(), m_text.begin() + static_cast<long>(end), '\n'));
    }
    [[noreturn]] void fail(std::size_t position, const std::string& problem) const
    {
        throw InputError(m_source, line_at(position), problem);
    }
    [[noreturn]] void fail_at_byte(std::size_t position, const std::string& problem) const
    {
        throw InputError(m_source, 0, fmt::format("byte offset {}: {}", position, problem));
    }

    int parse_count(const ArrayTag& a, const std::string& key, const std::string& fallback) const
    {
        const std::string value = a.get(key, fallback);
        detail::Scanner s(m_source, value);
        try {
            return s.count(value, key);
        } catch (const InputError& e) {
            fail(a.position, fmt::format("DataArray '{}': {}", a.name(), e.problem()));
        }
    }

    /// Walks the XML up to <AppendedData> (whose raw bytes may contain anything), collecting
    /// the attributes of VTKFile and Piece and the DataArrays of the first Piece.
    void parse_tags()
    {
        std::vector<std::string> stack;
        std::size_t pos = 0;
        int pieces = 0;
        bool have_vtkfile = false;
        for (;;) {
            const std::size_t lt = m_text.find('<', pos);
            if (lt == std::string_view::npos) break;
            const std::string_view rest = m_text.substr(lt);
            if (rest.starts_with("<?") || rest.starts_with("<!--") || rest.starts_with("<!")) {
                const std::string_view end = rest.starts_with("<?") ? "?>" : rest.starts_with("<!--") ? "-->" : ">";
                const std::size_t close = m_text.find(end, lt);
                if (close == std::string_view::npos) fail(lt, "unterminated XML declaration or comment");
                pos = close + end.size();
                continue;
            }
            if (rest.starts_with("</")) {
                const std::size_t close = m_text.find('>', lt);
                if (close == std::string_view::npos) fail(lt, "unterminated closing tag");
                const std::string name(trim(m_text.substr(lt + 2, close - lt - 2)));
                if (stack.empty() || stack.back() != name)
                    fail(lt, fmt::format("</{}> does not close <{}>", name, stack.empty() ? "" : stack.back()));
                stack.pop_back();
                pos = close + 1;
                continue;
            }
            // An opening tag: name, then name="value" pairs, then > or />.
            std::size_t i = lt + 1;
            const std::size_t name_begin = i;
            while (i < m_text.size() && !is_space(m_text[i]) && m_text[i] != '>' && m_text[i] != '/') ++i;
            const std::string name(m_text.substr(name_begin, i - name_begin));
            if (name.empty()) fail(lt, "an XML tag without a name");
            std::map<std::string, std::string> attributes;
            bool self_closing = false;
            for (;;) {
                while (i < m_text.size() && is_space(m_text[i])) ++i;
                if (i >= m_text.size()) fail(lt, fmt::format("unterminated <{}> tag", name));
                if (m_text[i] == '>') break;
                if (m_text[i] == '/' && i + 1 < m_text.size() && m_text[i + 1] == '>') {
                    self_closing = true;
                    ++i;
                    break;
                }
                const std::size_t key_begin = i;
                while (i < m_text.size() && m_text[i] != '=' && !is_space(m_text[i]) && m_text[i] != '>') ++i;
                const std::string key(m_text.substr(key_begin, i - key_begin));
                while (i < m_text.size() && is_space(m_text[i])) ++i;
                if (i >= m_text.size() || m_text[i] != '=')
                    fail(lt, fmt::format("attribute '{}' of <{}> has no value", key, name));
                ++i;
                while (i < m_text.size() && is_space(m_text[i])) ++i;
                if (i >= m_text.size() || (m_text[i] != '"' && m_text[i] != '\''))
                    fail(lt, fmt::format("attribute '{}' of <{}> is not quoted", key, name));
                const char quote = m_text[i++];
                const std::size_t close = m_text.find(quote, i);
                if (close == std::string_view::npos) fail(lt, fmt::format("attribute '{}' is not closed", key));
                attributes[key] = std::string(m_text.substr(i, close - i));
                i = close + 1;
            }
            pos = i + 1;

            if (name == "VTKFile") {
                have_vtkfile = true;
                if (m_parallel && attributes["type"] != "PUnstructuredGrid")
                    fail(lt, fmt::format("VTKFile type=\"{}\": a .pvtu is a PUnstructuredGrid", attributes["type"]));
                if (!m_parallel && attributes["type"] != "UnstructuredGrid")
                    fail(lt, fmt::format("VTKFile type=\"{}\": only UnstructuredGrid (.vtu) holds tetrahedra",
                                         attributes["type"]));
                m_big_endian = attributes["byte_order"] == "BigEndian";
                const std::string header = attributes.count("header_type") ? attributes["header_type"] : "UInt32";
                if (header != "UInt32" && header != "UInt64")
                    fail(lt, fmt::format("header_type=\"{}\" (UInt32 or UInt64 expected)", header));
                m_header_bytes = header == "UInt64" ? 8 : 4;
                if (attributes.count("compressor")) {
                    if (attributes["compressor"] != "vtkZLibDataCompressor")
                        fail(lt, fmt::format("compressor=\"{}\" is not supported (only vtkZLibDataCompressor)",
                                             attributes["compressor"]));
                    m_compressed = true;
                }
            } else if (!have_vtkfile) {
                fail(lt, fmt::format("<{}> before <VTKFile>: not a VTK XML file", name));
            } else if (name == "Piece" && m_parallel) {
                const auto source = attributes.find("Source");
                if (source == attributes.end() || source->second.empty())
                    fail(lt, "a <Piece> of the .pvtu has no Source (the piece's .vtu file)");
                m_sources.emplace_back(source->second, lt);
            } else if (name == "Piece") {
                if (++pieces == 1) {
                    m_have_piece = true;
                    m_piece_position = lt;
                    m_num_points = parse_piece_count(attributes, "NumberOfPoints", lt);
                    m_num_cells = parse_piece_count(attributes, "NumberOfCells", lt);
                } else if (pieces == 2) {
                    warn("{}: only the first of several <Piece>s is read", m_source.string());
                }
            } else if (name == "DataArray" && pieces == 1 && !stack.empty()) {
                ArrayTag tag;
                tag.attributes = std::move(attributes);
                tag.content = pos;
                tag.position = lt;
                for (auto it = stack.rbegin(); it != stack.rend(); ++it)
                    if (*it == "Points" || *it == "Cells" || *it == "CellData" || *it == "PointData" ||
                        *it == "FieldData") {
                        tag.section = *it;
                        break;
                    }
                m_arrays.push_back(std::move(tag));
            } else if (name == "AppendedData") {
                m_appended_base64 = attributes["encoding"] == "base64";
                if (!m_appended_base64 && attributes["encoding"] != "raw")
                    fail(lt, fmt::format("AppendedData encoding=\"{}\" (raw or base64 expected)",
                                         attributes["encoding"]));
                const std::size_t underscore = m_text.find('_', pos);
                if (underscore == std::string_view::npos) fail(lt, "AppendedData without its '_' marker");
                m_appended = underscore + 1;
                return;  // what follows may be raw bytes
            }
            if (!self_closing) stack.push_back(name);
        }
        if (!have_vtkfile) fail(0, "no <VTKFile> element: not a VTK XML file");
    }

    int parse_piece_count(const std::map<std::string, std::string>& attributes, const char* key, std::size_t at) const
    {
        const auto it = attributes.find(key);
        if (it == attributes.end()) fail(at, fmt::format("<Piece> has no {}", key));
        detail::Scanner s(m_source, it->second);
        try {
            return s.count(it->second, key);
        } catch (const InputError& e) {
            fail(at, fmt::format("<Piece>: {}", e.problem()));
        }
    }

    /// The values of a DataArray as doubles: `expected` of them (all when negative).
    std::vector<double> decode(const ArrayTag& a, std::int64_t expected)
    {
        const auto [bytes, real] = vtk_type(a.get("type"));
        if (bytes == 0)
            fail(a.position, fmt::format("DataArray '{}' has unknown type \"{}\"", a.name(), a.get("type")));
        const std::string format = a.get("format", "ascii");
        if (format == "ascii") return decode_ascii(a, expected, real);
        std::string data;
        if (format == "binary") {
            const std::size_t end = m_text.find('<', a.content);
            data = binary_block(a, base64_chars(a, a.content, end), a.content, expected * bytes);
        } else if (format == "appended") {
            if (!m_appended) fail(a.position, fmt::format("DataArray '{}' is appended but there is no <AppendedData>", a.name()));
            const std::int64_t offset = parse_offset(a);
            if (m_appended_base64) {
                std::size_t end = m_text.find('<', *m_appended + static_cast<std::size_t>(offset));
                data = binary_block(a, base64_chars(a, *m_appended + static_cast<std::size_t>(offset), end),
                                    *m_appended + static_cast<std::size_t>(offset), expected * bytes);
            } else {
                data = raw_block(a, *m_appended + static_cast<std::size_t>(offset), expected * bytes);
            }
        } else {
            fail(a.position, fmt::format("DataArray '{}' has format \"{}\" (ascii, binary or appended expected)",
                                         a.name(), format));
        }
        if (data.size() % static_cast<std::size_t>(bytes) != 0)
            fail(a.position, fmt::format("DataArray '{}' holds {} bytes, not a whole number of {}-byte values",
                                         a.name(), data.size(), bytes));
        const std::size_t count = data.size() / static_cast<std::size_t>(bytes);
        if (expected >= 0 && count != static_cast<std::size_t>(expected))
            fail(a.position, fmt::format("DataArray '{}' holds {} values, {} expected", a.name(), count, expected));
        std::vector<double> out(count);
        const std::string type = a.get("type");
        for (std::size_t i = 0; i < count; ++i) out[i] = value_at(data.data() + i * bytes, type);
        return out;
    }

    std::int64_t parse_offset(const ArrayTag& a) const
    {
        const std::string value = a.get("offset");
        if (value.empty()) fail(a.position, fmt::format("appended DataArray '{}' has no offset", a.name()));
        detail::Scanner s(m_source, value);
        long long offset = 0;
        try {
            offset = s.integer(value, "offset");
        } catch (const InputError& e) {
            fail(a.position, fmt::format("DataArray '{}': {}", a.name(), e.problem()));
        }
        if (offset < 0 || static_cast<std::uint64_t>(offset) > m_text.size() - *m_appended)
            fail(a.position, fmt::format("DataArray '{}': offset {} lies outside the appended data", a.name(), offset));
        return offset;
    }

    std::vector<double> decode_ascii(const ArrayTag& a, std::int64_t expected, bool real)
    {
        const std::size_t end = m_text.find('<', a.content);
        const std::string_view content = m_text.substr(a.content, (end == std::string_view::npos ? m_text.size() : end) - a.content);
        detail::Scanner s(m_source, content);
        const long base_line = line_at(a.content) - 1;
        std::vector<double> out;
        if (expected >= 0) {
            if (static_cast<std::uint64_t>(expected) > content.size() / 2 + 1)
                fail(a.content, fmt::format("DataArray '{}': {} values cannot fit in its {} characters", a.name(),
                                            expected, content.size()));
            out.reserve(static_cast<std::size_t>(expected));
        }
        try {
            for (;;) {
                const std::string_view token = s.token();
                if (token.empty()) break;
                out.push_back(real ? s.real(token, "a value") : static_cast<double>(s.integer(token, "an integer value")));
            }
        } catch (const InputError& e) {
            throw InputError(m_source, base_line + e.line(), fmt::format("DataArray '{}': {}", a.name(), e.problem()));
        }
        if (expected >= 0 && out.size() != static_cast<std::size_t>(expected))
            fail(a.content, fmt::format("DataArray '{}' holds {} values, {} expected", a.name(), out.size(), expected));
        return out;
    }

    /// The base64 characters of [begin, end), whitespace removed, each checked.
    std::string base64_chars(const ArrayTag& a, std::size_t begin, std::size_t end) const
    {
        if (end == std::string_view::npos) end = m_text.size();
        std::string chars;
        chars.reserve(end - begin);
        for (std::size_t i = begin; i < end; ++i) {
            const char c = m_text[i];
            if (is_space(c)) continue;
            if (base64_value(c) < 0 && c != '=')
                fail(i, fmt::format("DataArray '{}': invalid base64 character {}", a.name(),
                                    detail::quote_token(m_text.substr(i, 1))));
            chars += c;
        }
        return chars;
    }

    std::string base64_decode(const ArrayTag& a, std::string_view chars, std::size_t at) const
    {
        std::string out;
        out.reserve(chars.size() / 4 * 3 + 3);
        std::uint32_t buffer = 0;
        int bits = 0;
        bool padding = false;
        for (const char c : chars) {
            if (c == '=') {
                padding = true;
                continue;
            }
            if (padding)
                fail(at, fmt::format("DataArray '{}': base64 data continues after '=' padding", a.name()));
            buffer = (buffer << 6) | static_cast<std::uint32_t>(base64_value(c));
            bits += 6;
            if (bits >= 8) {
                bits -= 8;
                out += static_cast<char>((buffer >> bits) & 0xFF);
            }
        }
        return out;
    }

    std::uint64_t header_value(const char* p) const
    {
        if (m_header_bytes == 4) return static_cast<std::uint64_t>(read_as<std::uint32_t>(p));
        return read_as<std::uint64_t>(p);
    }

    template <typename T>
    T read_as(const char* p) const
    {
        char bytes[sizeof(T)];
        std::memcpy(bytes, p, sizeof(T));
        if (m_big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
        T value;
        std::memcpy(&value, bytes, sizeof(T));
        return value;
    }

    double value_at(const char* p, const std::string& type) const
    {
        if (type == "Int8" || type == "Char") return read_as<std::int8_t>(p);
        if (type == "UInt8") return read_as<std::uint8_t>(p);
        if (type == "Int16") return read_as<std::int16_t>(p);
        if (type == "UInt16") return read_as<std::uint16_t>(p);
        if (type == "Int32") return read_as<std::int32_t>(p);
        if (type == "UInt32") return read_as<std::uint32_t>(p);
        if (type == "Int64") return static_cast<double>(read_as<std::int64_t>(p));
        if (type == "UInt64") return static_cast<double>(read_as<std::uint64_t>(p));
        if (type == "Float32") return read_as<float>(p);
        return read_as<double>(p);
    }

    /// A base64 DataArray: the header (a byte count, or the block table when compressed) and
    /// the data. VTK encodes the header on its own (so it ends in padding); some writers encode
    /// header and data as one stream. Both are accepted.
    std::string binary_block(const ArrayTag& a, const std::string& chars, std::size_t at, std::int64_t expected_bytes)
    {
        const std::size_t h = static_cast<std::size_t>(m_header_bytes);
        auto chars_for = [](std::size_t bytes) { return 4 * ((bytes + 2) / 3); };
        if (chars.size() < chars_for(h))
            fail(at, fmt::format("DataArray '{}': the base64 data is too short for its header", a.name()));
        if (!m_compressed) {
            const std::string head = base64_decode(a, std::string_view(chars).substr(0, chars_for(h)), at);
            const std::uint64_t n = header_value(head.data());
            // Appended base64 data runs on into the next array: take only this one's characters.
            const bool separate = chars[chars_for(h) - 1] == '=';
            std::string decoded;
            if (separate) {
                decoded = base64_decode(a, std::string_view(chars).substr(chars_for(h), chars_for(n)), at);
            } else {
                decoded = base64_decode(a, std::string_view(chars).substr(0, chars_for(h + n)), at);
                decoded = decoded.size() >= h ? decoded.substr(h) : std::string();
            }
            if (n != decoded.size())
                fail(at, fmt::format("DataArray '{}': the header announces {} bytes, the base64 data holds {}",
                                     a.name(), n, decoded.size()));
            return decoded;
        }
        // Compressed: [#blocks, block size, last block size, compressed size of each block].
        const std::string first = base64_decode(a, std::string_view(chars).substr(0, chars_for(3 * h)), at);
        if (first.size() < 3 * h) fail(at, fmt::format("DataArray '{}': truncated compression header", a.name()));
        const std::uint64_t blocks = header_value(first.data());
        if (blocks > chars.size()) fail(at, fmt::format("DataArray '{}': implausible block count {}", a.name(), blocks));
        const std::size_t header_chars = chars_for((3 + blocks) * h);
        if (chars.size() < header_chars) fail(at, fmt::format("DataArray '{}': truncated compression header", a.name()));
        const std::string header = base64_decode(a, std::string_view(chars).substr(0, header_chars), at);
        std::uint64_t compressed_bytes = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) compressed_bytes += header_value(header.data() + (3 + b) * h);
        if (compressed_bytes > chars.size())
            fail(at, fmt::format("DataArray '{}': the compressed blocks need more data than there is", a.name()));
        const std::string compressed = base64_decode(
            a, std::string_view(chars).substr(header_chars, chars_for(static_cast<std::size_t>(compressed_bytes))), at);
        return inflate_blocks(a, header, compressed, at, expected_bytes, false);
    }

    std::string raw_block(const ArrayTag& a, std::size_t begin, std::int64_t expected_bytes)
    {
        const std::size_t h = static_cast<std::size_t>(m_header_bytes);
        const std::size_t left = m_text.size() - begin;
        if (left < h) fail_at_byte(begin, fmt::format("DataArray '{}': the appended data ends inside its header", a.name()));
        if (!m_compressed) {
            const std::uint64_t n = header_value(m_text.data() + begin);
            if (n > left - h)
                fail_at_byte(begin, fmt::format("DataArray '{}': the header announces {} bytes, only {} follow",
                                                a.name(), n, left - h));
            return std::string(m_text.substr(begin + h, static_cast<std::size_t>(n)));
        }
        if (left < 3 * h) fail_at_byte(begin, fmt::format("DataArray '{}': truncated compression header", a.name()));
        const std::uint64_t blocks = header_value(m_text.data() + begin);
        if (blocks > left / h || (3 + blocks) * h > left)
            fail_at_byte(begin, fmt::format("DataArray '{}': {} blocks cannot fit in the file", a.name(), blocks));
        const std::size_t header_size = static_cast<std::size_t>((3 + blocks) * h);
        const std::string header(m_text.substr(begin, header_size));
        std::uint64_t total = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) total += header_value(header.data() + (3 + b) * h);
        if (total > left - header_size)
            fail_at_byte(begin, fmt::format("DataArray '{}': its compressed blocks need {} bytes, only {} follow",
                                            a.name(), total, left - header_size));
        const std::string compressed(m_text.substr(begin + header_size, static_cast<std::size_t>(total)));
        return inflate_blocks(a, header, compressed, begin, expected_bytes, true);
    }

    std::string inflate_blocks(const ArrayTag& a, const std::string& header, const std::string& compressed,
                               std::size_t at, std::int64_t expected_bytes, bool byte_offset)
    {
        auto problem = [&](const std::string& what) {
            if (byte_offset) fail_at_byte(at, fmt::format("DataArray '{}': {}", a.name(), what));
            fail(at, fmt::format("DataArray '{}': {}", a.name(), what));
        };
        const std::size_t h = static_cast<std::size_t>(m_header_bytes);
        const std::uint64_t blocks = header_value(header.data());
        const std::uint64_t block_size = header_value(header.data() + h);
        const std::uint64_t last_size = header_value(header.data() + 2 * h);
        const std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block_size + (last_size ? last_size : block_size);
        if (expected_bytes >= 0 && total != static_cast<std::uint64_t>(expected_bytes))
            problem(fmt::format("the compression header announces {} bytes, {} expected", total, expected_bytes));
        // zlib cannot compress better than about 1032:1, so a larger claim is a lie.
        if (total > 1100 * (compressed.size() + 64))
            problem(fmt::format("the compression header announces {} bytes from {} compressed ones", total,
                                compressed.size()));
        std::string out(static_cast<std::size_t>(total), '\0');
        std::size_t in_pos = 0;
        std::size_t out_pos = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            const std::uint64_t size = header_value(header.data() + (3 + b) * h);
            const std::uint64_t raw = (b + 1 == blocks && last_size) ? last_size : block_size;
            if (size > compressed.size() - in_pos)
                problem(fmt::format("compressed block {} of {} runs past the data", b + 1, blocks));
            uLongf length = static_cast<uLongf>(raw);
            const int status = uncompress(reinterpret_cast<Bytef*>(out.data() + out_pos), &length,
                                          reinterpret_cast<const Bytef*>(compressed.data() + in_pos),
                                          static_cast<uLong>(size));
            if (status != Z_OK || length != raw)
                problem(fmt::format("zlib block {} of {} does not inflate to {} bytes ({})", b + 1, blocks, raw,
                                    status == Z_DATA_ERROR   ? "corrupt data"
                                    : status == Z_BUF_ERROR  ? "more data than announced"
                                    : status == Z_MEM_ERROR  ? "out of memory"
                                                             : (status == Z_OK ? "less data than announced" : "error")));
            in_pos += static_cast<std::size_t>(size);
            out_pos += static_cast<std::size_t>(raw);
        }
        return out;
    }

    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    static std::string_view trim(std::string_view s)
    {
        while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
        while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
        return s;
    }

    std::string_view m_text;
    std::filesystem::path m_source;
    bool m_parallel = false;
    std::vector<std::pair<std::string, std::size_t>> m_sources;
    bool m_big_endian = false;
    bool m_compressed = false;
    int m_header_bytes = 4;
    bool m_have_piece = false;
    std::size_t m_piece_position = 0;
    int m_num_points = 0;
    int m_num_cells = 0;
    std::vector<ArrayTag> m_arrays;
    std::optional<std::size_t> m_appended;
    bool m_appended_base64 = false;
};

}  // namespace

TetMesh parse_vtu(std::string_view text, const std::filesystem::path& source, const ReadOptions& options)
{
    return VtuReader(text, source).read(options);
}

TetMesh read_vtu(const std::filesystem::path& path, const ReadOptions& options)
{
    const std::string text = detail::read_file_contents(path);
    return parse_vtu(text, path, options);
}

namespace {

/// A point's position and point-data values as bytes: the same bytes in two pieces are the
/// same vertex (every piece writes the same values for it).
std::string point_key(const std::vector<const MatX*>& data, const TetMesh& piece, Eigen::Index v)
{
    std::string key;
    auto append = [&](double x) { key.append(reinterpret_cast<const char*>(&x), sizeof x); };
    for (int c = 0; c < 3; ++c) append(piece.X(v, c));
    for (const MatX* d : data)
        for (Eigen::Index c = 0; c < d->cols(); ++c) append((*d)(v, c));
    return key;
}

/// The whole-mesh index of each cell of each piece: its element_id, checked to number every
/// cell once.
std::vector<std::vector<Eigen::Index>> cell_places(const std::vector<TetMesh>& pieces,
                                                   const std::vector<std::filesystem::path>& files, Eigen::Index total)
{
    std::vector<std::vector<Eigen::Index>> place(pieces.size());
    std::vector<int> owner(static_cast<std::size_t>(total), -1);
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const VecX& ids = pieces[p].cell_data.at("element_id");
        for (Eigen::Index e = 0; e < ids.size(); ++e) {
            const double id = ids[e];
            if (!(id >= 0 && id < static_cast<double>(total) && id == std::floor(id)))
                throw InputError(files[p], 0, fmt::format("element_id {} of cell {} is not one of the {} cells' "
                                                          "0 … {}", id, e, total, total - 1));
            const auto at = static_cast<std::size_t>(id);
            if (owner[at] >= 0)
                throw InputError(files[p], 0, fmt::format("element_id {} is also in {}", at,
                                                          files[static_cast<std::size_t>(owner[at])].string()));
            owner[at] = static_cast<int>(p);
            place[p].push_back(static_cast<Eigen::Index>(at));
        }
    }
    return place;  // total cells and no id twice: every id once
}

}  // namespace

TetMesh read_pvtu(const std::filesystem::path& path, const ReadOptions& options)
{
    const std::string text = detail::read_file_contents(path);
    VtuReader reader(text, path, /*parallel=*/true);
    std::vector<std::filesystem::path> files;
    std::vector<TetMesh> pieces;
    for (const auto& [source, position] : reader.piece_sources()) {
        const std::filesystem::path file = path.parent_path() / source;
        std::error_code error;
        if (!std::filesystem::is_regular_file(file, error))
            throw InputError(path, 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(position), '\n'),
                             fmt::format("its piece {} does not exist", file.string()));
        pieces.push_back(read_vtu(file, options));
        files.push_back(file);
    }

    // Every piece holds the same arrays (the .pvtu declares one set for all).
    const TetMesh& first = pieces.front();
    auto names = [](const auto& map) {
        std::vector<std::string> n;
        for (const auto& [name, values] : map) n.push_back(name);
        return n;
    };
    for (std::size_t p = 1; p < pieces.size(); ++p)
        if (names(pieces[p].point_data) != names(first.point_data) || names(pieces[p].cell_data) != names(first.cell_data))
            throw InputError(files[p], 0, fmt::format("holds other arrays than the first piece, {}", files[0].string()));

    TetMesh whole;
    whole.region_names = first.region_names;
    // Points: by their vertex_id when the pieces have one (as `sinew run` writes them: the whole
    // mesh's numbering), else one per distinct position and point data, in piece order.
    const bool numbered = first.point_data.count("vertex_id") > 0;
    Eigen::Index total_points = 0;  // a bound on the vertex numbers: every vertex is in a piece
    for (const TetMesh& piece : pieces) total_points += piece.X.rows();
    std::vector<std::vector<Eigen::Index>> vertex_of(pieces.size());
    std::vector<std::pair<std::size_t, Eigen::Index>> origin;  // (piece, point) of each vertex
    std::map<std::string, Eigen::Index> by_key;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const TetMesh& piece = pieces[p];
        std::vector<const MatX*> data;
        for (const auto& [name, values] : piece.point_data) data.push_back(&values);
        for (Eigen::Index v = 0; v < piece.X.rows(); ++v) {
            Eigen::Index index = 0;
            if (numbered) {
                const double id = piece.point_data.at("vertex_id")(v, 0);
                if (!(id >= 0 && id < static_cast<double>(total_points) && id == std::floor(id)))
                    throw InputError(files[p], 0, fmt::format("vertex_id {} of point {} is not one of the pieces' "
                                                              "{} points' 0 … {}", id, v, total_points, total_points - 1));
                index = static_cast<Eigen::Index>(id);
                const auto at = static_cast<std::size_t>(index);
                if (at >= origin.size()) origin.resize(at + 1, {pieces.size(), 0});
                if (origin[at].first == pieces.size()) {
                    origin[at] = {p, v};
                } else if (pieces[origin[at].first].X.row(origin[at].second) != piece.X.row(v)) {
                    throw InputError(files[p], 0, fmt::format("vertex_id {} is also in {}, at another position", index,
                                                              files[origin[at].first].string()));
                }
            } else {
                const auto [it, inserted] = by_key.try_emplace(point_key(data, piece, v), static_cast<Eigen::Index>(origin.size()));
                if (inserted) origin.emplace_back(p, v);
                index = it->second;
            }
            vertex_of[p].push_back(index);
        }
    }
    for (std::size_t i = 0; i < origin.size(); ++i)
        if (origin[i].first == pieces.size())
            throw InputError(path, 0, fmt::format("no piece holds vertex {} (the pieces' vertex_id skip it)", i));
    const auto nv = static_cast<Eigen::Index>(origin.size());
    whole.X.resize(nv, 3);
    for (Eigen::Index i = 0; i < nv; ++i) whole.X.row(i) = pieces[origin[static_cast<std::size_t>(i)].first].X.row(origin[static_cast<std::size_t>(i)].second);
    for (const auto& [name, values] : first.point_data) {
        if (name == "vertex_id") continue;
        MatX joined(nv, values.cols());
        for (Eigen::Index i = 0; i < nv; ++i) {
            const auto [p, v] = origin[static_cast<std::size_t>(i)];
            joined.row(i) = pieces[p].point_data.at(name).row(v);
        }
        whole.point_data[name] = std::move(joined);
    }

    // Cells: at their element_id when the pieces have one, else in piece order.
    Eigen::Index total = 0;
    for (const TetMesh& piece : pieces) total += piece.T.rows();
    std::vector<std::vector<Eigen::Index>> place;
    if (first.cell_data.count("element_id")) {
        place = cell_places(pieces, files, total);
    } else {
        Eigen::Index next = 0;
        for (const TetMesh& piece : pieces) {
            place.emplace_back();
            for (Eigen::Index e = 0; e < piece.T.rows(); ++e) place.back().push_back(next++);
        }
    }
    whole.T.resize(total, 4);
    whole.region.resize(total);
    for (const auto& [name, values] : first.cell_data)
        if (name != "element_id") whole.cell_data[name].resize(total);
    for (std::size_t p = 0; p < pieces.size(); ++p)
        for (Eigen::Index e = 0; e < pieces[p].T.rows(); ++e) {
            const Eigen::Index at = place[p][static_cast<std::size_t>(e)];
            for (int k = 0; k < 4; ++k) whole.T(at, k) = static_cast<int>(vertex_of[p][static_cast<std::size_t>(pieces[p].T(e, k))]);
            whole.region[at] = pieces[p].region[e];
            for (auto& [name, values] : whole.cell_data) values[at] = pieces[p].cell_data.at(name)[e];
        }
    return whole;
}

TetMesh read_vtu_or_pvtu(const std::filesystem::path& path)
{
    return path.extension() == ".pvtu" ? read_pvtu(path) : read_vtu(path);
}

}  // namespace sinew::mesh
