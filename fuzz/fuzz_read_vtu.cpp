// libFuzzer target: the VTK XML (.vtu) reader (ascii, base64, zlib, appended data), quadratic
// tets taken as their corner tets, then validation.
#include "fuzz_common.hpp"

#include <sinew/mesh/read_vtk.hpp>
#include <sinew/mesh/validate_mesh.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        sinew::mesh::ReadOptions options;
        options.corner_tets = true;
        auto mesh = sinew::mesh::parse_vtu(sinew::fuzz::as_text(data, size), "fuzz.vtu", options);
        sinew::mesh::validate_mesh(mesh, "fuzz.vtu");
    });
}
