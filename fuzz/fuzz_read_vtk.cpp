// libFuzzer target: the legacy VTK reader (ASCII and binary), quadratic tets taken as their
// corner tets so that that path is fuzzed too, then validation.
#include "fuzz_common.hpp"

#include <sinew/mesh/read_vtk.hpp>
#include <sinew/mesh/validate_mesh.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        sinew::mesh::ReadOptions options;
        options.corner_tets = true;
        auto mesh = sinew::mesh::parse_vtk(sinew::fuzz::as_text(data, size), "fuzz.vtk", options);
        sinew::mesh::validate_mesh(mesh, "fuzz.vtk");
    });
}
