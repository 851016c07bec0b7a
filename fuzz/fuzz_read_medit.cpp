// libFuzzer target: the MEDIT .mesh reader, then mesh validation (as read_mesh does).
#include "fuzz_common.hpp"

#include <sinew/mesh/read_medit.hpp>
#include <sinew/mesh/validate_mesh.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        auto mesh = sinew::mesh::parse_medit(sinew::fuzz::as_text(data, size), "fuzz.mesh");
        sinew::mesh::validate_mesh(mesh, "fuzz.mesh");
    });
}
