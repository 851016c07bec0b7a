#include <sinew/energies/elastic_energy.hpp>

#include <algorithm>
#include <array>
#include <numeric>

#include <sinew/common/error.hpp>
#include <sinew/common/parallel.hpp>
#include <sinew/fem/assembly_order.hpp>

namespace sinew::energies {
namespace {

// Elements per material call: large enough to amortize the call, small enough that the
// chunk's 9×9 Hessians (41 KB) stay in L1/L2.
constexpr int CHUNK_SIZE = 64;
// Parameters per element a chunk buffer holds (Ogden-type models with a few terms fit).
constexpr int MAX_PARAMETERS = 16;

}  // namespace

ElasticEnergy::ElasticEnergy(const Points& X, const Tets& T, fem::RestShape rest,
                             std::vector<MaterialBlock> blocks)
    : m_T(T), m_rest(std::move(rest)), m_blocks(std::move(blocks)),
      m_block_of_element(VecXi::Constant(T.rows(), -1)), m_row_of_element(T.rows(), -1)
{
    for (std::size_t b = 0; b < m_blocks.size(); ++b) {
        const MaterialBlock& block = m_blocks[b];
        if (!block.material) fail("material block {} has no material", b);
        if (block.parameters.rows() != static_cast<Eigen::Index>(block.elements.size()) ||
            block.parameters.cols() != static_cast<Eigen::Index>(block.material->num_parameters()))
            fail("material block {} ({}): parameter table is {}×{}, expected {}×{}", b,
                 block.material->name(), block.parameters.rows(), block.parameters.cols(),
                 block.elements.size(), block.material->num_parameters());
        for (std::size_t i = 0; i < block.elements.size(); ++i) {
            const int e = block.elements[i];
            if (e < 0 || e >= T.rows()) fail("material block {}: tet index {} out of range", b, e);
            if (m_block_of_element[e] >= 0)
                fail("tet {} is in material blocks {} and {}", e, m_block_of_element[e], b);
            m_block_of_element[e] = static_cast<int>(b);
            m_row_of_element[e] = static_cast<int>(i);
            const std::string problem = block.material->check_parameters(block.parameters.row(i).data());
            if (!problem.empty())
                fail("material block {} ({}), tet {}: {}", b, block.material->name(), e, problem);
        }
    }
    for (Eigen::Index e = 0; e < T.rows(); ++e)
        if (m_block_of_element[e] < 0) fail("tet {} has no material", e);
    for (const MaterialBlock& block : m_blocks)
        if (block.material->num_parameters() > static_cast<std::size_t>(MAX_PARAMETERS))
            fail("material {} has {} parameters; element loops hold at most {}", block.material->name(),
                 block.material->num_parameters(), MAX_PARAMETERS);

    const fem::AssemblyOrder order =
        fem::assembly_order(X, T, fem::default_partition_size(static_cast<int>(T.rows())));
    m_order = order.elements;
    m_colors = order.colors;
    // Chunks: runs of one material inside a partition, at most CHUNK_SIZE long.
    m_partition_chunk_starts.push_back(0);
    for (std::size_t p = 0; p + 1 < order.partition_starts.size(); ++p) {
        int begin = order.partition_starts[p];
        const int end = order.partition_starts[p + 1];
        while (begin < end) {
            const int block = m_block_of_element[m_order[begin]];
            int stop = begin;
            while (stop < end && stop - begin < CHUNK_SIZE && m_block_of_element[m_order[stop]] == block) ++stop;
            m_chunks.push_back({block, begin, stop});
            begin = stop;
        }
        m_partition_chunk_starts.push_back(static_cast<int>(m_chunks.size()));
    }
}

template <typename Sink>
void ElasticEnergy::evaluate_chunk(const Chunk& chunk, const VecX& x, unsigned outputs,
                                   PsdProjection projection, const Sink& sink) const
{
    const MaterialBlock& block = m_blocks[chunk.block];
    const int n = chunk.end - chunk.begin;
    const auto num_parameters = static_cast<int>(block.parameters.cols());
    std::array<Mat3, CHUNK_SIZE> F;
    std::array<double, CHUNK_SIZE * MAX_PARAMETERS> parameters;
    std::array<double, CHUNK_SIZE> psi;
    std::array<Mat3, CHUNK_SIZE> P;
    std::array<Mat9, CHUNK_SIZE> H;
    for (int i = 0; i < n; ++i) {
        const int e = m_order[chunk.begin + i];
        F[i] = fem::deformation_gradient(x, m_T.row(e).transpose(), m_rest.Dm_inv[e]);
        const double* row = block.parameters.row(m_row_of_element[e]).data();
        std::copy(row, row + num_parameters, parameters.data() + i * num_parameters);
    }
    materials::MaterialBatch batch{
        std::span<const Mat3>(F.data(), n),
        parameters.data(),
        (outputs & PSI) ? std::span<double>(psi.data(), n) : std::span<double>(),
        (outputs & STRESS) ? std::span<Mat3>(P.data(), n) : std::span<Mat3>(),
        (outputs & HESSIAN) ? std::span<Mat9>(H.data(), n) : std::span<Mat9>(),
        projection};
    block.material->evaluate(batch);
    for (int i = 0; i < n; ++i) sink(m_order[chunk.begin + i], psi[i], P[i], H[i]);
}

template <typename Body>
void ElasticEnergy::for_each_chunk_by_color(const Body& body) const
{
    for (const std::vector<int>& partitions : m_colors)
        parallel_for(partitions.size(), [&](std::size_t i) {
            const int p = partitions[i];
            for (int c = m_partition_chunk_starts[p]; c < m_partition_chunk_starts[p + 1]; ++c) body(m_chunks[c]);
        }, 1);
}

double ElasticEnergy::value(const VecX& x) const
{
    // Per-chunk partial sums, added in chunk order: deterministic for any thread count.
    std::vector<double> chunk_sums(m_chunks.size(), 0.0);
    parallel_for(m_chunks.size(), [&](std::size_t k) {
        double sum = 0;
        evaluate_chunk(m_chunks[k], x, PSI, PsdProjection::NONE,
                       [&](int e, double psi, const Mat3&, const Mat9&) { sum += m_rest.volume[e] * psi; });
        chunk_sums[k] = sum;
    }, 1);
    return std::accumulate(chunk_sums.begin(), chunk_sums.end(), 0.0);
}

void ElasticEnergy::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    for_each_chunk_by_color([&](const Chunk& chunk) {
        evaluate_chunk(chunk, x, STRESS, PsdProjection::NONE,
                       [&](int e, double, const Mat3& P, const Mat9&) {
                           const Vec12 g = fem::element_gradient(P, m_rest.Dm_inv[e], weight * m_rest.volume[e]);
                           for (int a = 0; a < 4; ++a) gradient.segment<3>(3 * m_T(e, a)) += g.segment<3>(3 * a);
                       });
    });
}

void ElasticEnergy::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                         const fem::HessianPattern& pattern,
                                         std::span<double> values, PsdProjection projection) const
{
    // A pattern of other elements (a distributed rank's share) would scatter into wrong entries.
    if (pattern.tets().rows() != m_T.rows())
        fail("ElasticEnergy: the Hessian pattern has {} elements, the energy {}", pattern.tets().rows(), m_T.rows());
    for_each_chunk_by_color([&](const Chunk& chunk) {
        evaluate_chunk(chunk, x, STRESS | HESSIAN, projection,
                       [&](int e, double, const Mat3& P, const Mat9& H) {
                           const double W = weight * m_rest.volume[e];
                           const Vec12 g = fem::element_gradient(P, m_rest.Dm_inv[e], W);
                           for (int a = 0; a < 4; ++a) gradient.segment<3>(3 * m_T(e, a)) += g.segment<3>(3 * a);
                           pattern.add_element(e, fem::element_hessian(H, m_rest.Dm_inv[e], W), values);
                       });
    });
}

VecX ElasticEnergy::energy_densities(const VecX& x) const
{
    VecX density(m_T.rows());
    parallel_for(m_chunks.size(), [&](std::size_t k) {
        evaluate_chunk(m_chunks[k], x, PSI, PsdProjection::NONE,
                       [&](int e, double psi, const Mat3&, const Mat9&) { density[e] = psi; });
    }, 1);
    return density;
}

std::vector<Mat3> ElasticEnergy::stresses(const VecX& x) const
{
    std::vector<Mat3> P_all(m_T.rows());
    parallel_for(m_chunks.size(), [&](std::size_t k) {
        evaluate_chunk(m_chunks[k], x, STRESS, PsdProjection::NONE,
                       [&](int e, double, const Mat3& P, const Mat9&) { P_all[e] = P; });
    }, 1);
    return P_all;
}

std::vector<Mat3> ElasticEnergy::deformation_gradients(const VecX& x) const
{
    std::vector<Mat3> F(m_T.rows());
    parallel_for(static_cast<std::size_t>(m_T.rows()), [&](std::size_t e) {
        F[e] = fem::deformation_gradient(x, m_T.row(e).transpose(), m_rest.Dm_inv[e]);
    });
    return F;
}

}  // namespace sinew::energies
