// libFuzzer target: the surface reader (OBJ, OFF, STL, PLY through Assimp, with Sinew's own
// header checks and welding). read_surface takes a path, so each input is written to a file in
// tmpfs whose extension is guessed from the contents: "ply" → .ply, "OFF" → .off,
// "solid" → .stl, a NUL byte in the first 84 bytes → .stl (binary), anything else → .obj.
#include "fuzz_common.hpp"

#include <sinew/mesh/read_surface.hpp>

namespace {

std::string extension_for(std::string_view input)
{
    if (input.starts_with("ply")) return ".ply";
    if (input.starts_with("OFF") || input.starts_with("COFF") || input.starts_with("NOFF")) return ".off";
    if (input.starts_with("solid")) return ".stl";
    if (input.substr(0, 84).find('\0') != std::string_view::npos) return ".stl";
    return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        const std::string_view input = sinew::fuzz::as_text(data, size);
        const auto path = sinew::fuzz::write_scratch("input" + extension_for(input), input);
        sinew::mesh::read_surface(path);
    });
}
