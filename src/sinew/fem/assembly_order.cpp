#include <sinew/fem/assembly_order.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <numeric>

namespace sinew::fem {
namespace {

/// Spreads the low 21 bits of v so that two zero bits separate each (for 3-D interleaving).
std::uint64_t spread_bits(std::uint64_t v)
{
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

}  // namespace

int default_partition_size(int num_tets) { return std::clamp(num_tets / 64, 128, 4096); }

AssemblyOrder assembly_order(const Points& X, const Tets& T, int partition_size)
{
    const int nt = static_cast<int>(T.rows());
    const int nv = static_cast<int>(X.rows());
    AssemblyOrder order;
    order.elements.resize(nt);
    std::iota(order.elements.begin(), order.elements.end(), 0);
    if (nt == 0) {
        order.partition_starts = {0};
        return order;
    }

    // Morton keys of the centroids on a 2²¹ grid over the bounding box.
    const Vec3 lo = X.colwise().minCoeff();
    const Vec3 extent = (X.colwise().maxCoeff().transpose() - lo).cwiseMax(1e-300);
    std::vector<std::uint64_t> key(nt);
    for (int e = 0; e < nt; ++e) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 4; ++a) c += X.row(T(e, a)).transpose();
        const Vec3 unit = ((c / 4 - lo).cwiseQuotient(extent)).cwiseMax(0.0).cwiseMin(1.0);
        const auto cell = [&](int axis) { return static_cast<std::uint64_t>(unit[axis] * 2097151.0); };
        key[e] = spread_bits(cell(0)) | spread_bits(cell(1)) << 1 | spread_bits(cell(2)) << 2;
    }
    std::stable_sort(order.elements.begin(), order.elements.end(), [&](int a, int b) { return key[a] < key[b]; });

    const int size = std::max(1, partition_size);
    for (int start = 0; start < nt; start += size) order.partition_starts.push_back(start);
    order.partition_starts.push_back(nt);
    const int num_partitions = static_cast<int>(order.partition_starts.size()) - 1;

    // Greedy colouring of partitions: a partition takes the lowest colour that no partition
    // sharing one of its vertices has taken.
    std::vector<std::vector<int>> partitions_of_vertex(nv);
    for (int p = 0; p < num_partitions; ++p)
        for (int i = order.partition_starts[p]; i < order.partition_starts[p + 1]; ++i)
            for (int a = 0; a < 4; ++a) {
                auto& list = partitions_of_vertex[T(order.elements[i], a)];
                if (list.empty() || list.back() != p) list.push_back(p);
            }
    std::vector<int> color(num_partitions, -1);
    std::vector<char> taken;
    for (int p = 0; p < num_partitions; ++p) {
        taken.assign(taken.size(), 0);
        for (int i = order.partition_starts[p]; i < order.partition_starts[p + 1]; ++i)
            for (int a = 0; a < 4; ++a)
                for (int q : partitions_of_vertex[T(order.elements[i], a)])
                    if (color[q] >= 0) {
                        if (static_cast<std::size_t>(color[q]) >= taken.size()) taken.resize(color[q] + 1, 0);
                        taken[color[q]] = 1;
                    }
        int c = 0;
        while (c < static_cast<int>(taken.size()) && taken[c]) ++c;
        color[p] = c;
        if (static_cast<std::size_t>(c) >= order.colors.size()) order.colors.resize(c + 1);
        order.colors[c].push_back(p);
    }
    return order;
}

}  // namespace sinew::fem
