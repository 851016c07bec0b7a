// libFuzzer target: the TetGen .node/.ele reader, then validation. The input is the .node
// text, a NUL byte, then the .ele text (fuzz/run.sh builds its seeds so); without a NUL the
// whole input is the .node file and the .ele file is empty.
#include "fuzz_common.hpp"

#include <sinew/mesh/read_tetgen.hpp>
#include <sinew/mesh/validate_mesh.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return sinew::fuzz::expect_sinew_errors_only([&] {
        const std::string_view input = sinew::fuzz::as_text(data, size);
        const auto split = input.find('\0');
        const std::string_view node = input.substr(0, split);
        const std::string_view ele =
            split == std::string_view::npos ? std::string_view{} : input.substr(split + 1);
        auto mesh = sinew::mesh::parse_tetgen(node, "fuzz.node", ele, "fuzz.ele");
        sinew::mesh::validate_mesh(mesh, "fuzz.node");
    });
}
