#include <sinew/energies/vertex_term.hpp>

#include <algorithm>

#include <sinew/common/error.hpp>

namespace sinew::energies {

void VertexTerm::count_only(std::vector<int> vertices)
{
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const int v = vertices[i];
        if (v < 0 || v >= m_num_vertices)
            fail("{}: vertex {} to count is out of range (the mesh has {} vertices)", name(), v, m_num_vertices);
        if (i > 0 && v <= vertices[i - 1])
            fail("{}: the vertices to count must ascend without repeats ({} follows {})", name(), v, vertices[i - 1]);
    }
    m_counted = std::move(vertices);
}

bool VertexTerm::counts(int v) const
{
    return !m_counted || std::binary_search(m_counted->begin(), m_counted->end(), v);
}

}  // namespace sinew::energies
