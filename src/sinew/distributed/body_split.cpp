#include <sinew/distributed/body_split.hpp>

#include <sinew/common/error.hpp>
#include <sinew/distributed/graph_partition.hpp>
#include <sinew/distributed/from_first_rank.hpp>

namespace sinew::distributed {

BodySplit::BodySplit(const Session& session, std::string partitioner)
    : m_session(session), m_partitioner(std::move(partitioner))
{
    if (m_partitioner != "rcb" && m_partitioner != "petsc" && m_partitioner != "metis")
        fail("BodySplit: unknown partitioner '{}' (rcb, petsc or metis)", m_partitioner);
}

simulation::AcrossProcesses BodySplit::across_ranks()
{
    simulation::AcrossProcesses processes;
    const Session& session = m_session;
    processes.share_mesh = [&session](const std::function<mesh::TetMesh()>& load) {
        return mesh_from_first_rank(session, load);
    };
    processes.share_surface = [&session](const std::function<mesh::SurfaceMesh()>& load) {
        return surface_from_first_rank(session, load);
    };
    processes.share_parameter_file = [&session](const std::function<simulation::ParameterFile()>& load) {
        return parameter_file_from_first_rank(session, load);
    };
    processes.choose_elements = [this](const mesh::TetMesh& mesh, const fem::DofMap& dofs) { return make(mesh, dofs); };
    return processes;
}

simulation::KeptElements BodySplit::make(const mesh::TetMesh& mesh, const fem::DofMap& dofs)
{
    if (is_made()) fail("BodySplit: the body is split already (one model per split)");
    if (m_partitioner == "petsc")
        m_partition = graph_partition(m_session, mesh.T, m_session.size());
    else if (m_partitioner == "metis")
        m_partition = metis_partition(m_session, mesh.T, m_session.size());
    else
        m_partition = partition_elements(mesh.X, mesh.T, m_session.size());
    m_ownership = dof_ownership(mesh.T, mesh.num_vertices(), m_partition, dofs);
    m_vertex_sum = std::make_unique<VertexSum>(m_session, *m_ownership);
    const Session& session = m_session;
    simulation::KeptElements kept;
    kept.elements = own_elements();
    kept.sum = [sum = m_vertex_sum.get()](const VecX& own, VecX& total) { sum->add(own, total); };
    kept.min = [&session](double value) { return session.min(value); };
    kept.total = [&session](double value) { return session.sum(value); };
    kept.sum_on_own_vertices = [sum = m_vertex_sum.get()](const VecX& own, VecX& total) {
        sum->add_to_own_vertices(own, total);
    };
    for (int v = 0; v < mesh.num_vertices(); ++v)
        if (m_ownership->owner_of_vertex[static_cast<std::size_t>(v)] == m_session.rank())
            kept.owned_vertices.push_back(v);
    return kept;
}

void BodySplit::require_made() const
{
    if (!is_made()) fail("BodySplit: no model was built with across_ranks() yet, so the body is not split");
}

const ElementPartition& BodySplit::partition() const
{
    require_made();
    return m_partition;
}

const DofOwnership& BodySplit::ownership() const
{
    require_made();
    return *m_ownership;
}

const VertexSum& BodySplit::vertex_sum() const
{
    require_made();
    return *m_vertex_sum;
}

const std::vector<int>& BodySplit::own_elements() const
{
    require_made();
    return m_partition.elements[static_cast<std::size_t>(m_session.rank())];
}

void BodySplit::keep_partition_in_use()
{
    require_made();
    std::vector<int>().swap(m_partition.rank_of_element);
    // The distributed numbering lives on in each matrix's RankNumbering, the length of what
    // the rank holds; the other ranks' vertex and ghost lists were needed to set up the sums.
    DofOwnership& ownership = *m_ownership;
    std::vector<int>().swap(ownership.global_of_dof);
    std::vector<int>().swap(ownership.dof_of_global);
    for (std::size_t r = 0; r < ownership.vertices.size(); ++r)
        if (static_cast<int>(r) != m_session.rank()) {
            std::vector<int>().swap(ownership.vertices[r]);
            std::vector<int>().swap(ownership.ghosts[r]);
        }
    if (m_session.rank() == 0) return;
    for (std::size_t r = 0; r < m_partition.elements.size(); ++r)
        if (static_cast<int>(r) != m_session.rank()) std::vector<int>().swap(m_partition.elements[r]);
}

}  // namespace sinew::distributed
