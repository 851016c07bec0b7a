#include <sinew/simulation/simulation.hpp>

#include <array>
#include <chrono>
#include <cmath>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/log.hpp>
#include <sinew/output/obj_writer.hpp>
#include <sinew/output/vtu_writer.hpp>

namespace sinew::simulation {
namespace {

std::vector<std::string> stats_columns(const energies::Potential& potential)
{
    std::vector<std::string> columns = {"step", "time", "status", "solver_status", "iterations", "backtracks",
                                        "solve_fallbacks", "substeps", "factorizations", "cg_iterations", "residual",
                                        "initial_residual", "kinetic_energy"};
    for (const auto& term : potential.terms()) columns.push_back(std::string(term->name()) + "_energy");
    columns.insert(columns.end(),
                   {"assembly_seconds", "solve_seconds", "line_search_seconds", "step_seconds", "error_estimate"});
    return columns;
}

}  // namespace

Simulation::Simulation(const scene::Scene& scene)
    : m_scene(scene),
      m_threads(std::make_unique<ThreadLimit>(static_cast<std::size_t>(scene.threads))),
      m_model(std::make_unique<Model>(scene)),
      m_integrator(time_integration::make_integrator(scene.time.integrator, scene.integrator_options)),
      m_stats(stats_columns(m_model->potential()))
{
    m_state.q = m_model->rest_positions();
    m_state.v = VecX::Zero(m_state.q.size());
    m_state.t = 0;
    m_model->prescribe(0.0, m_state.q);
    m_num_steps = static_cast<int>(std::llround(scene.time.duration / scene.time.dt));
    m_num_steps = std::max(m_num_steps, 1);
    if (scene.time.frame_dt > 0)
        m_steps_per_frame = std::max(1, static_cast<int>(std::llround(scene.time.frame_dt / scene.time.dt)));
}

time_integration::StepReport Simulation::advance(double h, int depth)
{
    using time_integration::StepStatus;
    const time_integration::State before = m_state;
    time_integration::StepReport report = m_integrator->step(m_model->system(), m_state, h);
    const auto& settings = m_scene.time;
    const bool too_many_iterations =
        settings.split_above_iterations > 0 && report.solve.iterations > settings.split_above_iterations;
    const bool too_inaccurate = settings.error_tolerance > 0 && report.error_estimate > settings.error_tolerance;
    if ((report.ok() && !too_many_iterations && !too_inaccurate) || depth >= settings.max_splits) return report;

    // Redo as two half steps. The failed attempt's work is kept in the report's counts.
    const time_integration::StepReport failed = report;
    m_state = before;
    time_integration::StepReport first = advance(h / 2, depth + 1);
    if (first.status == StepStatus::DIVERGED) {
        m_state = before;
        return failed.status == StepStatus::DIVERGED ? failed : first;
    }
    time_integration::StepReport second = advance(h / 2, depth + 1);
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
    }
    if (second.status == StepStatus::DIVERGED) m_state = before;
    return report;
}

time_integration::StepReport Simulation::step()
{
    const double t_end = m_state.t + m_scene.time.dt;
    time_integration::StepReport report = advance(m_scene.time.dt, 0);
    // Substeps of dt/2ᵏ add up to dt only up to round-off; keep the step grid exact.
    if (report.status != time_integration::StepStatus::DIVERGED) m_state.t = t_end;
    if (report.status != time_integration::StepStatus::DIVERGED) {
        ++m_steps_taken;
        record_stats(report);
    }
    return report;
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
                                    StatsTable::format_value(m_model->mass().kinetic_energy(m_state.v))};
    for (double value : m_model->potential().term_values(m_state.q)) row.push_back(StatsTable::format_value(value));
    for (double seconds : {report.solve.assembly_seconds, report.solve.solve_seconds,
                           report.solve.line_search_seconds, report.wall_seconds})
        row.push_back(StatsTable::format_value(seconds));
    row.push_back(StatsTable::format_value(report.error_estimate));
    m_stats.add_row(std::move(row));
}

void Simulation::write_frame(const std::filesystem::path& directory, int index)
{
    const Model& model = *m_model;
    const Points x = as_points(m_state.q);
    if (m_scene.output.vtu) {
        const std::string name = fmt::format("frame_{:05d}.vtu", index);
        const VecX u = m_state.q - model.rest_positions();
        const VecX psi = model.elastic().energy_densities(m_state.q);
        const std::vector<Mat3> F = model.elastic().deformation_gradients(m_state.q);
        std::vector<double> J(F.size());
        for (std::size_t e = 0; e < F.size(); ++e) J[e] = F[e].determinant();
        const mesh::TetMesh& mesh = model.mesh();
        std::vector<output::Field> point_fields = {
            {"displacement", 3, std::vector<double>(u.data(), u.data() + u.size())},
            {"velocity", 3, std::vector<double>(m_state.v.data(), m_state.v.data() + m_state.v.size())}};
        std::vector<output::Field> cell_fields = {{"energy_density", 1, std::vector<double>(psi.data(), psi.data() + psi.size())},
                                                  {"J", 1, J}};
        std::vector<output::IntField> int_fields = {
            {"region", std::vector<int>(mesh.region.data(), mesh.region.data() + mesh.region.size())},
            {"material", std::vector<int>(model.material_of_element().data(),
                                          model.material_of_element().data() + model.material_of_element().size())}};
        output::write_vtu(directory / name, x, mesh.T, point_fields, cell_fields, int_fields);
        m_frames.emplace_back(m_state.t, name);
        output::write_pvd(directory / "frames.pvd", m_frames);
    }
    if (m_scene.output.obj) output::write_obj(directory / fmt::format("surface_{:05d}.obj", index), x, model.boundary());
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
    int frame_index = 0;
    if (options.write_outputs) write_frame(summary.output_directory, frame_index);
    ++frame_index;
    frame_done();

    long iterations = 0;
    int warned = 0;
    bool warned_roundoff = false;
    const int first_step = m_steps_taken;
    while (m_steps_taken < last_step) {
        const time_integration::StepReport report = step();
        if (report.status == time_integration::StepStatus::DIVERGED) {
            summary.diverged = true;
            summary.diverged_at_step = m_steps_taken + 1;
            summary.message = fmt::format("step {} (t = {:.6g} s) diverged: {}", m_steps_taken + 1,
                                          m_state.t + m_scene.time.dt, report.message);
            break;
        }
        iterations += report.solve.iterations;
        summary.max_iterations = std::max(summary.max_iterations, report.solve.iterations);
        summary.total_backtracks += report.solve.backtracks;
        if (report.solve.status == optimization::MinimizeStatus::ROUNDOFF_LIMITED && !warned_roundoff) {
            warned_roundoff = true;
            warn("step {}: {} (the solver tolerance is tighter than this problem resolves; "
                 "later steps like it are not warned about)", m_steps_taken, report.solve.message);
        }
        if (report.status == time_integration::StepStatus::NOT_CONVERGED) {
            ++summary.not_converged_steps;
            if (warned++ < 10) warn("step {} (t = {:.6g} s): {}", m_steps_taken, m_state.t, report.message);
        }
        const bool frame_due = (m_steps_taken % m_steps_per_frame == 0) || m_steps_taken == last_step;
        if (frame_due) {
            if (options.write_outputs) write_frame(summary.output_directory, frame_index);
            ++frame_index;
            write_stats();
            frame_done();
        }
    }
    write_stats();
    summary.steps = m_steps_taken - first_step;
    summary.frames = frame_index;
    summary.simulated_time = m_state.t;
    summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    summary.steps_per_second = summary.wall_seconds > 0 ? summary.steps / summary.wall_seconds : 0;
    summary.mean_iterations = summary.steps > 0 ? double(iterations) / summary.steps : 0;
    if (summary.not_converged_steps > 10)
        warn("{} steps did not converge in all (see stats.csv)", summary.not_converged_steps);

    if (options.write_outputs && m_scene.output.stats) {
        nlohmann::json j = {{"scene", m_scene.name},
                            {"integrator", m_scene.time.integrator},
                            {"vertices", m_model->mesh().num_vertices()},
                            {"tets", m_model->mesh().num_tets()},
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
        if (summary.diverged) {
            j["diverged_at_step"] = summary.diverged_at_step;
            j["message"] = summary.message;
        }
        write_file_atomically(summary.output_directory / "summary.json", j.dump(2) + "\n");
    }
    return summary;
}

}  // namespace sinew::simulation
