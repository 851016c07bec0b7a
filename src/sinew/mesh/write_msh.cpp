#include <sinew/mesh/write_msh.hpp>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::mesh {

void write_msh(const std::filesystem::path& path, const TetMesh& mesh, const Points* x)
{
    const Points& P = x ? *x : mesh.X;
    if (P.rows() != mesh.X.rows()) fail("write_msh: {} positions for {} vertices", P.rows(), mesh.X.rows());
    const Eigen::Index nt = mesh.T.rows();
    const bool tagged = mesh.region.size() == nt;
    std::string out;
    out.reserve(static_cast<std::size_t>(60 * P.rows() + 40 * nt + 256));
    out += "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
    if (!mesh.region_names.empty()) {
        out += fmt::format("$PhysicalNames\n{}\n", mesh.region_names.size());
        for (const auto& [tag, name] : mesh.region_names) out += fmt::format("3 {} \"{}\"\n", tag, name);
        out += "$EndPhysicalNames\n";
    }
    // {} prints the shortest representation that reads back to the same double.
    out += fmt::format("$Nodes\n{}\n", P.rows());
    for (Eigen::Index i = 0; i < P.rows(); ++i) out += fmt::format("{} {} {} {}\n", i + 1, P(i, 0), P(i, 1), P(i, 2));
    out += "$EndNodes\n";
    out += fmt::format("$Elements\n{}\n", nt);
    for (Eigen::Index e = 0; e < nt; ++e) {
        const int tag = tagged ? mesh.region[e] : 0;
        // Type 4 (4-node tet), two tags: physical group and elementary entity.
        out += fmt::format("{} 4 2 {} {} {} {} {} {}\n", e + 1, tag, tag, mesh.T(e, 0) + 1, mesh.T(e, 1) + 1,
                           mesh.T(e, 2) + 1, mesh.T(e, 3) + 1);
    }
    out += "$EndElements\n";
    write_file_atomically(path, out);
}

}  // namespace sinew::mesh
