#include <sinew/mesh/read_mesh.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <system_error>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/read_medit.hpp>
#include <sinew/mesh/read_msh.hpp>
#include <sinew/mesh/read_tetgen.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/mesh/scanner.hpp>
#include <sinew/mesh/validate_mesh.hpp>
#include <sinew/mesh/write_msh.hpp>

namespace sinew::mesh {

std::vector<std::pair<std::string, std::string>> supported_mesh_formats()
{
    return {{".mesh", "MEDIT, ASCII"},
            {".msh", "Gmsh 2.2 or 4.1, ASCII or binary"},
            {".node", "TetGen .node with its .ele"},
            {".ele", "TetGen .ele with its .node"},
            {".vtk", "legacy VTK unstructured grid, ASCII or binary"},
            {".vtu", "VTK XML unstructured grid: ascii, base64, zlib, appended"},
            {".pvtu", "VTK XML parallel unstructured grid: its .vtu pieces joined"},
            {".obj", "Wavefront OBJ surface, tetrahedralized"},
            {".off", "OFF surface, tetrahedralized"},
            {".stl", "STL surface (ASCII or binary, welded), tetrahedralized"},
            {".ply", "PLY surface (ASCII or binary), tetrahedralized"}};
}

namespace {

/// FNV-1a, 64 bits: a stable hash (unlike std::hash) for cache file names.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 14695981039346656037ULL)
{
    for (const char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ULL;
    }
    return hash;
}

std::string options_key(const ReadOptions& options)
{
    // Bump the leading version when the meshing pipeline changes what it produces.
    return fmt::format("v1 {} weld={:.17g}", options.tetrahedralize.switches(), options.surface.weld_tolerance);
}

TetMesh mesh_surface(const std::filesystem::path& path, const ReadOptions& options)
{
    if (!options.cache_directory.empty()) {
        const std::filesystem::path cached = tetrahedralization_cache_file(path, options);
        std::error_code error;
        if (std::filesystem::exists(cached, error)) {
            info("{}: using the cached tetrahedralization {}", path.string(), cached.string());
            return read_msh(cached);
        }
    }
    const SurfaceMesh surface = read_surface(path, options.surface);
    TetMesh mesh = tetrahedralize(surface, options.tetrahedralize, path);
    info("{}: tetrahedralized {} triangles into {} tets on {} vertices (TetGen -{})", path.string(),
         surface.num_triangles(), mesh.num_tets(), mesh.num_vertices(), options.tetrahedralize.switches());
    if (!options.cache_directory.empty()) {
        // A cache that cannot be written (a read-only folder) costs time, not correctness.
        try {
            write_msh(tetrahedralization_cache_file(path, options), mesh);
        } catch (const Error& e) {
            warn("{}: the tetrahedralization is not cached: {}", path.string(), e.what());
        }
    }
    return mesh;
}

}  // namespace

std::filesystem::path tetrahedralization_cache_file(const std::filesystem::path& surface_file,
                                                    const ReadOptions& options)
{
    const std::string contents = detail::read_file_contents(surface_file);
    const std::uint64_t hash = fnv1a(options_key(options), fnv1a(contents));
    return options.cache_directory / fmt::format("{}-{:016x}.msh", surface_file.stem().string(), hash);
}

TetMesh read_mesh(const std::filesystem::path& path) { return read_mesh(path, ReadOptions{}); }

TetMesh read_mesh(const std::filesystem::path& path, const ReadOptions& options)
{
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });

    // Existence first: a mistyped path is a likelier mistake than an unsupported format.
    // (An error here, e.g. a folder without permission, is left to the reader to report.)
    std::error_code error;
    if (!std::filesystem::exists(path, error) && !error)
        throw InputError(path, 0, "the file does not exist");

    TetMesh mesh;
    if (extension == ".mesh") {
        mesh = read_medit(path);
    } else if (extension == ".msh") {
        mesh = read_msh(path);
    } else if (extension == ".node" || extension == ".ele") {
        mesh = read_tetgen(path);
    } else if (extension == ".vtk") {
        mesh = read_vtk(path, options);
    } else if (extension == ".vtu") {
        mesh = read_vtu(path, options);
    } else if (extension == ".pvtu") {
        mesh = read_pvtu(path, options);
    } else if (is_surface_file(path)) {
        mesh = mesh_surface(path, options);
    } else {
        std::string supported;
        for (const auto& [ext, format] : supported_mesh_formats())
            supported += fmt::format("{}{} ({})", supported.empty() ? "" : ", ", ext, format);
        const std::string problem =
            extension.empty()
                ? fmt::format("the file name has no extension; supported are {}", supported)
                : fmt::format("unsupported mesh file extension '{}'; supported are {}", extension,
                              supported);
        throw InputError(path, 0, problem);
    }
    validate_mesh(mesh, path);
    return mesh;
}

}  // namespace sinew::mesh
