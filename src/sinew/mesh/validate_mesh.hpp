#pragma once
/// @file
/// The checks that turn a mesh read from a file into one that satisfies TetMesh's invariants.

#include <filesystem>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh {

/// Relative volume below which a tet counts as degenerate: |V| ≤ DEGENERATE_VOLUME · ℓ̄³, with
/// ℓ̄ the tet's mean edge length. A regular tet has V ≈ 0.118 ℓ̄³, so this flags only tets
/// flattened by ~11 orders of magnitude, whatever the mesh's units.
inline constexpr double DEGENERATE_VOLUME = 1e-12;

/// Checks `mesh` and repairs what can be repaired without guessing.
///
/// Checks, in this order (each failure throws InputError(source, 0, …) naming the vertex or
/// tet by its 0-based index): at least one vertex and one tet; every coordinate finite; every
/// index in [0, #V); no tet repeating a vertex; no degenerate tet (see DEGENERATE_VOLUME);
/// `region` has #T entries or none.
/// Repairs: an empty `region` becomes #T zeros; negatively oriented tets
/// (det[X1−X0, X2−X0, X3−X0] < 0) get their last two vertices swapped, with one sinew::warn
/// giving their number.
///
/// @param mesh  the mesh to check; T and region may be modified as described
/// @param source  the file the mesh came from, named in messages
/// @return the number of tets that were reoriented
int validate_mesh(TetMesh& mesh, const std::filesystem::path& source);

}  // namespace sinew::mesh
