#pragma once
/// @file
/// Options of read_mesh that go beyond choosing a reader.

#include <filesystem>
#include <string>

#include <sinew/mesh/read_surface.hpp>
#include <sinew/mesh/tetrahedralize.hpp>

namespace sinew::mesh {

/// How read_mesh turns a file into a linear tet mesh.
struct ReadOptions {
    /// Quadratic tets (VTK tetra10): when true each is replaced by its corner tet and the
    /// mid-edge nodes are dropped; when false they are an error (Sinew's elements are linear).
    bool corner_tets = false;
    /// VTK files: the integer cell array whose values become the region tags; "" picks the first
    /// of "region", "RegionId", "gmsh:physical", "CellEntityIds", "MaterialIds", "medit:ref".
    std::string region_array;
    /// Surface files: welding before tetrahedralization.
    SurfaceReadOptions surface;
    /// Surface files: the mesher's quality and size controls.
    TetrahedralizeOptions tetrahedralize;
    /// Surface files: a folder for finished tetrahedralizations, keyed by the surface file's
    /// contents and the options, so that a scene reloads its mesh instead of remeshing; empty
    /// disables the cache.
    std::filesystem::path cache_directory;
};

}  // namespace sinew::mesh
