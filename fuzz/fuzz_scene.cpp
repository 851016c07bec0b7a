// libFuzzer target: scene files: the strict JSON reader, then the scene spec's validation and
// the conversion to Scene structs (scene_from_json). Meshes named by a scene are not read here
// (the mesh targets cover the readers).
#include "fuzz_common.hpp"

#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        const std::string text(sinew::fuzz::as_text(data, size));
        const auto document = sinew::scene::parse_json(text, "fuzz.json");
        sinew::scene::scene_from_json(document, sinew::fuzz::scratch_dir() / "fuzz.json");
    });
}
