#pragma once
/// @file
/// Elimination of fixed degrees of freedom: the solver's unknowns are the free DOFs only, in
/// increasing order of their full index.

#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::fem {

/// Map between the 3#V full DOFs and the free (reduced) ones.
class DofMap {
public:
    DofMap() = default;
    /// @param fixed  3#V flags; fixed[i] means DOF i is prescribed (eliminated)
    explicit DofMap(const std::vector<bool>& fixed);

    int num_full() const { return static_cast<int>(m_full_to_free.size()); }
    int num_free() const { return static_cast<int>(m_free_to_full.size()); }
    /// Free index of full DOF i, or −1 when i is fixed.
    int free_index(int i) const { return m_full_to_free[i]; }
    bool is_fixed(int i) const { return m_full_to_free[i] < 0; }
    /// Full index of free DOF k.
    int full_index(int k) const { return m_free_to_full[k]; }
    /// Bit a of free_mask(v) is set when coordinate a of vertex v is free.
    unsigned free_mask(int vertex) const;

    /// The free entries of a full vector (size num_full() → num_free()).
    VecX restrict_to_free(const VecX& full) const;
    /// Writes `free` into the free entries of `full`, leaving fixed entries unchanged.
    void scatter_free(const VecX& free, VecX& full) const;

private:
    std::vector<int> m_full_to_free;
    std::vector<int> m_free_to_full;
};

}  // namespace sinew::fem
