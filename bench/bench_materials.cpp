/// @file
/// Per-material kernel throughput (tets/s, one thread): ψ; ψ + P; ψ + P + ∂²ψ/∂F² projected to
/// PSD (clamp: the models' analytic eigensystems where they have one, the numeric 9×9
/// eigen-clamp otherwise); and ψ + P + the exact ∂²ψ/∂F², which is what Newton assembles first
/// when projecting on demand (the default). Batches of 64, as the element loops call them.

#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>

#include <Eigen/LU>
#include <fmt/format.h>

#include <array>
#include <random>

#include "bench_support.hpp"

namespace sinew::bench {
namespace {

using materials::PsdProjection;

/// Elements per Material::evaluate call: ElasticEnergy's chunk size.
constexpr int BATCH = 64;
/// Distinct deformation gradients cycled through (their 288 KB stay in L2, like a partition).
constexpr int NUM_F = 4096;

/// Deformation gradients of moderate, random strain: I + U(−0.3, 0.3) per entry, redrawn
/// until det F > 0.2, so that models which forbid inversion stay finite and the projection
/// meets indefinite Hessians (compression, shear) as in a real deformed mesh.
std::vector<Mat3> random_deformation_gradients(int n)
{
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::vector<Mat3> F(n);
    for (Mat3& f : F) {
        do {
            for (int k = 0; k < 9; ++k) f.data()[k] = (k % 4 == 0 ? 1.0 : 0.0) + u(rng);
        } while (f.determinant() <= 0.2);
    }
    return F;
}

enum class Outputs { PSI, PSI_P, PSI_P_H_CLAMP, PSI_P_H_EXACT };

void material_kernel(benchmark::State& state, const std::string& name, Outputs outputs)
{
    const std::unique_ptr<materials::Material> material = materials::make_material(name);
    const materials::Lame lame = materials::lame_from_young_poisson(BodyParameters::youngs_modulus,
                                                                    BodyParameters::poisson_ratio);
    const std::vector<double> row = material->parameters_from_lame(lame.mu, lame.lambda);
    const std::vector<Mat3> F = random_deformation_gradients(NUM_F);
    std::vector<double> parameters;
    for (int i = 0; i < BATCH; ++i) parameters.insert(parameters.end(), row.begin(), row.end());

    std::array<double, BATCH> psi{};
    std::array<Mat3, BATCH> P;
    std::array<Mat9, BATCH> H;
    const bool want_P = outputs != Outputs::PSI;
    const bool want_H = outputs == Outputs::PSI_P_H_CLAMP || outputs == Outputs::PSI_P_H_EXACT;
    const PsdProjection projection =
        outputs == Outputs::PSI_P_H_CLAMP ? PsdProjection::CLAMP : PsdProjection::NONE;
    double checksum = 0;
    for (auto _ : state) {
        for (int start = 0; start < NUM_F; start += BATCH) {
            materials::MaterialBatch batch{
                std::span<const Mat3>(F.data() + start, BATCH),
                parameters.data(),
                std::span<double>(psi.data(), BATCH),
                want_P ? std::span<Mat3>(P.data(), BATCH) : std::span<Mat3>(),
                want_H ? std::span<Mat9>(H.data(), BATCH) : std::span<Mat9>(),
                projection};
            material->evaluate(batch);
            checksum += psi[0];
            if (want_H) checksum += H[BATCH - 1](4, 4);
            benchmark::ClobberMemory();
        }
    }
    benchmark::DoNotOptimize(checksum);
    state.SetItemsProcessed(state.iterations() * NUM_F);
    state.counters["analytic_projection"] = material->has_analytic_projection() ? 1 : 0;
}

}  // namespace

void register_material_benchmarks()
{
    const std::array<std::pair<Outputs, const char*>, 4> kinds = {{
        {Outputs::PSI, "psi"},
        {Outputs::PSI_P, "psi_P"},
        {Outputs::PSI_P_H_CLAMP, "psi_P_H_clamp"},
        {Outputs::PSI_P_H_EXACT, "psi_P_H_exact"},
    }};
    for (const std::string& name : materials::available_materials())
        for (const auto& [outputs, label] : kinds)
            add_benchmark(fmt::format("materials/{}/{}", label, name),
                          [name, outputs = outputs](benchmark::State& state) {
                              material_kernel(state, name, outputs);
                          })
                ->Unit(benchmark::kMicrosecond);
}

}  // namespace sinew::bench
