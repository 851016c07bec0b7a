#pragma once
/// @file
/// A term that is a sum over the mesh's vertices, each vertex's part a function of that
/// vertex's position alone: gravity, nodal forces, springs. A process that holds part of a body
/// spread over processes counts the vertices it owns (count_only), so the processes' parts sum
/// to the whole term (energies::PartSums), no vertex counted twice and none evaluated by a
/// process that does not own it.

#include <optional>
#include <vector>

#include <sinew/energies/potential_term.hpp>

namespace sinew::energies {

class VertexTerm : public PotentialTerm {
public:
    /// From now on the term's value, gradient and Hessian are those of `vertices` alone: each
    /// below #V, ascending, none twice (Error otherwise). Its other vertices' entries are left
    /// as they are.
    void count_only(std::vector<int> vertices);
    /// The vertices count_only() kept; null while all of them count.
    const std::vector<int>* counted_vertices() const { return m_counted ? &*m_counted : nullptr; }

protected:
    /// @param num_vertices  #V of the mesh the term is on
    explicit VertexTerm(int num_vertices) : m_num_vertices(num_vertices) {}
    /// Whether vertex v's part is counted (a binary search once count_only() has chosen).
    bool counts(int v) const;
    int num_vertices() const { return m_num_vertices; }

private:
    int m_num_vertices;
    std::optional<std::vector<int>> m_counted;
};

}  // namespace sinew::energies
