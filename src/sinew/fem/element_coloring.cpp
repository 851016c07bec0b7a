#include <sinew/fem/element_coloring.hpp>

#include <bit>
#include <cstdint>

namespace sinew::fem {

std::vector<int> color_elements(const Tets& T, int num_vertices)
{
    // used[v] holds one bit per colour already taken by an element around vertex v; most
    // vertices need one 64-bit word, high-valence ones grow more.
    std::vector<std::vector<std::uint64_t>> used(num_vertices, std::vector<std::uint64_t>(1, 0));
    std::vector<int> color(T.rows());
    std::vector<std::uint64_t> taken;
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        taken.assign(1, 0);
        for (int a = 0; a < 4; ++a) {
            const auto& words = used[T(e, a)];
            if (words.size() > taken.size()) taken.resize(words.size(), 0);
            for (std::size_t w = 0; w < words.size(); ++w) taken[w] |= words[w];
        }
        std::size_t word = 0;
        while (word < taken.size() && taken[word] == ~std::uint64_t{0}) ++word;
        const int bit = word < taken.size() ? std::countr_one(taken[word]) : 0;
        const int c = static_cast<int>(64 * word) + bit;
        color[e] = c;
        for (int a = 0; a < 4; ++a) {
            auto& words = used[T(e, a)];
            if (words.size() <= word) words.resize(word + 1, 0);
            words[word] |= std::uint64_t{1} << bit;
        }
    }
    return color;
}

}  // namespace sinew::fem
