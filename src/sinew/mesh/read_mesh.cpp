#include <sinew/mesh/read_mesh.hpp>

#include <algorithm>
#include <cctype>
#include <system_error>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/read_medit.hpp>
#include <sinew/mesh/read_msh.hpp>
#include <sinew/mesh/read_tetgen.hpp>
#include <sinew/mesh/validate_mesh.hpp>

namespace sinew::mesh {

std::vector<std::pair<std::string, std::string>> supported_mesh_formats()
{
    return {{".mesh", "MEDIT, ASCII"},
            {".msh", "Gmsh 2.2 or 4.1, ASCII or binary"},
            {".node", "TetGen .node with its .ele"},
            {".ele", "TetGen .ele with its .node"}};
}

TetMesh read_mesh(const std::filesystem::path& path)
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
