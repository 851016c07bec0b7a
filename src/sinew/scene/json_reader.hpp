#pragma once
/// @file
/// Reading JSON text strictly: syntax errors name the line and column, and duplicate keys
/// (which JSON parsers usually resolve silently, last one wins) are errors naming their path.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace sinew::scene {

/// Parses `text`; `source` names it in error messages ("scene.json", "<string>").
/// Throws InputError ("<source>:<line>: ...") on a syntax error, SceneError on a duplicate key.
nlohmann::json parse_json(const std::string& text, const std::string& source);

/// Reads and parses a JSON file. Throws InputError if it cannot be read.
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace sinew::scene
