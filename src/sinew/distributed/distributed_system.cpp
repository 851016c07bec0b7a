#include <sinew/distributed/distributed_system.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/resources.hpp>
#include <sinew/distributed/distributed_damping.hpp>
#include <sinew/distributed/distributed_elastic.hpp>
#include <sinew/distributed/distributed_hessian.hpp>
#include <sinew/distributed/graph_partition.hpp>
#include <sinew/distributed/petsc_support.hpp>
#include <sinew/distributed/surface_share.hpp>
#include <sinew/energies/term_view.hpp>
#include <sinew/energies/vertex_term.hpp>

namespace sinew::distributed {

/// The ranks' parts of the stepped potential made whole: values summed in rank order,
/// gradients on the vertices' owners and sent to every rank (VertexSum), step bounds the
/// ranks' smallest. One exchange per evaluation of the potential, whatever its terms.
class DistributedSystem::RankParts final : public energies::PartSums {
public:
    RankParts(const Session& session, const VertexSum& vertex_sum) : m_session(session), m_vertex_sum(vertex_sum) {}

    void sum(std::span<double> values) const override
    {
        const std::size_t n = values.size();
        const std::vector<int> counts(static_cast<std::size_t>(m_session.size()), static_cast<int>(n));
        const std::vector<double> all = m_session.gather_all(values, counts);
        for (std::size_t i = 0; i < n; ++i) {
            double total = 0;
            for (std::size_t r = 0; r < static_cast<std::size_t>(m_session.size()); ++r) total += all[r * n + i];
            values[i] = total;
        }
    }
    void add(const VecX& part, VecX& total) const override { m_vertex_sum.add(part, total); }
    void add_to_own_vertices(const VecX& part, VecX& total) const override
    {
        m_vertex_sum.add_to_own_vertices(part, total);
    }
    double min(double value) const override { return m_session.min(value); }

private:
    const Session& m_session;
    const VertexSum& m_vertex_sum;
};

DistributedSettings prepare_scene(scene::Scene& scene, int num_ranks)
{
    DistributedSettings settings;
    const std::string where = fmt::format("the distributed path ({} rank{}, docs/distributed.md) ", num_ranks,
                                          num_ranks == 1 ? "" : "s");
    // The implicit schemes are all a minimization per step (docs/solver.md), whose Newton
    // systems PETSc solves. The explicit ones need only the potential's gradient, which the
    // distributed elastic term sums over the ranks, and the mass: each rank computes the same
    // acceleration (a consistent mass's M_ff solved by KSP, DistributedSystem).
    if (scene.partitioner == "metis" && !has_metis())
        throw SceneError("/solver/partitioner", where + "was built without METIS (Debian: libmetis-dev, then "
                                                        "rebuild): use rcb or petsc");
    const std::string& integrator = scene.time.integrator;
    const bool is_explicit = integrator == "forward_euler" || integrator == "symplectic_euler";
    if (!is_explicit && integrator != "backward_euler" && integrator != "bdf2" && integrator != "newmark" &&
        integrator != "implicit_midpoint" && integrator != "quasi_static")
        throw SceneError("/time/integrator", where + "has no integrator named " + integrator);
    // Contact, friction, springs and Rayleigh damping need nothing here: terms
    // (DistributedSystem) whose Hessian blocks the vertices' owners add, and damping's
    // stiffness part spread like the elastic energy.
    // No rank needs the whole body's Hessian pattern: each assembles its share.
    scene.whole_body_hessian = false;

    // time.max_wall_seconds needs nothing either: the ranks agree after each step whether any
    // is past it (RunOptions::any_process).
    if (scene.threads == 0) scene.threads = 1;
    if (is_explicit) {  // no Newton system: the solver settings below do not apply
        settings.newton_solves = false;
        return settings;
    }

    settings.remove_free_translations = integrator == "quasi_static";
    optimization::OptimizerSettings& o = scene.integrator_options.optimizer;
    if (o.method != optimization::DescentMethod::NEWTON)
        throw SceneError("/solver/method", where + "runs Newton's method only");
    // There is no factorization to reuse: KSP keeps the preconditioner instead, while CG still
    // converges quickly with it, and the minimizer solves every Newton system afresh.
    settings.reuse_preconditioner = o.reuse_factorization;
    o.reuse_factorization = false;
    // Whatever the scene names for serial runs, the ranks solve together through PETSc.
    o.linear_solver = "petsc";
    // CG needs a positive (semi-)definite matrix: project every element Hessian, as the serial
    // run with project_on_demand = false does.
    scene.project_on_demand = false;
    if (scene.projection == materials::PsdProjection::NONE)
        throw SceneError("/solver/psd_projection", where + "solves with conjugate gradients, which need PSD "
                                                           "Hessians: use clamp or abs");
    return settings;
}

DistributedSystem::DistributedSystem(const Session& session, simulation::Model& model, const BodySplit& split,
                                     const DistributedSettings& settings)
    : m_session(session), m_split(split), m_system(model.system())
{
    // The model was built keeping the rank's elements alone (BodySplit::choose): it holds their
    // rest shapes and material rows, in the share's order, and no others.
    if (!split.is_made() || model.elastic_is_whole() || model.elastic_elements() != split.own_elements())
        fail("DistributedSystem: the model must be built with this split's across_ranks(), keeping the rank's "
             "elements");
    const mesh::TetMesh& mesh = model.mesh();
    const ElementPartition& partition = split.partition();
    const DofOwnership& ownership = split.ownership();
    for (const std::vector<int>& elements : partition.elements)
        m_elements_per_rank.push_back(static_cast<int>(elements.size()));
    // The rank's variables are the free DOFs it holds, its elements' vertices': the others are
    // fixed in its DOF map, so every free vector of a step (the minimizer's iterate, gradient,
    // direction, trial points; the Newton matrix's columns) has the length of what the rank
    // holds, not the whole body's. The step objectives assemble the rank's share of the
    // Hessian (its elements, the vertex blocks it owns) on this pattern; the distributed
    // matrix sums the shares.
    const fem::DofMap& whole_dofs = model.dofs();
    const std::vector<int>& held_vertices = ownership.vertices.at(static_cast<std::size_t>(session.rank()));
    {
        std::vector<bool> fixed(static_cast<std::size_t>(whole_dofs.num_full()), true);
        for (int v : held_vertices)
            for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * v + c)] = whole_dofs.is_fixed(3 * v + c);
        m_pattern = std::make_unique<fem::HessianPattern>(mesh.T, mesh.num_vertices(), fem::DofMap(fixed),
                                                          hessian_share(partition, ownership, session.rank()));
    }
    const fem::DofMap& rank_dofs = m_pattern->dofs();
    m_system.pattern = m_pattern.get();
    m_numbering = rank_numbering(ownership, rank_dofs, session.rank());
    // Targets at a step's end: the scene's prescribed positions, and nothing known where the
    // rank holds nothing (NaN, so that a reader of them shows in the two-rank tests).
    m_system.prescribe = [prescribe = model.system().prescribe, &whole_dofs, &rank_dofs](double t, VecX& q) {
        if (prescribe) prescribe(t, q);
        const double unknown = std::numeric_limits<double>::quiet_NaN();
        for (int i = 0; i < rank_dofs.num_full(); ++i)
            if (rank_dofs.is_fixed(i) && !whole_dofs.is_fixed(i)) q[i] = unknown;
    };
    if (settings.newton_solves) {
        m_hessian = std::make_unique<DistributedHessian>(session, *m_pattern, m_numbering, &model.rest_positions(),
                                                         settings.reuse_preconditioner);
        if (settings.remove_free_translations) m_hessian->remove_free_translations();
    }
    // Contact and friction are evaluated by each rank on the surface vertices it owns.
    std::vector<int> own_surface;
    if (contact::ContactPotential* contact = model.contact()) {
        for (int v : contact->surface_vertices())
            if (ownership.owner_of_vertex[static_cast<std::size_t>(v)] == session.rank()) own_surface.push_back(v);
        contact->keep_terms_of(own_surface);
        m_surface_vertices = static_cast<long>(contact->surface_vertices().size());
    }
    if (contact::FrictionPotential* friction = model.friction())
        friction->keep_pairs_of([&owner = ownership.owner_of_vertex, rank = session.rank()](int v) {
            return owner[static_cast<std::size_t>(v)] == rank;
        });
    // Every term gives the rank's part, and the potential sums the parts once per evaluation.
    for (int v = 0; v < mesh.num_vertices(); ++v)
        if (ownership.owner_of_vertex[static_cast<std::size_t>(v)] == session.rank()) m_own_vertices.push_back(v);
    for (const auto& term : model.potential().terms()) {
        if (term.get() == &model.elastic())
            m_elastic = &m_potential.add(std::make_unique<DistributedElastic>(model.elastic(), *m_pattern));
        else if (term.get() == model.contact() || term.get() == model.friction())
            m_surface_terms.push_back(&m_potential.add(std::make_unique<SurfaceShare>(
                session, *term, own_surface, term.get() == model.contact() ? model.contact() : nullptr)));
        else if (auto* vertex_term = dynamic_cast<energies::VertexTerm*>(term.get())) {
            // Springs, nodal forces, gravity: each rank counts the vertices it owns.
            vertex_term->count_only(m_own_vertices);
            m_potential.add(std::make_unique<energies::TermView>(*term));
        } else
            fail("DistributedSystem: the potential's term '{}' has no part a rank can evaluate", term->name());
    }
    m_part_sums = std::make_unique<RankParts>(session, split.vertex_sum());
    m_potential.sum_parts_with(m_part_sums.get());
    m_system.potential = &m_potential;
    // The step objectives' inertia: the rank's owned vertices' rows of M, summed with the
    // potential's parts.
    m_system.counted_vertices = &m_own_vertices;
    for (int v : m_own_vertices)
        for (int c = 0; c < 3; ++c)
            if (const int k = rank_dofs.free_index(3 * v + c); k >= 0) m_own_free_dofs.push_back(k);
    m_system.counted_free_dofs = &m_own_free_dofs;
    // The step objectives' gradients and directions reach the rank's element vertices alone
    // (add_to_own_vertices, DistributedHessian::solve), and so does every solve's result: the
    // rank holds those entries, current and the same as on every rank that holds them, and no
    // others; its free DOFs are those. The outputs that need the whole state gather it
    // (element_exchange()).
    m_held_free_dofs.resize(static_cast<std::size_t>(rank_dofs.num_free()));
    std::iota(m_held_free_dofs.begin(), m_held_free_dofs.end(), 0);
    m_system.held_free_dofs = &m_held_free_dofs;
    m_owned_vertices_per_rank.assign(static_cast<std::size_t>(session.size()), 0);
    for (int owner : ownership.owner_of_vertex) ++m_owned_vertices_per_rank[static_cast<std::size_t>(owner)];
    // A consistent mass's accelerations (the explicit schemes, Newmark's first): M_ff's shares
    // summed and solved by KSP like a Newton matrix, in a matrix of their own, instead of
    // every rank factorizing the whole M_ff.
    if (model.mass().lumping() == fem::MassLumping::CONSISTENT) {
        m_rest_positions = &model.rest_positions();
        m_system.make_mass_solver = [this] { return std::make_unique<PetscLinearSolver>(mass_matrix()); };
    }
    // Damping's value and gradient: αM counted on the owned vertices like the inertia, βK the
    // ranks' elements' (no rank assembles the whole body's K, which the model's own damping
    // would do every step).
    if (const time_integration::RayleighDamping* damping = model.damping()) {
        m_damping = std::make_unique<DistributedDamping>(session, damping->alpha(), damping->beta(), model.mass(),
                                                         *m_elastic, split.vertex_sum(), m_own_vertices,
                                                         ownership.vertices.at(static_cast<std::size_t>(session.rank())));
        m_system.damping = m_damping.get();
    }
    if (m_hessian != nullptr)
        optimization::register_linear_solver(
            "petsc", [hessian = m_hessian.get()] { return std::make_unique<PetscLinearSolver>(*hessian); });
    m_set_up_peak_bytes = peak_resident_bytes();
    m_set_up_end = std::chrono::steady_clock::now();
}

DistributedSystem::~DistributedSystem()
{
    if (m_hessian != nullptr) optimization::register_linear_solver("petsc", nullptr);
}

DistributedHessian& DistributedSystem::mass_matrix()
{
    if (m_rest_positions == nullptr) fail("DistributedSystem: the model's mass is lumped; it has no matrix to solve");
    if (m_mass == nullptr)
        m_mass = std::make_unique<DistributedHessian>(m_session, *m_pattern, m_numbering, m_rest_positions,
                                                      false, MatrixRole::MASS);
    return *m_mass;
}

simulation::ElementExchange DistributedSystem::element_exchange() const
{
    simulation::ElementExchange exchange;
    const Session& session = m_session;
    const ElementPartition& partition = m_split.partition();
    exchange.gather_elements = [&session, &partition, &per_rank = m_elements_per_rank](std::span<const double> local,
                                                                                      int components) {
        std::vector<int> counts;
        std::size_t total = 0;
        for (int elements : per_rank) {
            counts.push_back(components * elements);
            total += static_cast<std::size_t>(elements);
        }
        const std::vector<double> by_rank = session.gather_to_first(local, counts);
        if (session.rank() != 0) return std::vector<double>();
        // Rank by rank, each element's values to its place in the mesh's order.
        std::vector<double> whole(total * static_cast<std::size_t>(components));
        std::size_t at = 0;
        for (const std::vector<int>& elements : partition.elements)
            for (int e : elements)
                for (int c = 0; c < components; ++c)
                    whole[static_cast<std::size_t>(e) * static_cast<std::size_t>(components) +
                          static_cast<std::size_t>(c)] = by_rank[at++];
        return whole;
    };
    exchange.gather_vertices = [this](std::span<const double> values, int components) {
        const auto start = std::chrono::steady_clock::now();
        const std::vector<int>& owner = m_split.ownership().owner_of_vertex;
        const int rank = m_session.rank();
        // Each rank sends its own vertices' values, in increasing index; rank 0 puts every
        // rank's back in their places, in the same order.
        std::vector<double> own;
        own.reserve(static_cast<std::size_t>(components) * m_own_vertices.size());
        for (int v : m_own_vertices)
            for (int c = 0; c < components; ++c)
                own.push_back(values[static_cast<std::size_t>(components) * static_cast<std::size_t>(v) +
                                     static_cast<std::size_t>(c)]);
        std::vector<int> counts;
        for (int vertices : m_owned_vertices_per_rank) counts.push_back(components * vertices);
        const std::vector<double> by_rank = m_session.gather_to_first(own, counts);
        ++m_state_gathers;
        m_state_gather_doubles_sent += static_cast<double>(rank == 0 ? 0 : own.size());
        std::vector<double> whole;
        if (rank == 0) {
            std::vector<std::size_t> next(counts.size(), 0);
            for (std::size_t r = 1; r < counts.size(); ++r)
                next[r] = next[r - 1] + static_cast<std::size_t>(counts[r - 1]);
            whole.resize(owner.size() * static_cast<std::size_t>(components));
            for (std::size_t v = 0; v < owner.size(); ++v)
                for (int c = 0; c < components; ++c)
                    whole[v * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
                        by_rank[next[static_cast<std::size_t>(owner[v])]++];
        }
        m_state_gather_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return whole;
    };
    return exchange;
}

std::string DistributedSystem::rank_report() const
{
    const int rank = m_session.rank();
    const SolveStatistics s = m_hessian != nullptr ? m_hessian->statistics() : SolveStatistics{};
    const DofOwnership& ownership = m_split.ownership();
    const auto surface_seconds = [this](double (SurfaceShare::*seconds)() const) {
        double total = 0;
        for (const SurfaceShare* term : m_surface_terms) total += (term->*seconds)();
        return total;
    };
    const double values[] = {static_cast<double>(m_split.own_elements().size()),
                             static_cast<double>(ownership.ranges[static_cast<std::size_t>(rank + 1)] -
                                                 ownership.ranges[static_cast<std::size_t>(rank)]),
                             static_cast<double>(ownership.ghosts[static_cast<std::size_t>(rank)].size()),
                             m_elastic != nullptr ? m_elastic->element_seconds() : 0.0,
                             s.element_assembly_seconds,
                             s.setup_seconds,
                             s.solve_seconds,
                             static_cast<double>(s.solves),
                             static_cast<double>(s.ksp_iterations),
                             m_damping != nullptr ? m_damping->stiffness_seconds() : 0.0,
                             m_set_up_peak_bytes / 1e6,
                             peak_resident_bytes() / 1e6,
                             static_cast<double>(m_split.vertex_sum().calls()),
                             m_split.vertex_sum().seconds(),
                             m_split.vertex_sum().doubles_received() * sizeof(double) / 1e6,
                             s.scatter_seconds,
                             static_cast<double>(s.preconditioner_setups),
                             static_cast<double>(s.reuse_failures),
                             static_cast<double>(m_surface_terms.empty() ? 0 : m_surface_terms.front()->own_vertices()),
                             surface_seconds(&SurfaceShare::evaluation_seconds),
                             surface_seconds(&SurfaceShare::exchange_seconds),
                             static_cast<double>(m_state_gathers),
                             m_state_gather_seconds,
                             m_state_gather_doubles_sent * sizeof(double) / 1e6,
                             s.scatter_doubles_received * sizeof(double) / 1e6,
                             m_mass != nullptr ? static_cast<double>(m_mass->statistics().solves) : 0.0,
                             m_mass != nullptr ? static_cast<double>(m_mass->statistics().ksp_iterations) : 0.0,
                             m_mass != nullptr ? m_mass->statistics().solve_seconds : 0.0,
                             static_cast<double>(s.translations_removed),
                             detail::seconds_since(m_set_up_end),
                             static_cast<double>(m_system.dofs().num_free())};
    constexpr int fields = static_cast<int>(std::size(values));
    const std::vector<int> counts(static_cast<std::size_t>(m_session.size()), fields);
    const std::vector<double> all = m_session.gather_all(values, counts);
    std::string report;
    for (int r = 0; r < m_session.size(); ++r) {
        const double* v = all.data() + static_cast<std::ptrdiff_t>(r) * fields;
        report += fmt::format("rank {}: {:.0f} elements, {:.0f} owned DOFs, {:.0f} ghost DOFs (free vectors of {:.0f} "
                              "entries, of the body's {}); element loops {:.3f} s, matrix assembly {:.3f} s, "
                              "operator setup {:.3f} s, KSP {:.3f} s ({:.0f} solves, {:.1f} iterations each)",
                              r, v[0], v[1], v[2], v[30], m_numbering.size, v[3], v[4], v[5], v[6], v[7],
                              v[7] > 0 ? v[8] / v[7] : 0.0);
        if (m_hessian != nullptr && m_hessian->reuses_preconditioner())
            report += fmt::format("; preconditioner set up for {:.0f} of the solves ({:.0f} redone after a kept one "
                                  "served too slowly)",
                                  v[16], v[17]);
        if (v[28] > 0) report += fmt::format("; a free rigid translation taken out of {:.0f} solves", v[28]);
        if (m_damping != nullptr) report += fmt::format("; damping K {:.3f} s", v[9]);
        if (v[25] > 0)
            report += fmt::format("; consistent mass: {:.0f} acceleration solves {:.3f} s ({:.1f} iterations each)",
                                  v[25], v[27], v[26] / v[25]);
        if (!m_surface_terms.empty())
            report += fmt::format("; contact and friction on {:.0f} of the {} surface vertices {:.3f} s (exchanges "
                                  "{:.3f} s)",
                                  v[18], m_surface_vertices, v[19], v[20]);
        report += fmt::format("; vector exchanges: {:.0f} gradient sums {:.3f} s ({:.3f} MB received), "
                              "direction scatters {:.3f} s ({:.3f} MB received), {:.0f} state gathers for outputs "
                              "{:.3f} s ({:.3f} MB sent to rank 0)",
                              v[12], v[13], v[14], v[15], v[24], v[21], v[22], v[23]);
        // What the parts above leave of the time since set-up: the serial code's vector work on
        // the whole-length state (the line search's trial points, the step's temporaries), the
        // stopping tests' reductions and, on rank 0, the outputs. It does not fall with the
        // rank count while the vectors have the whole mesh's length (docs/distributed.md).
        const double parts = v[3] + v[4] + v[5] + v[6] + v[9] + v[13] + v[19] + v[20] + v[22] + v[27];
        report += fmt::format("; {:.3f} s since set-up, {:.3f} s of it outside the parts above", v[29],
                              std::max(0.0, v[29] - parts));
        report += fmt::format("; peak memory {:.1f} MB once set up, {:.1f} MB so far", v[10], v[11]);
        report += '\n';
    }
    return report;
}

}  // namespace sinew::distributed
