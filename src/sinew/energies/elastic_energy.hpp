#pragma once
/// @file
/// Elastic energy V_el(x) = Σ_e W_e ψ_e(F_e(x)) of a tet mesh made of one or more materials,
/// each element with its own parameter row.

#include <memory>
#include <vector>

#include <sinew/energies/potential_term.hpp>
#include <sinew/fem/element_kinematics.hpp>

namespace sinew::energies {

/// Per-element parameter rows of one material block: elements × num_parameters, row-major.
using ParameterRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One material model over a set of elements.
struct MaterialBlock {
    std::shared_ptr<const materials::Material> material;
    std::vector<int> elements;  ///< tet indices of this block
    ParameterRows parameters;   ///< row i belongs to elements[i]
};

/// Elastic energy of a heterogeneous body.
///
/// Elements are visited in the order of fem::assembly_order (a Morton curve, cut into coloured
/// partitions), in chunks of consecutive elements of one material: the material is called once
/// per chunk (no virtual call per element), the partitions of a colour run in parallel and
/// scatter without collisions, and every sum has a fixed order, so results are bit-identical
/// for any number of threads.
class ElasticEnergy final : public PotentialTerm {
public:
    /// @param X  #V×3 rest positions (for the visiting order);  @param T  #T×4 tets
    /// @param rest  rest shapes of the tets (fem::rest_shape)
    /// @param blocks  material blocks; every tet must belong to exactly one
    /// Throws Error if a tet is in no block or in two, or a parameter row is inadmissible.
    ElasticEnergy(const Points& X, const Tets& T, fem::RestShape rest, std::vector<MaterialBlock> blocks);

    std::string_view name() const override { return "elastic"; }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const override;

    /// #T energy densities ψ_e(F_e(x)).
    VecX energy_densities(const VecX& x) const;
    /// #T first Piola–Kirchhoff stresses P_e(F_e(x)).
    std::vector<Mat3> stresses(const VecX& x) const;
    /// #T deformation gradients F_e(x).
    std::vector<Mat3> deformation_gradients(const VecX& x) const;
    /// The #T×4 tets, as given.
    const Tets& tets() const { return m_T; }
    /// Block index of each tet (#T), in the order blocks were given.
    const VecXi& block_of_element() const { return m_block_of_element; }
    const fem::RestShape& rest_shape() const { return m_rest; }
    int num_blocks() const { return static_cast<int>(m_blocks.size()); }
    const materials::Material& material(int block) const { return *m_blocks[block].material; }
    /// The material blocks as given (elements and parameter rows).
    const std::vector<MaterialBlock>& blocks() const { return m_blocks; }

private:
    struct Chunk {
        int block;  // material block
        int begin;  // range in m_order
        int end;
    };
    enum Outputs : unsigned { PSI = 1, STRESS = 2, HESSIAN = 4 };

    /// Evaluates the material on a chunk and calls sink(e, psi, P, H) per element, in order.
    template <typename Sink>
    void evaluate_chunk(const Chunk& chunk, const VecX& x, unsigned outputs,
                        PsdProjection projection, const Sink& sink) const;
    /// Runs the partitions colour by colour, those of a colour in parallel, the chunks of a
    /// partition in order.
    template <typename Body>
    void for_each_chunk_by_color(const Body& body) const;

    Tets m_T;
    fem::RestShape m_rest;
    std::vector<MaterialBlock> m_blocks;
    VecXi m_block_of_element;
    std::vector<int> m_row_of_element;          // row of each tet in its block's parameters
    std::vector<int> m_order;                   // visiting order (fem::assembly_order)
    std::vector<Chunk> m_chunks;                // in visiting order
    std::vector<int> m_partition_chunk_starts;  // chunk range of each partition
    std::vector<std::vector<int>> m_colors;     // partitions of each colour
};

}  // namespace sinew::energies
