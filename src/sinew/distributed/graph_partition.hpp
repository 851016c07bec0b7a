#pragma once
/// @file
/// Graph partitioning of the elements: the parts of the element face-adjacency graph with a
/// small edge cut, in balanced shares, by PETSc's MatPartitioning (PT-Scotch where PETSc has
/// it) or by METIS. The alternatives to partition_elements' coordinate bisection for irregular
/// meshes; the DOF ownership rules (dof_ownership) are the same for all.
///
/// Example (on every rank, inside a Session):
///     const ElementPartition p = graph_partition(session, mesh.T, session.size());
///     // or, in a build with METIS: metis_partition(session, mesh.T, session.size())
///     const DofOwnership own = dof_ownership(mesh.T, mesh.num_vertices(), p, dofs);
///     fmt::print("{} faces cut\n", edge_cut(element_graph(mesh.T), p));

#include <string>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>

namespace sinew::distributed {

/// The elements' dual graph: two tets are adjacent when they share a face. CSR: the
/// neighbours of element e are neighbours[offsets[e] … offsets[e+1]), increasing.
struct ElementGraph {
    std::vector<int> offsets;     ///< #T + 1
    std::vector<int> neighbours;  ///< 2 × (interior faces)
};

/// @param T  #T×4 tets (indices ≥ 0); a face shared by more than two tets (non-manifold)
///           links each pair of them
ElementGraph element_graph(const Tets& T);

/// The edges of `graph` (shared faces) whose two elements lie on different ranks, each
/// counted once.
long edge_cut(const ElementGraph& graph, const ElementPartition& partition);

/// The partition that puts element e on rank_of_element[e].
/// @throws Error when a rank lies outside [0, num_ranks)
ElementPartition partition_from_ranks(std::vector<int> rank_of_element, int num_ranks);

/// Whether this build's PETSc has PT-Scotch (then graph_partition's type unless an option
/// says otherwise).
bool has_ptscotch();

/// Splits the elements into `num_parts` parts with PETSc's MatPartitioning of element_graph(T),
/// distributed over the session's ranks (each holds a contiguous block of the graph's rows),
/// with unit weights, so the parts have nearly equal element counts (PT-Scotch's default
/// imbalance: 1 %). The type is PT-Scotch when PETSc has it, else PETSc's default; the PETSc
/// option `-mat_partitioning_type` overrides either. The result is gathered, so every rank
/// holds the same partition. Collective. Rank 0 logs the type used and the edge cut.
/// @param session  PETSc is running;  @param T  #T×4 tets;  @param num_parts  ≥ 1 (any count,
///        independent of the session's size)
/// @param type  set, when given, to the MatPartitioning type that ran
/// @throws Error when PETSc fails or returns a part outside [0, num_parts)
ElementPartition graph_partition(const Session& session, const Tets& T, int num_parts, std::string* type = nullptr);

/// Whether this build has METIS (Debian: libmetis-dev), so metis_partition works.
bool has_metis();

/// Splits the elements into `num_parts` parts with METIS's multilevel k-way partitioning of
/// element_graph(T) (METIS_PartGraphKway: unit weights, its default 3 % imbalance tolerance,
/// a fixed seed, so the same mesh gives the same parts on every run). METIS is serial: rank 0
/// builds the graph and partitions it, and sends the parts to the others, which never hold
/// the graph. Collective. Rank 0 logs the edge cut.
/// @param session  PETSc is running;  @param T  #T×4 tets;  @param num_parts  ≥ 1
/// @throws Error when the build has no METIS or METIS fails (naming its error), on every rank
ElementPartition metis_partition(const Session& session, const Tets& T, int num_parts);

}  // namespace sinew::distributed
