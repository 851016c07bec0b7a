#pragma once
/// @file
/// The body split over the ranks of a Session: the element partition, the DOF ownership and
/// the sum over the ranks of vertex vectors (VertexSum). It is made while each rank's Model is
/// built (across_ranks(): the model asks once its mesh and DOF map are known), so the model
/// stores the rank's own elements' rest shapes, material rows and output arrays and never the
/// whole body's; the DistributedSystem and its terms then share it. The files the scene names
/// (the mesh, surfaces, parameter files) are read on rank 0 and sent to the others
/// (from_first_rank.hpp).
///
/// Example (on every rank, docs/distributed.md):
///     distributed::BodySplit split(session, scene.partitioner);
///     simulation::Simulation sim(scene, split.across_ranks());
///     distributed::DistributedSystem body(session, sim.model(), split);

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/distributed/vertex_sum.hpp>
#include <sinew/simulation/model.hpp>

namespace sinew::distributed {

class BodySplit {
public:
    /// @param session  outlives this
    /// @param partitioner  solver.partitioner: "rcb" (partition_elements), "petsc"
    ///        (graph_partition) or "metis" (metis_partition); anything else is refused (Error)
    BodySplit(const Session& session, std::string partitioner);
    BodySplit(const BodySplit&) = delete;
    BodySplit& operator=(const BodySplit&) = delete;

    /// For the Model's constructor: the scene's files read on rank 0 for all (from_first_rank.hpp);
    /// then the split: partitions the mesh, assigns its free DOFs to the ranks and keeps the
    /// rank's partition elements, summed over the ranks with vertex_sum(). Collective (every
    /// rank builds its model alike). Refers to this object, which must outlive the call.
    simulation::AcrossProcesses across_ranks();

    /// Whether a model was built with across_ranks() (the body is split).
    bool is_made() const { return m_ownership.has_value(); }
    /// The following need is_made() (else Error).
    const ElementPartition& partition() const;
    const DofOwnership& ownership() const;
    const VertexSum& vertex_sum() const;
    /// This rank's elements, in the partition's order (its model's elastic_elements()).
    const std::vector<int>& own_elements() const;

    /// Once the DistributedSystem is built: the partition keeps what is read from then on, this
    /// rank's element list, and on rank 0 every rank's (it puts gathered element values in
    /// mesh order). The element → rank map goes from every rank; the other ranks no longer hold
    /// anything per element of the whole mesh here. So do the ownership's DOF numbering
    /// (global_of_dof, dof_of_global: the matrices keep their rank's part, RankNumbering) and
    /// the other ranks' vertex and ghost lists.
    void keep_partition_in_use();

private:
    simulation::KeptElements make(const mesh::TetMesh& mesh, const fem::DofMap& dofs);
    void require_made() const;

    const Session& m_session;
    std::string m_partitioner;
    ElementPartition m_partition;
    std::optional<DofOwnership> m_ownership;
    std::unique_ptr<VertexSum> m_vertex_sum;
};

}  // namespace sinew::distributed
