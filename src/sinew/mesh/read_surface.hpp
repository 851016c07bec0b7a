#pragma once
/// @file
/// Reader for triangle surface meshes: Wavefront OBJ, OFF, STL (ASCII or binary) and PLY
/// (ASCII or binary), through the Open Asset Import Library (Assimp).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <sinew/mesh/surface_mesh.hpp>

namespace sinew::mesh {

/// The surface-mesh extensions read_surface understands, with the format of each.
std::vector<std::pair<std::string, std::string>> supported_surface_formats();

/// Whether `path`'s extension (case-insensitive) is one of supported_surface_formats().
bool is_surface_file(const std::filesystem::path& path);

/// How to read a surface.
struct SurfaceReadOptions {
    /// Vertices closer than this fraction of the bounding-box diagonal are welded. STL stores
    /// every triangle's corners separately, rounded to float, so a real STL needs a tolerance
    /// above 0; 1e-7 closes the ones we have seen without merging distinct vertices.
    double weld_tolerance = 1e-7;
};

/// Reads every triangle of the file (polygons are fanned into triangles; points and lines are
/// ignored), merges all its meshes into one, welds it (weld_vertices) and drops unused vertices.
/// Before Assimp parses the file, the counts in OFF and PLY headers and the size of a binary
/// STL are checked against the file, so that a truncated or hostile file is rejected with the
/// line (or byte offset) of the bad count instead of being parsed.
///
/// @param path  an .obj, .off, .stl or .ply file
/// @return the welded surface; not checked for closedness (check_closed_surface)
/// @throws InputError naming the file (and line or byte where known) and the problem
SurfaceMesh read_surface(const std::filesystem::path& path, const SurfaceReadOptions& options = {});

}  // namespace sinew::mesh
