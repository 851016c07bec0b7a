#include <sinew/mesh/write_medit.hpp>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>

namespace sinew::mesh {

void write_medit(const std::filesystem::path& path, const TetMesh& mesh)
{
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "MeshVersionFormatted 2\nDimension 3\n\nVertices\n{}\n",
                   mesh.X.rows());
    // "{}" is the shortest representation that round-trips (fmt's default for doubles).
    for (Eigen::Index v = 0; v < mesh.X.rows(); ++v)
        fmt::format_to(std::back_inserter(out), "{} {} {} 0\n", mesh.X(v, 0), mesh.X(v, 1),
                       mesh.X(v, 2));
    fmt::format_to(std::back_inserter(out), "\nTetrahedra\n{}\n", mesh.T.rows());
    const bool tagged = mesh.region.size() == mesh.T.rows();
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
        fmt::format_to(std::back_inserter(out), "{} {} {} {} {}\n", mesh.T(t, 0) + 1,
                       mesh.T(t, 1) + 1, mesh.T(t, 2) + 1, mesh.T(t, 3) + 1,
                       tagged ? mesh.region(t) : 0);
    fmt::format_to(std::back_inserter(out), "\nEnd\n");
    write_file_atomically(path, std::string_view(out.data(), out.size()));
}

}  // namespace sinew::mesh
