#include <sinew/simulation/simulation.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/read_surface.hpp>
#include <sinew/mesh/write_medit.hpp>
#include <sinew/mesh/write_msh.hpp>
#include <sinew/output/obj_writer.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/simulation/checkpoint.hpp>
#include <sinew/simulation/frame_fields.hpp>
#include <sinew/time_integration/damping.hpp>

namespace sinew::simulation {
namespace {

/// Points of a file placed like the scene's mesh: scaled, rotated about the origin, translated.
Points transformed(const scene::MeshSource& source, const Points& X)
{
    const Mat3 R = Eigen::AngleAxisd(source.rotation_degrees * std::numbers::pi / 180, source.rotation_axis)
                       .toRotationMatrix();
    return (source.scale * X * R.transpose()).rowwise() + source.translate.transpose();
}

std::vector<std::string> stats_columns(const Model& model)
{
    const energies::Potential& potential = model.potential();
    std::vector<std::string> columns = {"step", "time", "status", "solver_status", "iterations", "backtracks",
                                        "solve_fallbacks", "substeps", "factorizations", "cg_iterations", "residual",
                                        "initial_residual", "kinetic_energy"};
    for (const auto& term : potential.terms()) columns.push_back(std::string(term->name()) + "_energy");
    columns.insert(columns.end(),
                   {"assembly_seconds", "solve_seconds", "line_search_seconds", "step_seconds", "error_estimate"});
    // With obstacles: the gap at the end of the step, the smallest gap any Newton iterate of the
    // run has had (never ≤ 0), the pairs within d̂ and the barrier stiffness of the step.
    if (model.contact())
        columns.insert(columns.end(), {"contact_distance", "contact_distance_seen", "contact_pairs", "barrier_stiffness"});
    return columns;
}

/// A frame restricted to some of its elements: the points they use, in increasing index,
/// renumbered from 0, and the elements' tets in that numbering.
struct PieceMesh {
    std::vector<int> vertices;  ///< piece point → mesh vertex
    Tets T;
};

PieceMesh piece_mesh(const Tets& T, int num_vertices, const std::vector<int>& elements)
{
    std::vector<int> local(static_cast<std::size_t>(num_vertices), -1);
    for (int e : elements)
        for (int a = 0; a < 4; ++a) local[static_cast<std::size_t>(T(e, a))] = 0;
    PieceMesh piece;
    for (int v = 0; v < num_vertices; ++v)
        if (local[static_cast<std::size_t>(v)] == 0) {
            local[static_cast<std::size_t>(v)] = static_cast<int>(piece.vertices.size());
            piece.vertices.push_back(v);
        }
    piece.T.resize(static_cast<Eigen::Index>(elements.size()), 4);
    for (std::size_t i = 0; i < elements.size(); ++i)
        for (int a = 0; a < 4; ++a)
            piece.T(static_cast<Eigen::Index>(i), a) = local[static_cast<std::size_t>(T(elements[i], a))];
    return piece;
}

/// The entries `rows` of a field (components values per entry).
std::vector<double> rows_of(const std::vector<double>& values, int components, const std::vector<int>& rows)
{
    std::vector<double> out;
    out.reserve(rows.size() * static_cast<std::size_t>(components));
    for (int r : rows)
        for (int c = 0; c < components; ++c)
            out.push_back(values[static_cast<std::size_t>(r) * static_cast<std::size_t>(components) +
                                 static_cast<std::size_t>(c)]);
    return out;
}

// Integer element arrays travel with the doubles (exact below 2⁵³).
std::vector<double> as_doubles(const VecXi& values) { return std::vector<double>(values.begin(), values.end()); }

std::string piece_file(const std::string& stem, int piece) { return fmt::format("{}/piece_{:04d}.vtu", stem, piece); }

}  // namespace

Simulation::Simulation(const scene::Scene& scene, const AcrossProcesses& processes)
    : m_scene(scene),
      m_threads(std::make_unique<ThreadLimit>(static_cast<std::size_t>(scene.threads))),
      m_model(std::make_unique<Model>(scene, processes)),
      m_integrator(time_integration::make_integrator(scene.time.integrator, scene.integrator_options)),
      m_stats(stats_columns(*m_model))
{
    m_state.q = m_model->rest_positions();
    m_state.v = VecX::Zero(m_state.q.size());
    m_state.t = 0;
    m_model->prescribe(0.0, m_state.q);
    m_num_steps = static_cast<int>(std::llround(scene.time.duration / scene.time.dt));
    m_num_steps = std::max(m_num_steps, 1);
    if (scene.time.frame_dt > 0)
        m_steps_per_frame = std::max(1, static_cast<int>(std::llround(scene.time.frame_dt / scene.time.dt)));
    m_piece.elements.resize(static_cast<std::size_t>(m_model->mesh().num_tets()));
    for (std::size_t e = 0; e < m_piece.elements.size(); ++e) m_piece.elements[e] = static_cast<int>(e);
    if (scene.output.display) {
        mesh::SurfaceMesh surface = load_shared<mesh::SurfaceMesh>(
            processes.share_surface, [&] { return mesh::read_surface(*scene.output.display); });
        surface.V = transformed(scene.mesh, surface.V);  // into the frame of the simulation mesh
        m_display = std::make_unique<DisplayMesh>(std::move(surface), m_model->mesh().X, m_model->mesh().T);
        if (m_display->num_outside() > 0)
            warn("{}: {} of {} display vertices lie outside the simulation mesh; they follow the nearest tet",
                 scene.output.display->string(), m_display->num_outside(), m_display->num_vertices());
    }
}

time_integration::StepReport Simulation::advance(double h, int depth, const time_integration::State& before)
{
    using time_integration::StepStatus;
    m_model->begin_step(m_state, h);
    const time_integration::MechanicalSystem& system =
        m_system_override != nullptr ? *m_system_override : m_model->system();
    if (system.damping != nullptr) system.damping->begin_step(m_state.q);  // damping's K is K(qₙ)
    time_integration::StepReport report = m_integrator->step(system, m_state, h);
    const auto& settings = m_scene.time;
    const bool too_many_iterations =
        settings.split_above_iterations > 0 && report.solve.iterations > settings.split_above_iterations;
    const bool too_inaccurate = settings.error_tolerance > 0 && report.error_estimate > settings.error_tolerance;
    if ((report.ok() && !too_many_iterations && !too_inaccurate) || depth >= settings.max_splits) return report;

    // Redo as two half steps. The failed attempt's work is kept in the report's counts.
    const time_integration::StepReport failed = report;
    m_state = before;
    time_integration::StepReport first = advance(h / 2, depth + 1, before);
    if (first.status == StepStatus::DIVERGED) {
        m_state = before;
        return failed.status == StepStatus::DIVERGED ? failed : first;
    }
    const time_integration::State middle = m_state;
    time_integration::StepReport second = advance(h / 2, depth + 1, middle);
    report = second;
    report.substeps = first.substeps + second.substeps;
    report.wall_seconds = failed.wall_seconds + first.wall_seconds + second.wall_seconds;
    for (const time_integration::StepReport* part : std::array<const time_integration::StepReport*, 2>{&failed, &first}) {
        report.solve.iterations += part->solve.iterations;
        report.solve.backtracks += part->solve.backtracks;
        report.solve.factorizations += part->solve.factorizations;
        report.solve.cg_iterations += part->solve.cg_iterations;
        report.solve.solve_fallbacks += part->solve.solve_fallbacks;
        report.solve.assembly_seconds += part->solve.assembly_seconds;
        report.solve.solve_seconds += part->solve.solve_seconds;
        report.solve.line_search_seconds += part->solve.line_search_seconds;
    }
    report.solve.initial_measure = first.solve.initial_measure;
    report.error_estimate = std::max(first.error_estimate, second.error_estimate);
    // The step is as good as its worse half.
    if (first.status == StepStatus::NOT_CONVERGED && report.status == StepStatus::OK) {
        report.status = StepStatus::NOT_CONVERGED;
        report.message = first.message;
        report.failed_positions = first.failed_positions;
    }
    if (second.status == StepStatus::DIVERGED) m_state = before;
    return report;
}

time_integration::StepReport Simulation::step()
{
    using time_integration::StepStatus;
    const double t_end = m_state.t + m_scene.time.dt;
    // A failed step is undone whole: the state and the scheme's history (BDF2's previous
    // states, Newmark's acceleration) as they were, so the checkpoint of the last good state
    // resumes exactly. advance() restores the state but not the history of a half step.
    const time_integration::State before = m_state;
    const std::string history_before = m_integrator->save_history();
    time_integration::StepReport report = advance(m_scene.time.dt, 0, before);
    const bool refused =
        report.status == StepStatus::NOT_CONVERGED && m_scene.time.on_not_converged == "stop";
    if (refused || report.status == StepStatus::DIVERGED) {
        m_state = before;
        m_integrator->load_history(history_before);
    }
    if (refused) {
        report.status = StepStatus::DIVERGED;
        report.message = fmt::format("did not converge even in {} substeps ({}; time.on_not_converged is "
                                     "\"stop\")", report.substeps, report.message);
    }
    // Substeps of dt/2ᵏ add up to dt only up to round-off; keep the step grid exact.
    if (report.status != time_integration::StepStatus::DIVERGED) m_state.t = t_end;
    if (report.status != time_integration::StepStatus::DIVERGED) {
        ++m_steps_taken;
        record_stats(report);
    }
    return report;
}

double Simulation::kinetic_energy() const
{
    // On a body spread over processes, each counts its part (its owned vertices' rows, or its
    // elements' blocks of a consistent mass, which keeps no whole matrix there), summed.
    const time_integration::MechanicalSystem* stepped = m_system_override;
    if (stepped != nullptr && stepped->counted_vertices != nullptr && stepped->potential->part_sums() != nullptr) {
        double part[] = {m_model->mass().part_kinetic_energy(m_state.v, nullptr, *stepped->counted_vertices,
                                                             *stepped->pattern)};
        stepped->potential->part_sums()->sum(part);
        return part[0];
    }
    return m_model->mass().kinetic_energy(m_state.v);
}

void Simulation::record_stats(const time_integration::StepReport& report)
{
    using output::StatsTable;
    std::vector<std::string> row = {std::to_string(m_steps_taken), StatsTable::format_value(m_state.t),
                                    time_integration::to_string(report.status),
                                    optimization::to_string(report.solve.status),
                                    std::to_string(report.solve.iterations), std::to_string(report.solve.backtracks),
                                    std::to_string(report.solve.solve_fallbacks),
                                    std::to_string(report.substeps),
                                    std::to_string(report.solve.factorizations),
                                    std::to_string(report.solve.cg_iterations),
                                    StatsTable::format_value(report.solve.measure),
                                    StatsTable::format_value(report.solve.initial_measure),
                                    StatsTable::format_value(kinetic_energy())};
    // The stepped view's terms (the same terms; spread over ranks on the distributed path).
    const energies::Potential& potential =
        m_system_override != nullptr ? *m_system_override->potential : m_model->potential();
    for (double value : potential.term_values(m_state.q)) row.push_back(StatsTable::format_value(value));
    for (double seconds : {report.solve.assembly_seconds, report.solve.solve_seconds,
                           report.solve.line_search_seconds, report.wall_seconds})
        row.push_back(StatsTable::format_value(seconds));
    row.push_back(StatsTable::format_value(report.error_estimate));
    if (const contact::ContactPotential* contact = m_model->contact()) {
        const Model::ContactMeasures measures = m_model->contact_measures(m_state.q);  // collective on ranks
        row.push_back(StatsTable::format_value(measures.min_distance));
        row.push_back(StatsTable::format_value(contact->min_distance_seen()));
        row.push_back(std::to_string(measures.active_pairs));
        row.push_back(StatsTable::format_value(contact->stiffness()));
    }
    m_stats.add_row(std::move(row));
}

void Simulation::set_frame_piece(FramePiece piece)
{
    if (piece.count < 1 || piece.index < 0 || piece.index >= piece.count)
        fail("frame piece {} of {}: the index must lie in [0, count)", piece.index, piece.count);
    const int nt = m_model->num_tets();
    for (std::size_t i = 0; i < piece.elements.size(); ++i)
        if (piece.elements[i] < 0 || piece.elements[i] >= nt || (i > 0 && piece.elements[i] <= piece.elements[i - 1]))
            fail("frame piece {}: element {} is not an increasing index below {}", piece.index, piece.elements[i], nt);
    m_piece = std::move(piece);
}

FailureDiagnostic Simulation::diagnose(const VecX& q) const
{
    const Model& model = *m_model;
    if (model.elastic_is_whole()) return diagnose_elements(model, q);
    if (!m_exchange.gather_elements)
        fail("Simulation: the model keeps {} of the {} elements, and no ElementExchange gathers their diagnosis",
             model.elastic_elements().size(), model.num_tets());
    const VecX psi = model.elastic().energy_densities(q);
    const std::vector<double> J = m_exchange.gather_elements(volume_ratios(model.elastic().deformation_gradients(q)), 1);
    const std::vector<double> all_psi =
        m_exchange.gather_elements(std::span<const double>(psi.data(), static_cast<std::size_t>(psi.size())), 1);
    const std::vector<double> material = m_exchange.gather_elements(as_doubles(model.material_of_element()), 1);
    // Where the elements are, from the processes that hold them: the writing process's mesh
    // need not keep every element.
    const mesh::TetMesh& mesh = model.mesh();
    const VecX& rest = model.rest_positions();
    std::vector<double> rest_centroids, centroids;
    rest_centroids.reserve(3 * model.elastic_elements().size());
    centroids.reserve(rest_centroids.capacity());
    for (std::size_t k = 0; k < model.elastic_elements().size(); ++k) {
        const int row = model.mesh_is_whole() ? model.elastic_elements()[k] : static_cast<int>(k);
        Vec3 at_rest = Vec3::Zero(), now = Vec3::Zero();
        for (int a = 0; a < 4; ++a) {
            at_rest += rest.segment<3>(3 * mesh.T(row, a)) / 4;
            now += q.segment<3>(3 * mesh.T(row, a)) / 4;
        }
        rest_centroids.insert(rest_centroids.end(), at_rest.data(), at_rest.data() + 3);
        centroids.insert(centroids.end(), now.data(), now.data() + 3);
    }
    const std::vector<double> all_rest_centroids = m_exchange.gather_elements(rest_centroids, 3);
    const std::vector<double> all_centroids = m_exchange.gather_elements(centroids, 3);
    const VecX whole_q = whole_vector(q);  // its vertices counted from their owners
    // Only the writing process has them all; the others' diagnosis is empty (they write no
    // summary).
    if (J.empty() && model.num_tets() > 0) return {};
    const std::vector<int> all_material(material.begin(), material.end());
    return diagnose_elements(model, whole_q, J, all_psi, all_material, all_rest_centroids, all_centroids);
}

void Simulation::write_frame(const std::filesystem::path& directory, int index, bool everything)
{
    const Model& model = *m_model;
    const bool pieces = m_scene.output.distributed_frames == "pieces";
    // A process that holds its elements' vertices alone (gather_vertices) has the state whole
    // only once gathered, on the writing process: for the outputs of the whole body. A piece
    // needs the piece's vertices alone, which it holds.
    const bool whole_outputs = (m_scene.output.vtu && !pieces) || m_scene.output.obj || m_scene.output.msh ||
                               m_scene.output.medit || m_scene.output.pc2 || m_display != nullptr;
    time_integration::State gathered;
    if (m_exchange.gather_vertices && whole_outputs) gathered = whole_state();
    const time_integration::State& whole = m_exchange.gather_vertices ? gathered : m_state;  // the writer's
    // A model that keeps some elements only (a rank of a distributed run) computes their
    // fields, and every process takes part in making the frame whole.
    const bool kept = !model.elastic_is_whole();
    if (kept && !m_exchange.gather_elements)
        fail("Simulation: the model keeps {} of the {} elements, and no ElementExchange makes its frames whole",
             model.elastic_elements().size(), model.num_tets());
    if (kept && pieces && m_piece.elements != model.elastic_elements())
        fail("Simulation: frame piece {} has other elements than the model keeps", m_piece.index);
    if (m_scene.output.vtu && (everything || pieces || kept)) {
        const std::string name = fmt::format("frame_{:05d}.vtu", index);
        // The model's elements' fields, in its elastic energy's order.
        const energies::ElasticEnergy& elastic = model.elastic();
        const VecX psi = elastic.energy_densities(m_state.q);
        const std::vector<Mat3> F = elastic.deformation_gradients(m_state.q);
        std::vector<double> J(F.size());
        for (std::size_t e = 0; e < F.size(); ++e) J[e] = F[e].determinant();
        std::vector<output::Field> cell_fields = {{"energy_density", 1, std::vector<double>(psi.data(), psi.data() + psi.size())},
                                                  {"J", 1, J}};
        add_stress_fields(F, elastic.stresses(m_state.q), cell_fields);
        add_parameter_fields(model, cell_fields);
        cell_fields.push_back({"material", 1, as_doubles(model.material_of_element())});  // an int field, below
        // A piece of the kept elements needs the forces on their vertices alone; a whole frame
        // takes each vertex's from its owner, where the processes hold some vertices each.
        VecX elastic_gradient;
        if (kept && (pieces || m_exchange.gather_vertices)) {
            elastic_gradient = model.elastic_gradient_on_kept_vertices(m_state.q);
            if (!pieces) elastic_gradient = whole_vector(elastic_gradient);  // on the writer
        } else {
            elastic_gradient = model.whole_elastic_gradient(m_state.q);
        }
        // In the frame's order: every element's (gathered from the processes when kept), or
        // the piece's, which are those the model keeps when it keeps some.
        if (kept && !pieces)
            for (output::Field& f : cell_fields) f.values = m_exchange.gather_elements(f.values, f.components);
        if (!kept && pieces)
            for (output::Field& f : cell_fields) f.values = rows_of(f.values, f.components, m_piece.elements);
        if (!everything && !pieces) return;  // this process's part in the gather is done
        const std::vector<double> material = std::move(cell_fields.back().values);
        cell_fields.pop_back();
        const mesh::TetMesh& mesh = model.mesh();
        const time_integration::State& shown = pieces ? m_state : whole;
        const VecX u = shown.q - model.rest_positions();
        std::vector<output::Field> point_fields = {
            {"displacement", 3, std::vector<double>(u.data(), u.data() + u.size())},
            {"velocity", 3, std::vector<double>(shown.v.data(), shown.v.data() + shown.v.size())},
            elastic_force_field(elastic_gradient)};
        if (!pieces && !model.mesh_is_whole())
            fail("Simulation: a whole frame needs the whole mesh's elements, which this process no longer keeps");
        std::vector<int> region(mesh.region.data(), mesh.region.data() + mesh.region.size());
        // A mesh that keeps the piece's elements alone has them, and their tags, in its order.
        if (pieces && model.mesh_is_whole()) {
            std::vector<int> own;
            own.reserve(m_piece.elements.size());
            for (int e : m_piece.elements) own.push_back(region[static_cast<std::size_t>(e)]);
            region = std::move(own);
        }
        std::vector<output::IntField> int_fields = {{"region", std::move(region)},
                                                    {"material", std::vector<int>(material.begin(), material.end())}};
        if (!pieces) {
            output::write_vtu(directory / name, as_points(whole.q), mesh.T, point_fields, cell_fields, int_fields);
            m_frames.emplace_back(m_state.t, name);
            output::write_pvd(directory / "frames.pvd", m_frames);
        } else {
            // The piece holds the whole frame's values on its elements and their points (point
            // fields that average over elements, such as stresses, are the whole body's).
            const std::string stem = fmt::format("frame_{:05d}", index);
            std::vector<int> rows(m_piece.elements);
            if (!model.mesh_is_whole()) std::iota(rows.begin(), rows.end(), 0);
            const PieceMesh piece = piece_mesh(mesh.T, mesh.num_vertices(), rows);
            Points x_piece(static_cast<Eigen::Index>(piece.vertices.size()), 3);
            for (std::size_t i = 0; i < piece.vertices.size(); ++i)
                x_piece.row(static_cast<Eigen::Index>(i)) = m_state.q.segment<3>(3 * piece.vertices[i]).transpose();
            for (output::Field& f : point_fields) f.values = rows_of(f.values, f.components, piece.vertices);
            // The whole mesh's vertex numbers, so the pieces join into the serial frame
            // (mesh::read_pvtu), as element_id does for the cells.
            point_fields.push_back({"vertex_id", 1, std::vector<double>(piece.vertices.begin(), piece.vertices.end())});
            int_fields.push_back({"element_id", m_piece.elements});
            int_fields.push_back({"rank", std::vector<int>(m_piece.elements.size(), m_piece.index)});
            output::write_vtu(directory / piece_file(stem, m_piece.index), x_piece, piece.T, point_fields,
                              cell_fields, int_fields);
            if (m_piece.wait_for_pieces) m_piece.wait_for_pieces();
            if (everything) {
                std::vector<std::string> files;
                for (int r = 0; r < m_piece.count; ++r) files.push_back(piece_file(stem, r));
                output::write_pvtu(directory / (stem + ".pvtu"),
                                   output::vtu_arrays(point_fields, cell_fields, int_fields), files);
                m_frames.emplace_back(m_state.t, stem + ".pvtu");
                output::write_pvd(directory / "frames.pvd", m_frames);
            }
        }
    }
    if (!everything) return;
    const Points x = as_points(whole.q);
    if ((m_scene.output.msh || m_scene.output.medit) && !model.mesh_is_whole())
        fail("Simulation: a .msh or .mesh frame needs the whole mesh's elements, which this process no longer keeps");
    if (m_scene.output.obj) output::write_obj(directory / fmt::format("surface_{:05d}.obj", index), x, model.boundary());
    if (m_scene.output.msh) mesh::write_msh(directory / fmt::format("frame_{:05d}.msh", index), model.mesh(), &x);
    if (m_scene.output.medit) {
        mesh::TetMesh deformed = model.mesh();
        deformed.X = x;
        mesh::write_medit(directory / fmt::format("frame_{:05d}.mesh", index), deformed);
    }
    if (m_display) {
        const Points y = m_display->positions(whole.q);
        output::write_obj(directory / fmt::format("display_{:05d}.obj", index), y, m_display->triangles());
        if (m_scene.output.pc2) {
            m_display_cache.truncate(index);
            m_display_cache.add_frame(y);
            m_display_cache.write(directory / "display.pc2");
        }
    }
    if (m_scene.output.pc2) {
        // The same vertices, in the same order, as each surface_NNNNN.obj (write_obj keeps the
        // vertices the triangles use, in increasing order).
        if (m_surface_vertices.empty()) {
            std::vector<bool> used(static_cast<std::size_t>(x.rows()), false);
            for (Eigen::Index i = 0; i < model.boundary().size(); ++i) used[model.boundary().data()[i]] = true;
            for (Eigen::Index v = 0; v < x.rows(); ++v)
                if (used[static_cast<std::size_t>(v)]) m_surface_vertices.push_back(static_cast<int>(v));
        }
        Points surface(static_cast<Eigen::Index>(m_surface_vertices.size()), 3);
        for (std::size_t i = 0; i < m_surface_vertices.size(); ++i)
            surface.row(static_cast<Eigen::Index>(i)) = x.row(m_surface_vertices[i]);
        m_surface_cache.truncate(index);
        m_surface_cache.add_frame(surface);
        m_surface_cache.write(directory / "surface.pc2");
    }
}

RunSummary Simulation::run(const RunOptions& options)
{
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    RunSummary summary;
    summary.output_directory = options.output_directory.value_or(m_scene.output.directory);
    const int last_step = options.max_steps ? std::min(m_num_steps, m_steps_taken + *options.max_steps) : m_num_steps;
    int num_frames = 1;
    for (int k = m_steps_taken + 1; k <= last_step; ++k)
        if (k % m_steps_per_frame == 0 || k == last_step) ++num_frames;

    Progress progress{0, num_frames, m_steps_taken, last_step, 0};
    auto frame_done = [&] {
        ++progress.frame;
        progress.step = m_steps_taken;
        progress.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
        if (options.on_frame) options.on_frame(progress);
    };
    auto write_stats = [&] {
        if (options.write_outputs && m_scene.output.stats) m_stats.write_csv(summary.output_directory / "stats.csv");
    };
    // A resumed run has written its frames up to the checkpoint already.
    int frame_index = m_frames_written;
    if (frame_index == 0) {
        if (options.write_outputs || options.write_frame_piece)
            write_frame(summary.output_directory, frame_index, options.write_outputs);
        m_frames_written = ++frame_index;
        frame_done();
    }
    // Where the processes hold some vertices each, every one takes part in a checkpoint
    // (save_checkpoint gathers), the writing one writes it.
    const bool checkpoints = options.write_outputs || static_cast<bool>(m_exchange.gather_vertices);
    auto checkpoint = [&] {
        summary.checkpoint = summary.output_directory / "checkpoint.bin";
        save_checkpoint(summary.checkpoint);
    };

    long iterations = 0;
    int warned = 0;
    bool warned_roundoff = false;
    bool warned_singular = false;
    // The ranks of a distributed run take the same steps: the first one tells of them.
    const bool tells = options.write_outputs || !options.any_process;
    const int first_step = m_steps_taken;
    while (m_steps_taken < last_step) {
        const time_integration::StepReport report = step();
        if (report.status == time_integration::StepStatus::DIVERGED) {
            summary.diverged = true;
            summary.diverged_at_step = m_steps_taken + 1;
            summary.message = fmt::format("step {} (t = {:.6g} s) failed: {}", m_steps_taken + 1,
                                          m_state.t + m_scene.time.dt, report.message);
            // Where the solve gave up tells more than the last good state; without such
            // positions, the last good state is diagnosed.
            summary.failure =
                diagnose(report.failed_positions.size() == m_state.q.size() ? report.failed_positions : m_state.q);
            if (checkpoints) checkpoint();
            break;
        }
        iterations += report.solve.iterations;
        summary.max_iterations = std::max(summary.max_iterations, report.solve.iterations);
        summary.total_backtracks += report.solve.backtracks;
        if (report.solve.status == optimization::MinimizeStatus::ROUNDOFF_LIMITED && !warned_roundoff && tells) {
            warned_roundoff = true;
            warn("step {}: {} (the solver tolerance is tighter than this problem resolves; "
                 "later steps like it are not warned about)", m_steps_taken, report.solve.message);
        }
        // Inertia keeps a dynamic step's matrix positive definite; a quasi-static one is singular
        // where nothing holds the body against a rigid motion, and the shifted solves pick one
        // equilibrium of many, which rounding (threads, ranks) may change.
        const auto shifted = std::count_if(report.solve.history.begin(), report.solve.history.end(), [](const auto& r) {
            return r.direction == optimization::DirectionKind::REGULARIZED_NEWTON;
        });
        if (shifted > 0 && !warned_singular && tells && m_integrator->name() == "quasi_static") {
            warned_singular = true;
            warn("step {}: the Newton matrix was singular in {} of {} iterations and was solved shifted by δ·I: "
                 "nothing holds the body against some rigid motion (fix vertices, or let friction or springs "
                 "hold it), so its equilibrium is not unique and runs that round differently (threads, ranks) "
                 "may reach different ones; later steps are not warned about",
                 m_steps_taken, shifted, report.solve.history.size());
        }
        if (report.status == time_integration::StepStatus::NOT_CONVERGED) {
            ++summary.not_converged_steps;
            if (warned++ < 10 && tells) warn("step {} (t = {:.6g} s): {}", m_steps_taken, m_state.t, report.message);
        }
        const bool frame_due = (m_steps_taken % m_steps_per_frame == 0) || m_steps_taken == last_step;
        if (frame_due) {
            if (options.write_outputs || options.write_frame_piece)
                write_frame(summary.output_directory, frame_index, options.write_outputs);
            m_frames_written = ++frame_index;
            write_stats();
            frame_done();
            const int every = m_scene.output.checkpoint_every;
            if (checkpoints && every > 0 && frame_index % every == 0) checkpoint();
        }
        const auto agreed = [&](bool local) { return options.any_process ? options.any_process(local) : local; };
        const double budget = m_scene.time.max_wall_seconds;
        if (budget > 0 && m_steps_taken < last_step &&
            agreed(std::chrono::duration<double>(Clock::now() - start).count() > budget)) {
            if (checkpoints) checkpoint();
            summary.out_of_time = true;
            break;
        }
        if (options.should_stop && agreed(options.should_stop())) {
            write_stats();
            if (checkpoints) checkpoint();
            summary.interrupted = true;
            break;
        }
    }
    write_stats();
    summary.steps = m_steps_taken - first_step;
    summary.frames = frame_index;
    summary.simulated_time = m_state.t;
    summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    summary.steps_per_second = summary.wall_seconds > 0 ? summary.steps / summary.wall_seconds : 0;
    summary.mean_iterations = summary.steps > 0 ? double(iterations) / summary.steps : 0;
    if (summary.not_converged_steps > 10 && tells)
        warn("{} steps did not converge in all (see stats.csv)", summary.not_converged_steps);

    if (options.write_outputs && m_scene.output.stats) {
        nlohmann::json j = {{"scene", m_scene.name},
                            {"integrator", m_scene.time.integrator},
                            {"vertices", m_model->mesh().num_vertices()},
                            {"tets", m_model->num_tets()},
                            {"free_dofs", m_model->dofs().num_free()},
                            {"steps", summary.steps},
                            {"frames", summary.frames},
                            {"simulated_time", summary.simulated_time},
                            {"wall_seconds", summary.wall_seconds},
                            {"steps_per_second", summary.steps_per_second},
                            {"mean_iterations", summary.mean_iterations},
                            {"max_iterations", summary.max_iterations},
                            {"total_backtracks", summary.total_backtracks},
                            {"not_converged_steps", summary.not_converged_steps},
                            {"diverged", summary.diverged},
                            {"threads", max_threads()}};
        if (const contact::ContactPotential* contact = m_model->contact()) {
            j["contact_distance_seen"] = contact->min_distance_seen();
            j["contact_infeasible_evaluations"] = contact->infeasible_evaluations();
            j["contact_dhat"] = contact->dhat();
        }
        if (summary.diverged) {
            j["diverged_at_step"] = summary.diverged_at_step;
            j["message"] = summary.message;
            if (summary.failure) j["failure"] = to_json(*summary.failure);
            if (!summary.checkpoint.empty()) j["checkpoint"] = summary.checkpoint.filename().string();
        }
        if (summary.out_of_time) {
            j["out_of_time"] = true;
            j["checkpoint"] = summary.checkpoint.filename().string();
        }
        write_file_atomically(summary.output_directory / "summary.json", j.dump(2) + "\n");
    }
    return summary;
}

VecX Simulation::whole_vector(const VecX& x) const
{
    if (!m_exchange.gather_vertices) return x;
    if (x.size() != 3 * static_cast<Eigen::Index>(m_model->mesh().num_vertices()))
        fail("Simulation: a vector of {} entries to gather, for {} vertices", x.size(), m_model->mesh().num_vertices());
    const std::vector<double> whole =
        m_exchange.gather_vertices(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), 3);
    return Eigen::Map<const VecX>(whole.data(), static_cast<Eigen::Index>(whole.size()));
}

time_integration::State Simulation::whole_state() const
{
    if (!m_exchange.gather_vertices) return m_state;
    return {whole_vector(m_state.q), whole_vector(m_state.v), m_state.t};
}

void Simulation::save_checkpoint(const std::filesystem::path& path) const
{
    // Where the processes hold some vertices each, all gather; the writing process writes.
    const time_integration::State whole = whole_state();
    const std::string history =
        m_integrator->save_history([this](const VecX& x) { return whole_vector(x); });
    if (whole.q.size() != m_state.q.size()) return;  // another process writes it
    Checkpoint c;
    c.integrator = std::string(m_integrator->name());
    c.num_vertices = m_model->mesh().num_vertices();
    c.q = whole.q;
    c.v = whole.v;
    c.t = m_state.t;
    c.steps_taken = m_steps_taken;
    c.frames_written = m_frames_written;
    c.pvd_frames = m_frames;
    c.stats_columns = m_stats.columns();
    c.stats_rows = m_stats.rows();
    c.handles = m_model->handles().handles();
    c.integrator_history = history;
    c.contact = m_model->contact_state();
    write_checkpoint(path, c);
}

void Simulation::resume(const std::filesystem::path& checkpoint, const std::filesystem::path& output_directory)
{
    const Checkpoint c = read_checkpoint(checkpoint);
    auto mismatch = [&](const std::string& what) {
        throw InputError(checkpoint, 0, fmt::format("the checkpoint is of another scene: {}", what));
    };
    if (c.integrator != m_integrator->name())
        mismatch(fmt::format("its integrator is {}, the scene's is {}", c.integrator, m_integrator->name()));
    if (c.num_vertices != m_model->mesh().num_vertices())
        mismatch(fmt::format("{} vertices, the scene's mesh has {}", c.num_vertices, m_model->mesh().num_vertices()));
    if (c.stats_columns != m_stats.columns()) mismatch("its stats columns (potential terms) differ");
    if (c.steps_taken > m_num_steps) mismatch(fmt::format("{} steps taken of the scene's {}", c.steps_taken, m_num_steps));

    m_state.q = c.q;
    m_state.v = c.v;
    m_state.t = c.t;
    m_steps_taken = c.steps_taken;
    m_frames_written = c.frames_written;
    m_frames = c.pvd_frames;
    m_stats = output::StatsTable(c.stats_columns);
    for (const auto& row : c.stats_rows) m_stats.add_row(row);

    // Scripted springs move and release by time: bring them to the checkpoint's time first, as
    // the last step before it did, then make the handles exactly those of the checkpoint.
    m_model->begin_step(m_state, 0.0);
    energies::SpringHandles& springs = m_model->handles();
    const std::map<int, energies::SpringHandles::Handle> now = springs.handles();
    for (const auto& [id, handle] : now)
        if (!c.handles.count(id)) springs.release(id);
    for (const auto& [id, handle] : c.handles) {
        const auto it = now.find(id);
        if (it == now.end()) {
            if (springs.attach(handle.vertex, handle.target, handle.stiffness) != id)
                mismatch(fmt::format("spring handle {} cannot be recreated with its id", id));
        } else {
            if (it->second.vertex != handle.vertex || it->second.stiffness != handle.stiffness)
                mismatch(fmt::format("spring handle {} differs", id));
            springs.move(id, handle.target);
        }
    }
    try {
        m_integrator->load_history(c.integrator_history);
    } catch (const Error& e) {
        throw InputError(checkpoint, 0, e.what());
    }
    // After the begin_step above, which adapts the barrier stiffness as a step would.
    if (c.contact && !m_model->contact()) mismatch("it has a contact state, the scene has no obstacles");
    if (c.contact) {
        m_model->restore_contact_state(*c.contact);
    } else if (m_model->contact()) {
        warn("{}: the checkpoint (format version 1) has no contact state: the run resumes with the barrier "
             "stiffness chosen afresh, close to but not exactly on the uninterrupted trajectory",
             checkpoint.string());
    }

    // Point caches: the frames up to the checkpoint (the killed run may have written more).
    auto reload = [&](output::PointCache& cache, const std::filesystem::path& file) {
        std::error_code error;
        if (!std::filesystem::exists(file, error)) return;
        cache = output::PointCache::read(file);
        if (cache.num_frames() < m_frames_written)
            throw InputError(file, 0, fmt::format("has {} frames, the checkpoint {}", cache.num_frames(), m_frames_written));
        cache.truncate(m_frames_written);
    };
    if (m_scene.output.pc2) {
        reload(m_surface_cache, output_directory / "surface.pc2");
        if (m_display) reload(m_display_cache, output_directory / "display.pc2");
    }
}

}  // namespace sinew::simulation
