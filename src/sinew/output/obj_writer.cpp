#include <sinew/output/obj_writer.hpp>

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>

namespace sinew::output {

void write_obj(const std::filesystem::path& path, const Points& x, const Triangles& F)
{
    std::vector<int> new_index(static_cast<std::size_t>(x.rows()), -1);
    std::vector<int> used;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int c = 0; c < 3; ++c)
            if (new_index[F(f, c)] < 0) {
                new_index[F(f, c)] = 0;
                used.push_back(F(f, c));
            }
    std::sort(used.begin(), used.end());
    for (std::size_t i = 0; i < used.size(); ++i) new_index[used[i]] = static_cast<int>(i) + 1;  // OBJ is 1-based

    std::string out;
    out.reserve(40 * used.size() + 24 * static_cast<std::size_t>(F.rows()) + 64);
    out += "# boundary surface written by sinew\n";
    for (int v : used) out += fmt::format("v {:.9g} {:.9g} {:.9g}\n", x(v, 0), x(v, 1), x(v, 2));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        out += fmt::format("f {} {} {}\n", new_index[F(f, 0)], new_index[F(f, 1)], new_index[F(f, 2)]);
    write_file_atomically(path, out);
}

}  // namespace sinew::output
