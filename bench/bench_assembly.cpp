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
///   vertex_terms       what a step objective evaluates besides the elastic energy, once as
///                      a value and once as a gradient: the vertex terms (gravity, a nodal
///                      force, a spring) and the inertia ½ΔvᵀMΔv, M Δv, on every vertex; and
///                      `vertex_terms_owned64` on a 64th of them, what one of 64 distributed
///                      ranks counts (VertexTerm::count_only, Mass::part_kinetic_energy)
///   contact_step_queries  what a step's start asks of the contact term (the active pairs
///                      and the smallest gap, Model::contact_measures) against a ground
///                      plane and a sphere touching the bent body, on every surface vertex;
///                      and `contact_step_queries_owned64` on a 64th of the surface vertices,
///                      what one of 64 ranks queries
/// all at the bent state of bench_support.hpp, with 1 and all threads for the last two.

#include <fmt/format.h>

#include <algorithm>

#include <sinew/contact/contact_potential.hpp>
#include <sinew/energies/gravity.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/energies/nodal_forces.hpp>
#include <sinew/energies/spring_handles.hpp>

#include "bench_support.hpp"

namespace sinew::bench {
namespace {

using materials::PsdProjection;

enum class Pass {
    ENERGY,
    GRADIENT,
    GRAD_HESS_CLAMP,
    PSI_GRAD_HESS_CLAMP,
    OBJECTIVE,
    VERTEX_TERMS,
    VERTEX_TERMS_OWNED64,
    CONTACT_STEP_QUERIES,
    CONTACT_STEP_QUERIES_OWNED64
};

/// The 64th of the body's vertices that a rank of 64 owns: a range in the middle of the numbering.
std::vector<int> owned_by_one_of_64(const Problem& p)
{
    const int nv = static_cast<int>(p.model->rest_positions().size() / 3);
    std::vector<int> own;
    for (int v = nv / 2; v < nv / 2 + std::max(1, nv / 64); ++v) own.push_back(v);
    return own;
}

/// The vertex terms of the body: its gravity, a nodal force and a spring, on every vertex or on
/// `owned` alone (null: every vertex).
std::vector<std::unique_ptr<energies::VertexTerm>> vertex_terms(const Problem& p, const std::vector<int>* owned)
{
    const int nv = static_cast<int>(p.model->rest_positions().size() / 3);
    std::vector<std::unique_ptr<energies::VertexTerm>> terms;
    terms.push_back(std::make_unique<energies::Gravity>(p.model->mass().vertex_masses(), Vec3(0, -9.81, 0)));
    auto forces = std::make_unique<energies::NodalForces>(nv);
    forces->add_force(nv / 2, Vec3(1, 0, 0));
    terms.push_back(std::move(forces));
    auto springs = std::make_unique<energies::SpringHandles>(nv);
    springs->attach(nv / 2, Vec3::Zero(), 1e3);
    terms.push_back(std::move(springs));
    if (owned != nullptr)
        for (auto& term : terms) term->count_only(*owned);
    return terms;
}

/// A contact term on the body's surface vertices (or a 64th of them), with a ground plane
/// just under the bent body's lowest point and a sphere resting on its top: a few pairs active.
std::unique_ptr<contact::ContactPotential> contact_term(const Problem& p, bool one_of_64)
{
    const VecX& x = p.q_bent;
    const auto ys = Eigen::Map<const VecX, 0, Eigen::InnerStride<3>>(x.data() + 1, x.size() / 3);
    const double L = p.model->system().length_scale, dhat = 1e-3 * L;
    const VecXi boundary = mesh::boundary_vertices(p.model->mesh().T);
    std::vector<int> surface(boundary.data(), boundary.data() + boundary.size());
    auto contact = std::make_unique<contact::ContactPotential>(surface, dhat, 1.0);
    contact->add_obstacle(contact::make_half_space(Vec3(0, ys.minCoeff() - 0.5 * dhat, 0), Vec3(0, 1, 0)), 0.0);
    const Vec3 top = x.segment<3>(3 * static_cast<Eigen::Index>(std::max_element(ys.begin(), ys.end()) - ys.begin()));
    contact->add_obstacle(contact::make_sphere(top + Vec3(0, 0.1 * L + 0.5 * dhat, 0), 0.1 * L), 0.0);
    if (one_of_64) {
        // A 64th of the surface, as a rank of a balanced partition owns (a 64th of the
        // vertices numbered in a row would hold nearly none of a box's surface).
        const std::size_t n = surface.size(), first = n / 2, count = std::max<std::size_t>(1, n / 64);
        contact->keep_terms_of(std::vector<int>(surface.begin() + static_cast<std::ptrdiff_t>(first),
                                                surface.begin() + static_cast<std::ptrdiff_t>(first + count)));
    }
    return contact;
}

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
    const std::vector<int> owned64 = owned_by_one_of_64(p);
    const auto vertex = vertex_terms(p, pass == Pass::VERTEX_TERMS_OWNED64 ? &owned64 : nullptr);
    const bool queries = pass == Pass::CONTACT_STEP_QUERIES || pass == Pass::CONTACT_STEP_QUERIES_OWNED64;
    const auto contact = queries ? contact_term(p, pass == Pass::CONTACT_STEP_QUERIES_OWNED64) : nullptr;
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
            case Pass::VERTEX_TERMS: {
                const VecX dv = x - p.model->rest_positions();
                energy = 0.5 * dv.dot(p.model->mass().multiply(dv));
                for (const auto& term : vertex) energy += term->value(x);
                g = p.model->mass().multiply(x - p.model->rest_positions());
                for (const auto& term : vertex) term->add_gradient(x, 1.0, g);
                break;
            }
            case Pass::VERTEX_TERMS_OWNED64: {
                const fem::Mass& mass = p.model->mass();
                energy = mass.part_kinetic_energy(x, &p.model->rest_positions(), owned64, pattern);
                for (const auto& term : vertex) energy += term->value(x);
                g.setZero();
                mass.add_part_momentum(x, &p.model->rest_positions(), 1.0, owned64, pattern, g);
                for (const auto& term : vertex) term->add_gradient(x, 1.0, g);
                break;
            }
            case Pass::CONTACT_STEP_QUERIES:
            case Pass::CONTACT_STEP_QUERIES_OWNED64:
                energy = contact->min_distance(x) + static_cast<double>(contact->active_pairs(x).size());
                break;
        }
        benchmark::DoNotOptimize(energy);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * p.num_tets());
    state.counters["tets"] = p.num_tets();
    state.counters["nonzeros"] = static_cast<double>(H.nonZeros());
    if (contact) {
        state.counters["surface_vertices"] = static_cast<double>(contact->term_vertices().size());
        state.counters["pairs"] = static_cast<double>(contact->active_pairs(x).size());
    }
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
        {Pass::VERTEX_TERMS, "vertex_terms"},
        {Pass::VERTEX_TERMS_OWNED64, "vertex_terms_owned64"},
        {Pass::CONTACT_STEP_QUERIES, "contact_step_queries"},
        {Pass::CONTACT_STEP_QUERIES_OWNED64, "contact_step_queries_owned64"},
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
