#include <sinew/fem/hessian_pattern.hpp>

#include <algorithm>
#include <array>
#include <cassert>

#include <sinew/common/error.hpp>

namespace sinew::fem {
namespace {

constexpr std::array<std::array<int, 2>, 10> LOCAL_PAIRS = {
    {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}, {2, 2}, {2, 3}, {3, 3}}};

}  // namespace

HessianPattern::HessianPattern(const Tets& T, int num_vertices, const DofMap& dofs)
    : m_T(T), m_dofs(dofs)
{
    build(num_vertices, nullptr);
}

HessianPattern::HessianPattern(const Tets& T, int num_vertices, const DofMap& dofs, HessianShare share)
    : m_dofs(dofs), m_is_share(true), m_share_elements(std::move(share.elements)),
      m_vertex_blocks(std::move(share.vertex_blocks))
{
    if (m_vertex_blocks.size() != static_cast<std::size_t>(num_vertices))
        fail("HessianPattern: a share names vertex blocks for {} vertices, the mesh has {}", m_vertex_blocks.size(),
             num_vertices);
    m_T.resize(static_cast<Eigen::Index>(m_share_elements.size()), 4);
    for (std::size_t k = 0; k < m_share_elements.size(); ++k) {
        const int e = m_share_elements[k];
        if (e < 0 || e >= T.rows()) fail("HessianPattern: a share names element {} of a mesh of {}", e, T.rows());
        m_T.row(static_cast<Eigen::Index>(k)) = T.row(e);
    }
    build(num_vertices, &m_vertex_blocks);
}

void HessianPattern::build(int num_vertices, const std::vector<char>* extra_blocks)
{
    const Tets& T = m_T;
    const DofMap& dofs = m_dofs;
    // Vertices a ≤ b adjacent to b (b itself included), per vertex b, sorted. The whole mesh's
    // pattern has every vertex's diagonal block; a share's those of its elements' vertices and
    // of the vertices it adds blocks for.
    std::vector<std::vector<int>> lower_neighbors(num_vertices);
    if (extra_blocks == nullptr) {
        for (int v = 0; v < num_vertices; ++v) lower_neighbors[v].push_back(v);
    } else {
        for (int v = 0; v < num_vertices; ++v)
            if ((*extra_blocks)[static_cast<std::size_t>(v)]) lower_neighbors[v].push_back(v);
        for (Eigen::Index e = 0; e < T.rows(); ++e)
            for (int a = 0; a < 4; ++a) lower_neighbors[T(e, a)].push_back(T(e, a));
    }
    for (Eigen::Index e = 0; e < T.rows(); ++e)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
                if (T(e, a) < T(e, b)) lower_neighbors[T(e, b)].push_back(T(e, a));
    for (auto& list : lower_neighbors) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
    }

    m_column_starts.assign(1, 0);
    for (int b = 0; b < num_vertices; ++b) {
        for (int k = 0; k < 3; ++k) {
            const int column = dofs.free_index(3 * b + k);
            if (column < 0) continue;
            for (int a : lower_neighbors[b]) {
                const int last = (a == b) ? k : 2;
                for (int c = 0; c <= last; ++c) {
                    const int row = dofs.free_index(3 * a + c);
                    if (row >= 0) m_rows.push_back(row);
                }
            }
            m_column_starts.push_back(static_cast<int>(m_rows.size()));
        }
    }

    // Offset of the first free row of the row vertex, per element, pair and column coordinate.
    m_offsets.assign(static_cast<std::size_t>(T.rows()) * NUM_PAIRS * 3, -1);
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        for (int p = 0; p < NUM_PAIRS; ++p) {
            int row_vertex = T(e, LOCAL_PAIRS[p][0]);
            int column_vertex = T(e, LOCAL_PAIRS[p][1]);
            if (row_vertex > column_vertex) std::swap(row_vertex, column_vertex);
            int first_row = -1;
            for (int c = 0; c < 3 && first_row < 0; ++c) first_row = dofs.free_index(3 * row_vertex + c);
            if (first_row < 0) continue;
            for (int k = 0; k < 3; ++k) {
                const int column = dofs.free_index(3 * column_vertex + k);
                if (column < 0) continue;
                const auto begin = m_rows.begin() + m_column_starts[column];
                const auto end = m_rows.begin() + m_column_starts[column + 1];
                const auto found = std::lower_bound(begin, end, first_row);
                if (found == end || *found != first_row) continue;  // diagonal block, row > column
                m_offsets[(static_cast<std::size_t>(e) * NUM_PAIRS + p) * 3 + k] =
                    static_cast<int>(found - m_rows.begin());
            }
        }
    }
}

Eigen::SparseMatrix<double> HessianPattern::make_matrix() const
{
    const int n = m_dofs.num_free();
    Eigen::SparseMatrix<double> A(n, n);
    A.resizeNonZeros(static_cast<Eigen::Index>(m_rows.size()));
    std::copy(m_column_starts.begin(), m_column_starts.end(), A.outerIndexPtr());
    std::copy(m_rows.begin(), m_rows.end(), A.innerIndexPtr());
    std::fill(A.valuePtr(), A.valuePtr() + m_rows.size(), 0.0);
    return A;
}

void HessianPattern::add_element(int e, const Mat12& K, std::span<double> values) const
{
    const int* offsets = &m_offsets[static_cast<std::size_t>(e) * NUM_PAIRS * 3];
    for (int p = 0; p < NUM_PAIRS; ++p) {
        int a = LOCAL_PAIRS[p][0];
        int b = LOCAL_PAIRS[p][1];
        if (m_T(e, a) > m_T(e, b)) std::swap(a, b);
        const unsigned row_mask = m_dofs.free_mask(m_T(e, a));
        for (int k = 0; k < 3; ++k) {
            int position = offsets[3 * p + k];
            if (position < 0) continue;
            const int last = (a == b) ? k : 2;
            for (int c = 0; c <= last; ++c)
                if (row_mask & (1u << c)) values[position++] += K(3 * a + c, 3 * b + k);
        }
    }
}

void HessianPattern::add_vertex_block(int v, const Mat3& K, std::span<double> values) const
{
    if (!m_vertex_blocks.empty() && !m_vertex_blocks[static_cast<std::size_t>(v)]) return;
    // The diagonal block of v closes each of v's columns: its rows are the column's last ones.
    const unsigned mask = m_dofs.free_mask(v);
    for (int k = 0; k < 3; ++k) {
        const int column = m_dofs.free_index(3 * v + k);
        if (column < 0) continue;
        int rows_in_block = 0;
        for (int c = 0; c <= k; ++c) rows_in_block += (mask >> c) & 1u;
        int position = m_column_starts[column + 1] - rows_in_block;
        for (int c = 0; c <= k; ++c)
            if (mask & (1u << c)) values[position++] += K(c, k);
    }
}

}  // namespace sinew::fem
