#include <sinew/mesh/read_surface.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <string_view>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/scanner.hpp>

namespace sinew::mesh {
namespace {

std::string lower_extension(const std::filesystem::path& path)
{
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

/// Lines after the scanner's position that hold something other than blanks and comments.
long long count_data_lines(std::string_view text, std::size_t from)
{
    long long lines = 0;
    bool content = false;
    for (std::size_t i = from; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            lines += content;
            content = false;
        } else if (!std::isspace(static_cast<unsigned char>(c))) {
            content = true;
        }
    }
    return lines + content;
}

/// OFF: "OFF" (or COFF, NOFF, …) then "#V #F #E"; the body must have a line per vertex and face.
void check_off_header(const std::filesystem::path& path, std::string_view text)
{
    detail::Scanner s(path, text, '#');
    s.skip_space();
    std::string_view keyword = s.token();
    if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
        s.fail("not an OFF file: it does not start with OFF (found {})", detail::quote_token(keyword));
    s.skip_space();
    const long line = s.line();
    const int nv = s.count(s.token(), "vertex count");
    const int nf = s.count(s.token(), "face count");
    s.skip_rest_of_line();
    const long long available = count_data_lines(text, s.position());
    if (available < static_cast<long long>(nv) + nf)
        throw InputError(path, line,
                         fmt::format("the header promises {} vertices and {} faces, but only {} lines "
                                     "follow (the file is truncated or the counts are wrong)",
                                     nv, nf, available));
    // Assimp drops faces with out-of-range indices without a word, which would open the
    // surface; check them here, where the line is known.
    for (int v = 0; v < nv; ++v) {
        s.skip_space();
        s.skip_rest_of_line();
    }
    for (int f = 0; f < nf; ++f) {
        s.skip_space();
        const int n = s.count(s.token_on_line(), "face size");
        for (int k = 0; k < n; ++k) {
            const long long index = s.integer(s.token_on_line(), "vertex index");
            if (index < 0 || index >= nv)
                s.fail("face uses vertex {}, but there are {} (numbered from 0)", index, nv);
        }
        s.skip_rest_of_line();
    }
}

/// PLY: the header's element counts against the lines (ASCII) or bytes (binary) that follow.
void check_ply_header(const std::filesystem::path& path, std::string_view text)
{
    detail::Scanner s(path, text);
    if (s.token() != "ply") s.fail("not a PLY file: it does not start with 'ply'");
    std::string format;
    struct Element {
        std::string name;
        long long count = 0;
        long line = 0;
        std::uint64_t fixed_bytes = 0;    // bytes of its scalar properties
        std::uint64_t min_list_bytes = 0; // smallest size of its list properties (3 entries)
        int properties = 0;
        std::vector<bool> is_list;        // per property, in order
    };
    std::vector<Element> elements;
    auto type_size = [&](std::string_view type) -> std::uint64_t {
        if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
        if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
        if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
            type == "float32")
            return 4;
        if (type == "double" || type == "float64") return 8;
        s.fail("unknown PLY property type {}", detail::quote_token(type));
    };
    for (;;) {
        s.skip_space();
        if (s.at_end()) s.fail("the PLY header has no end_header line");
        const std::string_view keyword = s.token_on_line();
        if (keyword == "end_header") break;
        if (keyword == "format") {
            format = std::string(s.token_on_line());
        } else if (keyword == "element") {
            Element e;
            e.line = s.line();
            e.name = std::string(s.token_on_line());
            e.count = s.count(s.token_on_line(), "element count");
            elements.push_back(e);
        } else if (keyword == "property") {
            if (elements.empty()) s.fail("a PLY property before any element");
            const std::string_view type = s.token_on_line();
            if (type == "list") {
                const std::uint64_t count_bytes = type_size(s.token_on_line());
                const std::uint64_t entry_bytes = type_size(s.token_on_line());
                elements.back().min_list_bytes += count_bytes + 3 * entry_bytes;
            } else {
                elements.back().fixed_bytes += type_size(type);
            }
            ++elements.back().properties;
            elements.back().is_list.push_back(type == "list");
        } else if (keyword != "comment" && keyword != "obj_info") {
            // Assimp skips what it does not know, so a misspelt 'property' would leave an
            // element of empty records that it then reads billions of times.
            s.fail("unknown PLY header line {}", detail::quote_token(keyword));
        }
        s.skip_rest_of_line();
    }
    for (const Element& e : elements)
        if (e.count > 0 && e.properties == 0)
            throw InputError(path, e.line, fmt::format("PLY element '{}' has {} entries but no properties",
                                                       e.name, e.count));
    s.skip_rest_of_line();
    if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        s.fail("unknown PLY format {}", detail::quote_token(format));
    if (!s.at_end()) s.end_text_line();
    if (format == "ascii") {
        long long needed = 0;
        for (const Element& e : elements) needed += e.count;
        const long long available = count_data_lines(text, s.position());
        if (available < needed)
            throw InputError(path, elements.empty() ? 0 : elements.front().line,
                             fmt::format("the header promises {} element lines, but only {} follow "
                                         "(the file is truncated or the counts are wrong)",
                                         needed, available));
        // One entry per line, each with its properties' values: a list's length is read
        // against the values its line has, as Assimp would otherwise reserve whatever length
        // a damaged line gives (gigabytes).
        for (const Element& e : elements)
            for (long long entry = 0; entry < e.count; ++entry) {
                s.skip_space();
                for (const bool list : e.is_list) {
                    const long long n = list ? s.count(s.token_on_line(), "list length") : 1;
                    for (long long k = 0; k < n; ++k)
                        if (s.token_on_line().empty())
                            s.fail("PLY element '{}' entry {} ends early: {} more value{} expected on its line",
                                   e.name, entry, n - k, n - k == 1 ? "" : "s");
                }
                s.skip_rest_of_line();
            }
        return;
    }
    std::uint64_t needed = 0;
    for (const Element& e : elements) {
        const std::uint64_t record = e.fixed_bytes + (e.name == "face" ? e.min_list_bytes : 0);
        needed += static_cast<std::uint64_t>(e.count) * record;
    }
    if (needed > s.remaining())
        throw InputError(path, 0,
                         fmt::format("byte offset {}: the header's element counts need at least {} bytes "
                                     "of binary data, but the file has {} (truncated, or wrong counts)",
                                     s.position(), needed, s.remaining()));
}

/// Binary STL: 80-byte header, a uint32 triangle count, 50 bytes per triangle.
void check_stl(const std::filesystem::path& path, std::string_view text)
{
    const bool starts_solid = text.substr(0, 5) == "solid";
    if (text.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, text.data() + 80, 4);  // little-endian, as STL specifies
        const std::uint64_t expected = 84 + 50 * static_cast<std::uint64_t>(count);
        if (expected == text.size()) return;
        // An ASCII STL starts with "solid"; binary files may too (their header is free text),
        // which is why the size decides first.
        if (starts_solid && text.find("facet") != std::string_view::npos) return;
        throw InputError(path, 0,
                         fmt::format("byte offset 80: a binary STL with {} triangles has {} bytes, but "
                                     "this file has {} (truncated, or not an STL file)",
                                     count, expected, text.size()));
    }
    if (!starts_solid)
        throw InputError(path, 0, fmt::format("not an STL file: {} bytes, too short for a binary STL "
                                              "and not starting with 'solid'", text.size()));
}

}  // namespace

std::vector<std::pair<std::string, std::string>> supported_surface_formats()
{
    return {{".obj", "Wavefront OBJ surface"},
            {".off", "OFF surface"},
            {".stl", "STL surface, ASCII or binary (vertices welded)"},
            {".ply", "PLY surface, ASCII or binary"}};
}

bool is_surface_file(const std::filesystem::path& path)
{
    const std::string extension = lower_extension(path);
    for (const auto& [ext, format] : supported_surface_formats())
        if (ext == extension) return true;
    return false;
}

SurfaceMesh read_surface(const std::filesystem::path& path, const SurfaceReadOptions& options)
{
    const std::string text = detail::read_file_contents(path);
    const std::string extension = lower_extension(path);
    if (text.empty()) throw InputError(path, 0, "the file is empty");
    if (extension == ".off") check_off_header(path, text);
    if (extension == ".ply") check_ply_header(path, text);
    if (extension == ".stl") check_stl(path, text);

    Assimp::Importer importer;
    // No JoinIdenticalVertices: it compares normals too (an OBJ with per-face normals would stay
    // split), so welding is done below on positions alone. No Triangulate or SortByPType
    // either: on faces a malformed file leaves inconsistent, they end the process with an
    // assertion of Debian's Assimp (found by fuzz/fuzz_read_surface), so polygons are fanned
    // below, with their indices checked.
    const unsigned flags = aiProcess_ValidateDataStructure;
    const aiScene* scene =
        importer.ReadFileFromMemory(text.data(), text.size(), flags, extension.substr(1).c_str());
    if (scene == nullptr)
        throw InputError(path, 0, fmt::format("cannot read the surface: {}", importer.GetErrorString()));

    SurfaceMesh surface;
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
    // Meshes hang off nodes whose transforms place them; OBJ, OFF, STL and PLY have one
    // identity node, but following the tree is what the format allows.
    auto visit = [&](auto&& self, const aiNode* node, const aiMatrix4x4& parent) -> void {
        const aiMatrix4x4 transform = parent * node->mTransformation;
        for (unsigned m = 0; m < node->mNumMeshes; ++m) {
            const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
            const int base = static_cast<int>(vertices.size());
            for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
                const aiVector3D p = transform * mesh->mVertices[v];
                vertices.emplace_back(p.x, p.y, p.z);
            }
            for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
                const aiFace& face = mesh->mFaces[f];
                if (face.mNumIndices < 3 || face.mIndices == nullptr) continue;  // points, lines
                for (unsigned k = 0; k < face.mNumIndices; ++k)
                    if (face.mIndices[k] >= mesh->mNumVertices)
                        throw InputError(path, 0,
                                         fmt::format("face {} refers to vertex {} but its mesh has {} vertices",
                                                     f, face.mIndices[k], mesh->mNumVertices));
                for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
                    triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                                         base + static_cast<int>(face.mIndices[k]),
                                         base + static_cast<int>(face.mIndices[k + 1])});
            }
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) self(self, node->mChildren[c], transform);
    };
    if (scene->mRootNode != nullptr) visit(visit, scene->mRootNode, aiMatrix4x4());
    if (triangles.empty()) throw InputError(path, 0, "the file has no triangles");

    surface.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
    for (std::size_t v = 0; v < vertices.size(); ++v) surface.V.row(static_cast<Eigen::Index>(v)) = vertices[v];
    surface.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) surface.F(static_cast<Eigen::Index>(f), k) = triangles[f][k];
    if (!surface.V.allFinite()) throw InputError(path, 0, "the surface has a non-finite coordinate");

    const double diagonal = (surface.V.colwise().maxCoeff() - surface.V.colwise().minCoeff()).norm();
    weld_vertices(surface, options.weld_tolerance * diagonal);
    return surface;
}

}  // namespace sinew::mesh
