#pragma once
/// @file
/// The files a scene names loaded once, on rank 0, and sent to every rank: the simulation mesh,
/// surfaces (a mesh obstacle's, the display mesh) and per-element parameter files. One process
/// reads each file (and runs TetGen on a surface, and writes its cache) instead of every rank
/// at once, so a cluster job puts one read per file on the shared file system, not one per
/// rank, and every rank holds the same bits. An error loading one (a malformed file, its line)
/// ends every rank alike (Session::on_first_rank).
///
/// Example (on every rank):
///     const mesh::TetMesh mesh = mesh_from_first_rank(session, [&] { return mesh::read_mesh(path); });

#include <functional>

#include <sinew/distributed/session.hpp>
#include <sinew/mesh/surface_mesh.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/simulation/material_parameters.hpp>

namespace sinew::distributed {

/// `load()` on rank 0, its result on every rank; what `load` threw on rank 0 is thrown on
/// every rank (Session::on_first_rank). Collective.
/// The mesh: positions, tets, regions and their names, cell and point arrays.
mesh::TetMesh mesh_from_first_rank(const Session& session, const std::function<mesh::TetMesh()>& load);
/// A surface: positions and triangles.
mesh::SurfaceMesh surface_from_first_rank(const Session& session, const std::function<mesh::SurfaceMesh()>& load);
/// A parameter file: its path and columns.
simulation::ParameterFile parameter_file_from_first_rank(const Session& session,
                                                         const std::function<simulation::ParameterFile()>& load);

}  // namespace sinew::distributed
