#pragma once
/// @file
/// Scenes written inline in tests, as JSON text.

#include <memory>
#include <string>

#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::testing {

inline scene::Scene scene_from_text(const std::string& json_text)
{
    return scene::scene_from_json(scene::parse_json(json_text, "<test scene>"));
}

inline std::unique_ptr<simulation::Simulation> simulation_from_text(const std::string& json_text)
{
    return std::make_unique<simulation::Simulation>(scene_from_text(json_text));
}

}  // namespace sinew::testing
