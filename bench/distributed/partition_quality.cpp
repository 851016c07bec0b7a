// The interface of each partitioner (docs/distributed.md): for every mesh or scene and part
// count, the ghost DOFs summed over the ranks (what each Newton solve's halo exchange moves),
// the largest rank's ghosts, the shared faces cut, and the largest part against the mean, for
// recursive coordinate bisection (`rcb`), PETSc's MatPartitioning (`petsc`, PT-Scotch) and, in
// builds with METIS, METIS's k-way partitioning (`metis`).
//
// Usage (after a build with PETSc; under mpirun too, where PT-Scotch runs in parallel):
//     build/bin/sinew_partition_quality [--parts 2,4] MESH_OR_SCENE...
// A .json argument is a scene: its mesh with its fixed DOFs; any other a mesh file, all free.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/distributed/graph_partition.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/model.hpp>

namespace {

using namespace sinew;

struct Quality {
    long ghosts = 0;        ///< Σ over ranks
    long max_ghosts = 0;    ///< the largest rank's
    long cut = 0;           ///< shared faces across parts
    double imbalance = 0;   ///< largest part / mean − 1
};

Quality quality(const mesh::TetMesh& mesh, const fem::DofMap& dofs, const distributed::ElementGraph& graph,
                const distributed::ElementPartition& p)
{
    const distributed::DofOwnership own = distributed::dof_ownership(mesh.T, mesh.num_vertices(), p, dofs);
    Quality q;
    std::size_t largest = 0;
    for (int r = 0; r < p.num_ranks; ++r) {
        const long g = static_cast<long>(own.ghosts[static_cast<std::size_t>(r)].size());
        q.ghosts += g;
        q.max_ghosts = std::max(q.max_ghosts, g);
        largest = std::max(largest, p.elements[static_cast<std::size_t>(r)].size());
    }
    q.cut = distributed::edge_cut(graph, p);
    q.imbalance = static_cast<double>(largest) * p.num_ranks / static_cast<double>(mesh.num_tets()) - 1;
    return q;
}

}  // namespace

int main(int argc, char** argv)
{
    std::vector<int> parts_list = {2, 4};
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--parts" && i + 1 < argc) {
            parts_list.clear();
            std::string list = argv[++i];
            for (std::size_t p = 0; p <= list.size();) {
                const std::size_t comma = std::min(list.find(',', p), list.size());
                parts_list.push_back(std::atoi(list.substr(p, comma - p).c_str()));
                p = comma + 1;
            }
        } else {
            inputs.push_back(a);
        }
    }
    if (inputs.empty()) {
        std::fprintf(stderr, "usage: sinew_partition_quality [--parts 2,4] MESH_OR_SCENE...\n");
        return 2;
    }
    try {
        const distributed::Session session("", "");
        const std::string names = distributed::has_metis() ? "RCB / PT-Scotch / METIS" : "RCB / PT-Scotch";
        if (session.rank() == 0)
            std::printf("| mesh | tets | free DOFs | parts | ghost DOFs %s (max per rank) | faces cut %s | largest "
                        "part over mean %s |\n|---|---|---|---|---|---|---|\n",
                        names.c_str(), names.c_str(), names.c_str());
        for (const std::string& input : inputs) {
            mesh::TetMesh mesh;
            fem::DofMap dofs;
            if (input.size() > 5 && input.substr(input.size() - 5) == ".json") {
                const simulation::Model model(scene::load_scene(input));
                mesh = model.mesh();
                dofs = model.dofs();
            } else {
                mesh = mesh::read_mesh(input);
                dofs = fem::DofMap(std::vector<bool>(static_cast<std::size_t>(3 * mesh.num_vertices()), false));
            }
            const distributed::ElementGraph graph = distributed::element_graph(mesh.T);
            for (int parts : parts_list) {
                const Quality rcb = quality(mesh, dofs, graph, distributed::partition_elements(mesh.X, mesh.T, parts));
                std::string type;
                std::vector<Quality> q = {
                    rcb, quality(mesh, dofs, graph, distributed::graph_partition(session, mesh.T, parts, &type))};
                if (distributed::has_metis())
                    q.push_back(quality(mesh, dofs, graph, distributed::metis_partition(session, mesh.T, parts)));
                std::string ghosts, cuts, imbalances;
                for (const Quality& each : q) {
                    const char* separator = ghosts.empty() ? "" : " / ";
                    ghosts += fmt::format("{}{} ({})", separator, each.ghosts, each.max_ghosts);
                    cuts += fmt::format("{}{}", separator, each.cut);
                    imbalances += fmt::format("{}{:+.1f} %", separator, 100 * each.imbalance);
                }
                if (session.rank() == 0)
                    std::printf("| %s | %d | %d | %d | %s | %s | %s (%s) |\n", input.c_str(), mesh.num_tets(),
                                dofs.num_free(), parts, ghosts.c_str(), cuts.c_str(), imbalances.c_str(), type.c_str());
            }
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
