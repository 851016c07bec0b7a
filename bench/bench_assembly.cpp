/// @file
/// Global assembly over whole meshes (tets/s), through the library's own element loops
/// (Morton-ordered coloured partitions, batched materials, scatter into the fixed pattern):
///   energy             ElasticEnergy::value
///   gradient           ElasticEnergy::add_gradient
///   grad_hess_clamp    ElasticEnergy::add_gradient_hessian, PSD-clamped, into the matrix
///   psi_grad_hess_clamp  energy + the above: the issue's "energy + gradient + projected
///                      Hessian scattered into the global matrix" (two passes: the library has
///                      no fused one)
///   objective          IncrementalPotential::gradient_hessian: what a Newton iteration
///                      assembles (mass, gravity, elastic with the exact Hessian)
/// all at the bent state of bench_support.hpp, with 1 and all threads for the last two.

#include <fmt/format.h>

#include <algorithm>

#include "bench_support.hpp"

namespace sinew::bench {
namespace {

using materials::PsdProjection;

enum class Pass { ENERGY, GRADIENT, GRAD_HESS_CLAMP, PSI_GRAD_HESS_CLAMP, OBJECTIVE };

void assembly(benchmark::State& state, const MeshCase& mesh_case, Pass pass, int threads)
{
    const Problem& p = problem(mesh_case);
    const ThreadScope scope(threads);
    const energies::ElasticEnergy& elastic = p.model->elastic();
    const fem::HessianPattern& pattern = *p.model->system().pattern;
    const VecX& x = p.q_bent;
    Eigen::SparseMatrix<double> H = pattern.make_matrix();
    std::span<double> values(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()));
    VecX g = VecX::Zero(x.size());
    const std::unique_ptr<time_integration::IncrementalPotential> objective = p.objective();
    const VecX v = VecX::Zero(p.num_free());
    VecX g_free;
    double energy = 0;
    for (auto _ : state) {
        switch (pass) {
            case Pass::ENERGY:
                energy = elastic.value(x);
                break;
            case Pass::GRADIENT:
                g.setZero();
                elastic.add_gradient(x, 1.0, g);
                break;
            case Pass::PSI_GRAD_HESS_CLAMP:
                energy = elastic.value(x);
                [[fallthrough]];
            case Pass::GRAD_HESS_CLAMP:
                g.setZero();
                std::fill(values.begin(), values.end(), 0.0);
                elastic.add_gradient_hessian(x, 1.0, g, pattern, values, PsdProjection::CLAMP);
                break;
            case Pass::OBJECTIVE:
                objective->gradient_hessian(v, g_free, H);
                break;
        }
        benchmark::DoNotOptimize(energy);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * p.num_tets());
    state.counters["tets"] = p.num_tets();
    state.counters["nonzeros"] = static_cast<double>(H.nonZeros());
}

}  // namespace

void register_assembly_benchmarks()
{
    const std::vector<std::pair<Pass, const char*>> passes = {
        {Pass::ENERGY, "energy"},
        {Pass::GRADIENT, "gradient"},
        {Pass::GRAD_HESS_CLAMP, "grad_hess_clamp"},
        {Pass::PSI_GRAD_HESS_CLAMP, "psi_grad_hess_clamp"},
        {Pass::OBJECTIVE, "objective"},
    };
    for (const MeshCase& mesh_case : all_cases())
        for (const auto& [pass, label] : passes) {
            // Thread scaling where it is the question: the full assembly passes.
            const bool scaling = pass == Pass::PSI_GRAD_HESS_CLAMP || pass == Pass::OBJECTIVE;
            const std::vector<int> counts =
                scaling ? thread_counts() : std::vector<int>{options().max_threads};
            for (int threads : counts)
                add_benchmark(
                    with_threads(fmt::format("assembly/{}/{}", label, mesh_case.name), threads),
                    [mesh_case, pass = pass, threads](benchmark::State& state) {
                        assembly(state, mesh_case, pass, threads);
                    });
        }
}

}  // namespace sinew::bench
