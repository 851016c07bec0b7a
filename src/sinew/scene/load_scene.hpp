#pragma once
/// @file
/// Scene files in, validated Scene structs out.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <sinew/scene/scene.hpp>

namespace sinew::scene {

/// Reads, validates and converts a scene file. Relative mesh paths resolve against its folder.
/// Throws InputError (syntax, with line) or SceneError (content, with JSON path), each naming
/// the file.
Scene load_scene(const std::filesystem::path& path);

/// Validates and converts a parsed scene. `source` names it in messages and anchors relative
/// paths ("" → the working directory).
Scene scene_from_json(const nlohmann::json& document, const std::filesystem::path& source = {});

/// The validated scene with every default filled in (what `sinew validate --print` shows).
nlohmann::json complete_scene_json(const nlohmann::json& document);

}  // namespace sinew::scene
