#pragma once
/// @file
/// Scenes written inline in tests, as JSON text.

#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

#include "support/paths.hpp"

namespace sinew::testing {

inline scene::Scene scene_from_text(const std::string& json_text)
{
    return scene::scene_from_json(scene::parse_json(json_text, "<test scene>"));
}

inline std::unique_ptr<simulation::Simulation> simulation_from_text(const std::string& json_text)
{
    return std::make_unique<simulation::Simulation>(scene_from_text(json_text));
}

/// tests/data/distributed/contact.json (a 300-tet block falls the last 0.2 mm onto frictional
/// ground, and a frictional box descends onto it, touching it at the end of the first step), with
/// another integrator and `changes` merged in (a JSON merge patch).
inline std::string squeezed_block_scene(const std::string& integrator, const nlohmann::json& changes = {})
{
    std::ifstream file(test_data("distributed/contact.json"));
    nlohmann::json scene = nlohmann::json::parse(file);
    scene["time"]["integrator"] = integrator;
    scene.merge_patch(changes);
    return scene.dump();
}

}  // namespace sinew::testing
