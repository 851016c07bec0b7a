#include <sinew/fem/mass_matrix.hpp>

#include <array>
#include <vector>

#include <sinew/common/error.hpp>
#include <sinew/common/parallel.hpp>
#include <sinew/fem/hessian_pattern.hpp>

namespace sinew::fem {

VecX lumped_vertex_masses(const Tets& T, int num_vertices, const VecX& volume, const VecX& density)
{
    VecX mass = VecX::Zero(num_vertices);
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        const double share = density[e] * volume[e] / 4;
        for (int a = 0; a < 4; ++a) mass[T(e, a)] += share;
    }
    return mass;
}

Eigen::SparseMatrix<double> consistent_mass_matrix(const Tets& T, int num_vertices,
                                                   const VecX& volume, const VecX& density)
{
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<std::size_t>(T.rows()) * 16);
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        const double m = density[e] * volume[e] / 20;
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) triplets.emplace_back(T(e, a), T(e, b), a == b ? 2 * m : m);
    }
    Eigen::SparseMatrix<double> M(num_vertices, num_vertices);
    M.setFromTriplets(triplets.begin(), triplets.end());
    return M;
}

Mat12 consistent_element_mass(double density, double volume)
{
    const double m = density * volume / 20;
    Mat12 M = Mat12::Zero();
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) M.block<3, 3>(3 * a, 3 * b) = Mat3::Identity() * (a == b ? 2 * m : m);
    return M;
}

Mass::Mass(const Tets& T, int num_vertices, const VecX& volume, const VecX& density,
           MassLumping lumping, bool whole_matrix)
    : m_lumping(lumping),
      m_vertex_masses(lumped_vertex_masses(T, num_vertices, volume, density)),
      m_total(m_vertex_masses.sum())
{
    if (lumping == MassLumping::CONSISTENT) {
        m_has_whole_matrix = whole_matrix;
        if (whole_matrix) m_consistent = consistent_mass_matrix(T, num_vertices, volume, density);
        m_element_mass = density.cwiseProduct(volume);
    }
}

void Mass::require_whole_matrix(const char* operation) const
{
    if (!m_has_whole_matrix)
        fail("Mass::{}: this consistent mass keeps its element masses alone (a process's parts), not the whole "
             "matrix",
             operation);
}

const Eigen::SparseMatrix<double>& Mass::consistent_matrix() const
{
    require_whole_matrix("consistent_matrix");
    return m_consistent;
}

VecX Mass::multiply(const VecX& v) const
{
    if (m_lumping == MassLumping::LUMPED)
        return (as_points(v).array().colwise() * m_vertex_masses.array()).reshaped<Eigen::RowMajor>();
    require_whole_matrix("multiply");
    // M = M_scalar ⊗ I₃ applied to the #V×3 view: each coordinate column separately.
    Points Mv = m_consistent * as_points(v);
    return flatten(Mv);
}

double Mass::kinetic_energy(const VecX& v) const { return 0.5 * v.dot(multiply(v)); }

namespace {

/// w at vertex j: v − u there (u null: v).
Vec3 relative(const VecX& v, const VecX* u, Eigen::Index j)
{
    return u == nullptr ? Vec3(v.segment<3>(3 * j)) : Vec3(v.segment<3>(3 * j) - u->segment<3>(3 * j));
}

/// (M_e w) at the element's four vertices, M_e = ρW/20·(1 + δ_ab) ⊗ I₃: ρW/20·(Σ_b w_b + w_a).
std::array<Vec3, 4> element_momentum(double element_mass, const std::array<Vec3, 4>& w)
{
    const Vec3 sum = w[0] + w[1] + w[2] + w[3];
    std::array<Vec3, 4> momentum;
    for (std::size_t a = 0; a < 4; ++a) momentum[a] = element_mass / 20 * (sum + w[a]);
    return momentum;
}

}  // namespace

double Mass::part_kinetic_energy(const VecX& v, const VecX* u, std::span<const int> vertices,
                                 const HessianPattern& share) const
{
    if (m_lumping == MassLumping::LUMPED)
        return 0.5 * deterministic_sum(vertices.size(), [&](std::size_t k) {
                   const Vec3 w = relative(v, u, vertices[k]);
                   return m_vertex_masses[vertices[k]] * w.squaredNorm();
               });
    const Tets& T = share.tets();
    return 0.5 * deterministic_sum(static_cast<std::size_t>(T.rows()), [&](std::size_t e) {
               std::array<Vec3, 4> w;
               for (int a = 0; a < 4; ++a)
                   w[static_cast<std::size_t>(a)] = relative(v, u, T(static_cast<Eigen::Index>(e), a));
               const double element_mass = m_element_mass[share.mesh_element(static_cast<int>(e))];
               const std::array<Vec3, 4> momentum = element_momentum(element_mass, w);
               double energy = 0;
               for (std::size_t a = 0; a < 4; ++a) energy += w[a].dot(momentum[a]);
               return energy;
           });
}

void Mass::add_part_momentum(const VecX& v, const VecX* u, double scale, std::span<const int> vertices,
                             const HessianPattern& share, VecX& out) const
{
    if (m_lumping == MassLumping::LUMPED) {
        for (int i : vertices) out.segment<3>(3 * i) += (scale * m_vertex_masses[i]) * relative(v, u, i);
        return;
    }
    const Tets& T = share.tets();
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        std::array<Vec3, 4> w;
        for (int a = 0; a < 4; ++a) w[static_cast<std::size_t>(a)] = relative(v, u, T(e, a));
        const std::array<Vec3, 4> momentum =
            element_momentum(m_element_mass[share.mesh_element(static_cast<int>(e))], w);
        for (int a = 0; a < 4; ++a) out.segment<3>(3 * T(e, a)) += scale * momentum[static_cast<std::size_t>(a)];
    }
}

void Mass::add_to_hessian(const HessianPattern& pattern, double scale, std::span<double> values) const
{
    if (m_lumping == MassLumping::LUMPED) {
        for (Eigen::Index i = 0; i < m_vertex_masses.size(); ++i)
            pattern.add_vertex_block(static_cast<int>(i), scale * m_vertex_masses[i] * Mat3::Identity(),
                                     values);
        return;
    }
    const Tets& T = pattern.tets();
    if (pattern.is_whole() && T.rows() != m_element_mass.size())
        fail("Mass::add_to_hessian: the pattern has {} elements, the mass {}", T.rows(), m_element_mass.size());
    for (Eigen::Index e = 0; e < T.rows(); ++e)
        pattern.add_element(static_cast<int>(e),
                            consistent_element_mass(scale * m_element_mass[pattern.mesh_element(static_cast<int>(e))], 1.0),
                            values);
}

Eigen::SparseMatrix<double> Mass::free_matrix(const DofMap& dofs) const
{
    const int n = dofs.num_free();
    std::vector<Eigen::Triplet<double>> entries;
    if (m_lumping == MassLumping::LUMPED) {
        entries.reserve(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k) entries.emplace_back(k, k, m_vertex_masses[dofs.full_index(k) / 3]);
    } else {
        require_whole_matrix("free_matrix");
        entries.reserve(static_cast<std::size_t>(m_consistent.nonZeros()) * 3 / 2 + 3);
        for (Eigen::Index b = 0; b < m_consistent.outerSize(); ++b)
            for (Eigen::SparseMatrix<double>::InnerIterator it(m_consistent, b); it; ++it) {
                const Eigen::Index a = it.row();
                if (a > b) continue;  // the upper triangle: vertex a ≤ b, so each row DOF ≤ its column DOF
                for (int c = 0; c < 3; ++c) {
                    const int row = dofs.free_index(static_cast<int>(3 * a + c));
                    const int column = dofs.free_index(static_cast<int>(3 * b + c));
                    if (row >= 0 && column >= 0) entries.emplace_back(row, column, it.value());
                }
            }
    }
    Eigen::SparseMatrix<double> M(n, n);
    M.setFromTriplets(entries.begin(), entries.end());
    return M;
}

}  // namespace sinew::fem
