#pragma once
/// @file
/// The spec of Sinew's scene file: the single description from which scenes are validated
/// and docs/scene.md is generated (`sinew docs scene`).

#include <sinew/scene/spec.hpp>

namespace sinew::scene {

/// The whole scene spec (built once, on first use).
const Spec& scene_spec();

/// The scene reference page, docs/scene.md.
std::string scene_reference_markdown();

}  // namespace sinew::scene
