// libFuzzer target: the Gmsh .msh reader (2.2 and 4.1, ASCII and binary), then validation.
#include "fuzz_common.hpp"

#include <sinew/mesh/read_msh.hpp>
#include <sinew/mesh/validate_mesh.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        auto mesh = sinew::mesh::parse_msh(sinew::fuzz::as_text(data, size), "fuzz.msh");
        sinew::mesh::validate_mesh(mesh, "fuzz.msh");
    });
}
