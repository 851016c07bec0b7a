#include <sinew/fem/dof_map.hpp>

namespace sinew::fem {

DofMap::DofMap(const std::vector<bool>& fixed) : m_full_to_free(fixed.size(), -1)
{
    for (std::size_t i = 0; i < fixed.size(); ++i) {
        if (fixed[i]) continue;
        m_full_to_free[i] = static_cast<int>(m_free_to_full.size());
        m_free_to_full.push_back(static_cast<int>(i));
    }
}

unsigned DofMap::free_mask(int vertex) const
{
    unsigned mask = 0;
    for (int a = 0; a < 3; ++a)
        if (m_full_to_free[3 * vertex + a] >= 0) mask |= 1u << a;
    return mask;
}

VecX DofMap::restrict_to_free(const VecX& full) const
{
    VecX free(num_free());
    for (int k = 0; k < num_free(); ++k) free[k] = full[m_free_to_full[k]];
    return free;
}

void DofMap::scatter_free(const VecX& free, VecX& full) const
{
    for (int k = 0; k < num_free(); ++k) full[m_free_to_full[k]] = free[k];
}

}  // namespace sinew::fem
