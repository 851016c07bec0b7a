#pragma once
/// @file
/// Resolving a scene's selectors on a mesh's rest shape.

#include <vector>

#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::simulation {

/// Sorted vertex indices chosen by `selector` (vertices used by no tet are never chosen).
/// Throws SceneError naming selector.json_path if it selects nothing, names an unknown region
/// or an index out of range.
std::vector<int> select_vertices(const scene::Selector& selector, const mesh::TetMesh& mesh);

/// Sorted element indices chosen by `selector` (geometric selectors test the centroid).
/// Throws SceneError as select_vertices does.
std::vector<int> select_elements(const scene::Selector& selector, const mesh::TetMesh& mesh);

}  // namespace sinew::simulation
