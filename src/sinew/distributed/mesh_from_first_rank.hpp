#pragma once
/// @file
/// The scene's mesh loaded once, on rank 0, and sent to every rank: one process reads the file
/// (and runs TetGen on a surface, and writes its cache) instead of every rank at once, so a
/// cluster job puts one read on the shared file system, not one per rank, and every rank holds
/// the same bits. An error loading it (a malformed file, its line) ends every rank alike.
///
/// Example (on every rank):
///     const mesh::TetMesh mesh = mesh_from_first_rank(session, [&] { return mesh::read_mesh(path); });

#include <functional>

#include <sinew/distributed/session.hpp>
#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::distributed {

/// `load()` on rank 0, its mesh (positions, tets, regions and their names, cell and point
/// arrays) on every rank. Throws on every rank what `load` threw on rank 0
/// (Session::on_first_rank). Collective.
mesh::TetMesh mesh_from_first_rank(const Session& session, const std::function<mesh::TetMesh()>& load);

}  // namespace sinew::distributed
