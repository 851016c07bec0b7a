// sinew::simulation for Python: Simulation (step, run, state arrays, stats, boundary
// conditions, outputs) and its Model.

#include <sinew/common/error.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/simulation/simulation.hpp>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "bindings.hpp"
#include "handles.hpp"

namespace sinew::python {

// ---------------------------------------------------------------------------------------------
// SimulationHandle

namespace {

std::shared_ptr<simulation::Simulation> make_simulation(const scene::Scene& scene)
{
    try {
        return std::make_shared<simulation::Simulation>(scene);
    } catch (const SceneError& e) {
        // The model's checks know the JSON path but not the file (as in the CLI).
        if (scene.source.empty()) throw;
        throw e.with_source(scene.source.string());
    }
}

void copy_into(const VecX& from, VecX& to)
{
    if (to.size() != from.size()) to.resize(from.size());  // only on the first pull()
    std::copy(from.data(), from.data() + from.size(), to.data());
}

}  // namespace

SimulationHandle::SimulationHandle(SceneHandle scene)
    : m_scene(std::move(scene)), m_simulation(make_simulation(m_scene.scene))
{
    pull();
}

void SimulationHandle::push()
{
    time_integration::State& state = m_simulation->state();
    copy_into(m_q, state.q);
    copy_into(m_v, state.v);
}

void SimulationHandle::pull()
{
    const time_integration::State& state = m_simulation->state();
    copy_into(state.q, m_q);
    copy_into(state.v, m_v);
}

void SimulationHandle::set_load_scale(double scale)
{
    if (!std::isfinite(scale)) value_error("load scale must be finite");
    m_simulation->model().system().set_load_scale(scale);
    m_load_scale = scale;
}

void SimulationHandle::rebuild(SceneHandle next)
{
    push();
    simulation::Simulation& old = *m_simulation;
    // Springs and forces come from the current model (they may have changed since the scene
    // was read), so the new model is built without the scene's.
    scene::Scene stripped = next.scene;
    stripped.springs.clear();
    stripped.forces.clear();
    std::shared_ptr<simulation::Simulation> fresh = make_simulation(stripped);

    fresh->state() = old.state();
    energies::SpringHandles& handles = fresh->model().handles();
    for (const auto& [id, h] : old.model().handles().handles()) {
        // SpringHandles numbers handles 0, 1, 2, ...: burn ids until the old one comes up.
        int got = handles.attach(h.vertex, h.target, h.stiffness);
        while (got < id) {
            handles.release(got);
            got = handles.attach(h.vertex, h.target, h.stiffness);
        }
    }
    const int live_max = handles.handles().empty() ? -1 : handles.handles().rbegin()->first;
    for (int id = live_max + 1; id <= m_max_handle_id; ++id) {
        const int burned = handles.attach(0, Vec3::Zero(), 1.0);
        handles.release(burned);
    }
    const VecX& forces = old.model().nodal_forces().forces();
    for (int v = 0; v < static_cast<int>(forces.size() / 3); ++v) {
        const Vec3 f = forces.segment<3>(3 * v);
        if (!f.isZero(0)) fresh->model().nodal_forces().add_force(v, f);
    }
    if (m_load_scale != 1.0) fresh->model().system().set_load_scale(m_load_scale);

    std::vector<std::vector<std::string>> rows = stats_rows(old.stats());
    for (auto& row : rows) row[0] = std::to_string(std::stoi(row[0]) + m_step_offset);

    // Nothing below throws: commit.
    m_earlier_rows.insert(m_earlier_rows.end(), rows.begin(), rows.end());
    m_step_offset += old.steps_taken();
    m_scene = std::move(next);
    m_simulation = std::move(fresh);
    pull();
}

namespace {

/// The rows through StatsTable::rows() where the library has it, else read back from the CSV.
template <typename Table>
std::vector<std::vector<std::string>> table_rows(const Table& table)
{
    if constexpr (requires(const Table& t) { t.rows(); }) {
        return table.rows();
    } else {
        static std::atomic<int> counter{0};
        const std::filesystem::path path =
            std::filesystem::temp_directory_path() /
            fmt::format("sinew-stats-{}-{}.csv", ::getpid(), counter++);
        table.write_csv(path);
        std::ifstream in(path);
        std::vector<std::vector<std::string>> rows;
        std::string line;
        std::getline(in, line);  // the header
        while (std::getline(in, line)) {
            std::vector<std::string> row;
            std::stringstream cells(line);
            std::string cell;
            while (std::getline(cells, cell, ',')) row.push_back(cell);
            rows.push_back(std::move(row));
        }
        in.close();
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
        return rows;
    }
}

}  // namespace

std::vector<std::vector<std::string>> stats_rows(const output::StatsTable& table)
{
    return table_rows(table);
}

// ---------------------------------------------------------------------------------------------
// Python dicts of reports

namespace {

bool is_integer_column(const std::string& name)
{
    return name == "step" || name == "iterations" || name == "backtracks" ||
           name == "solve_fallbacks" || name == "substeps" || name == "factorizations" ||
           name == "cg_iterations";
}

/// A stats cell as Python reads it: int for the count columns, float where the whole cell is
/// a number (StatsTable::format_value round-trips), str otherwise (status columns).
py::object cell_value(const std::string& column, const std::string& cell)
{
    try {
        std::size_t used = 0;
        if (is_integer_column(column)) {
            const long value = std::stol(cell, &used);
            if (used == cell.size()) return py::int_(value);
        }
        const double value = std::stod(cell, &used);
        if (used == cell.size()) return py::float_(value);
    } catch (const std::logic_error&) {  // invalid_argument, out_of_range
    }
    return py::str(cell);
}

py::dict row_dict(const std::vector<std::string>& columns, const std::vector<std::string>& row)
{
    py::dict d;
    for (std::size_t c = 0; c < columns.size() && c < row.size(); ++c)
        d[py::str(columns[c])] = cell_value(columns[c], row[c]);
    return d;
}

const char* direction_name(optimization::DirectionKind kind)
{
    using optimization::DirectionKind;
    switch (kind) {
        case DirectionKind::NEWTON:
            return "newton";
        case DirectionKind::CONVEXIFIED_NEWTON:
            return "convexified_newton";
        case DirectionKind::REUSED_FACTORIZATION:
            return "reused_factorization";
        case DirectionKind::ITERATIVE:
            return "iterative";
        case DirectionKind::REGULARIZED_NEWTON:
            return "regularized_newton";
        case DirectionKind::GRADIENT:
            return "gradient";
    }
    return "unknown";
}

/// The step's stats row (the columns of stats.csv) plus what only the report holds.
py::dict step_dict(SimulationHandle& h, const time_integration::StepReport& report)
{
    simulation::Simulation& sim = h.simulation();
    const simulation::Model& model = sim.model();
    const bool diverged = report.status == time_integration::StepStatus::DIVERGED;
    const optimization::MinimizeReport& solve = report.solve;
    py::dict d;
    d["step"] = h.steps_taken() + (diverged ? 1 : 0);
    d["time"] = sim.state().t + (diverged ? sim.scene().time.dt : 0.0);
    d["status"] = time_integration::to_string(report.status);
    d["solver_status"] = optimization::to_string(solve.status);
    d["iterations"] = solve.iterations;
    d["backtracks"] = solve.backtracks;
    d["solve_fallbacks"] = solve.solve_fallbacks;
    d["substeps"] = report.substeps;
    d["factorizations"] = solve.factorizations;
    d["cg_iterations"] = solve.cg_iterations;
    d["residual"] = solve.measure;
    d["initial_residual"] = solve.initial_measure;
    if (!diverged) {
        // The values record_stats() wrote into the stats table, recomputed at the same state.
        d["kinetic_energy"] = model.mass().kinetic_energy(sim.state().v);
        const std::vector<double> values = model.potential().term_values(sim.state().q);
        for (std::size_t i = 0; i < values.size(); ++i)
            d[py::str(std::string(model.potential().terms()[i]->name()) + "_energy")] = values[i];
    }
    d["assembly_seconds"] = solve.assembly_seconds;
    d["solve_seconds"] = solve.solve_seconds;
    d["line_search_seconds"] = solve.line_search_seconds;
    d["step_seconds"] = report.wall_seconds;
    d["error_estimate"] = report.error_estimate;
    d["converged"] = solve.converged();
    d["objective"] = solve.energy;
    d["convexified"] = solve.convexified;
    d["message"] = report.message;
    py::list history;
    for (const optimization::IterationRecord& r : solve.history) {
        py::dict it;
        it["energy"] = r.energy;
        it["residual"] = r.measure;
        it["alpha"] = r.alpha;
        it["backtracks"] = r.backtracks;
        it["cg_iterations"] = r.cg_iterations;
        it["direction"] = direction_name(r.direction);
        it["accepted_on_gradient"] = r.accepted_on_gradient;
        history.append(it);
    }
    d["history"] = history;
    return d;
}

py::dict summary_dict(const simulation::RunSummary& s)
{
    py::dict d;
    d["steps"] = s.steps;
    d["frames"] = s.frames;
    d["simulated_time"] = s.simulated_time;
    d["wall_seconds"] = s.wall_seconds;
    d["steps_per_second"] = s.steps_per_second;
    d["mean_iterations"] = s.mean_iterations;
    d["max_iterations"] = s.max_iterations;
    d["total_backtracks"] = s.total_backtracks;
    d["not_converged_steps"] = s.not_converged_steps;
    d["diverged"] = s.diverged;
    d["diverged_at_step"] = s.diverged_at_step;
    d["message"] = s.message;
    d["output_directory"] = s.output_directory.string();
    return d;
}

SceneHandle to_scene_handle(const py::object& scene)
{
    if (py::isinstance<SceneHandle>(scene)) return scene.cast<SceneHandle>();
    if (py::isinstance<py::dict>(scene)) return make_scene(to_scene_json(scene, ""), {});
    if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
        const std::filesystem::path path = scene.cast<std::filesystem::path>();
        nlohmann::json document;
        try {
            document = scene::read_json_file(path);
        } catch (const SceneError& e) {
            throw e.with_source(path.string());
        }
        return make_scene(std::move(document), path);
    }
    throw py::type_error("scene must be a sinew.Scene, a dict or the path of a scene file");
}

const VecX& positions_or_current(SimulationHandle& h, const py::handle& x, VecX& storage)
{
    if (x.is_none()) return h.q();
    storage = to_dofs(x, h.q().size() / 3, "x");
    return storage;
}

py::array_t<double> mat3_list(const std::vector<Mat3>& list)
{
    py::array_t<double> out(
        {static_cast<py::ssize_t>(list.size()), py::ssize_t{3}, py::ssize_t{3}});
    for (std::size_t e = 0; e < list.size(); ++e) from_mat3(list[e], out.mutable_data() + 9 * e);
    return out;
}

/// Capsule that keeps a library Simulation alive as the base of a NumPy view into it.
py::capsule keep_simulation(const std::shared_ptr<simulation::Simulation>& sim)
{
    return py::capsule(new std::shared_ptr<simulation::Simulation>(sim), [](void* p) {
        delete static_cast<std::shared_ptr<simulation::Simulation>*>(p);
    });
}

constexpr const char* X_ARG = "    x: (n, 3) or (3n,) positions; None: the current positions.\n";

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bindings

void bind_simulation(py::module_& m)
{
    py::class_<SimulationHandle> simulation_class(
        m, "Simulation",
        "A scene being simulated (C++ sinew::simulation::Simulation): its model, its integrator\n"
        "and its state (positions q, velocities v, time t).\n\n"
        "q and v are (n, 3) float64 arrays that stay at one address for the simulation's life:\n"
        "write into them (sim.q[7] += 0.01) or assign (sim.q = X) between steps, and every step\n"
        "updates them in place, so a reference taken once stays current.\n\n"
        "Example:\n"
        "    sim = sinew.Simulation('examples/01_cantilever/scene.json')\n"
        "    tip = sim.model.handles.attach(vertex=42, target=[1.0, 0.2, 0.05], stiffness=1e4)\n"
        "    for _ in range(10):\n"
        "        report = sim.step()                  # a dict: iterations, residual, energies...\n"
        "    sim.model.handles.move(tip, [1.0, 0.3, 0.05])\n"
        "    sim.run(frames=5, output_directory='out')   # frames, stats.csv, summary.json\n"
        "    table = sim.stats()                       # one dict per step");

    py::class_<ModelView> model_class(
        m, "Model",
        "The discretized body of a simulation (C++ sinew::simulation::Model): mesh, materials,\n"
        "mass, fixed DOFs and the terms of the potential V. Get it as Simulation.model; it\n"
        "follows its simulation across set_boundary_conditions().\n\n"
        "Positions arguments named x default to the simulation's current positions.");

    simulation_class
        .def(py::init([](const py::object& scene) {
                 return std::make_unique<SimulationHandle>(to_scene_handle(scene));
             }),
             py::arg("scene"), py::call_guard<FlushLog>(),
             "Builds the model and the integrator of a scene.\n\n"
             "Args:\n"
             "    scene: a Scene, a scene dict, or the path of a scene file.\n\n"
             "Raises:\n"
             "    SceneError: bad scene content (a selector that selects nothing, a missing "
             "region,\n"
             "        impossible material parameters), naming the file when there is one and the\n"
             "        JSON path.\n"
             "    InputError: an unreadable scene or mesh file.")
        .def_property_readonly(
            "scene", [](const SimulationHandle& h) { return h.scene(); },
            "The Scene being simulated (a copy).")
        .def_property_readonly(
            "model", [](SimulationHandle& h) { return ModelView{&h}; }, py::keep_alive<0, 1>(),
            "The Model: mesh, mass, DOFs, potential, spring handles, nodal forces.")
        .def_property(
            "q",
            [](py::object self) {
                return points_view(self.cast<SimulationHandle&>().q(), self, true);
            },
            [](SimulationHandle& h, const py::handle& value) {
                h.q() = to_dofs(value, h.q().size() / 3, "q");
            },
            "(n, 3) float64 positions, a read-write view (no copy) that every step updates in\n"
            "place. Assigning copies an (n, 3) or (3n,) array in. Fixed and prescribed\n"
            "coordinates are set by the next step to their prescribed values.")
        .def_property(
            "v",
            [](py::object self) {
                return points_view(self.cast<SimulationHandle&>().v(), self, true);
            },
            [](SimulationHandle& h, const py::handle& value) {
                h.v() = to_dofs(value, h.v().size() / 3, "v");
            },
            "(n, 3) float64 velocities (m/s), a read-write view like q.")
        .def_property(
            "positions",
            [](py::object self) {
                return points_view(self.cast<SimulationHandle&>().q(), self, true);
            },
            [](SimulationHandle& h, const py::handle& value) {
                h.q() = to_dofs(value, h.q().size() / 3, "positions");
            },
            "The same array as q.")
        .def_property(
            "velocities",
            [](py::object self) {
                return points_view(self.cast<SimulationHandle&>().v(), self, true);
            },
            [](SimulationHandle& h, const py::handle& value) {
                h.v() = to_dofs(value, h.v().size() / 3, "velocities");
            },
            "The same array as v.")
        .def_property(
            "time", [](SimulationHandle& h) { return h.simulation().state().t; },
            [](SimulationHandle& h, double t) {
                if (!std::isfinite(t)) value_error("time must be finite");
                h.simulation().state().t = t;
            },
            "Simulated time t (s). Prescribed motion is evaluated at t + dt by the next step.")
        .def_property_readonly(
            "dt", [](SimulationHandle& h) { return h.simulation().scene().time.dt; },
            "The time step h (s).")
        .def_property_readonly(
            "num_steps", [](SimulationHandle& h) { return h.simulation().num_steps(); },
            "Steps the scene's duration asks for.")
        .def_property_readonly(
            "steps_per_frame", [](SimulationHandle& h) { return h.simulation().steps_per_frame(); },
            "Steps between two frames (frame_dt / dt).")
        .def_property_readonly("steps_taken", &SimulationHandle::steps_taken, "Steps taken so far.")
        .def_property_readonly(
            "integrator",
            [](SimulationHandle& h) { return std::string(h.simulation().integrator().name()); },
            "The integrator's name, e.g. 'backward_euler'.")
        .def_property_readonly(
            "is_implicit",
            [](SimulationHandle& h) { return h.simulation().integrator().is_implicit(); },
            "True for the implicit schemes (backward_euler, bdf2, newmark, implicit_midpoint,\n"
            "quasi_static).")
        .def_property_readonly(
            "order", [](SimulationHandle& h) { return h.simulation().integrator().order(); },
            "The integrator's order of accuracy in time (0 for quasi_static).")
        .def(
            "step",
            [](SimulationHandle& h) {
                h.push();
                time_integration::StepReport report;
                {
                    py::gil_scoped_release release;
                    report = h.simulation().step();
                }
                h.pull();
                return step_dict(h, report);
            },
            py::call_guard<FlushLog>(),
            "Advances one step of dt and records its stats row.\n\n"
            "Returns:\n"
            "    A dict with the columns of stats.csv: step, time, status ('ok', 'not_converged',\n"
            "    'diverged'), solver_status ('converged', 'roundoff_limited', 'max_iterations',\n"
            "    ...), iterations, backtracks, solve_fallbacks, substeps, factorizations,\n"
            "    cg_iterations, residual, initial_residual, kinetic_energy, <term>_energy for "
            "every\n"
            "    term of V (elastic, gravity, nodal_forces, springs), assembly_seconds,\n"
            "    solve_seconds, line_search_seconds, step_seconds, error_estimate (negative when\n"
            "    the scheme gives none); and also converged (bool), objective (the step\n"
            "    objective's final value), convexified,\n"
            "    message (why, when status is not 'ok') and history (one dict per iteration:\n"
            "    energy, residual, alpha, backtracks, cg_iterations, direction,\n"
            "    accepted_on_gradient).\n\n"
            "A 'diverged' step leaves the state unchanged and is not counted (no energies then).")
        .def(
            "run",
            [](SimulationHandle& h, std::optional<int> frames, const py::object& callback,
               std::optional<std::filesystem::path> output_directory) {
                simulation::Simulation& sim = h.simulation();
                if (frames && *frames < 0)
                    value_error(fmt::format("frames must be >= 0, got {}", *frames));
                simulation::RunOptions options;
                options.write_outputs = output_directory.has_value();
                options.output_directory = output_directory;
                // After a rebuild the library's own count restarts: bound the steps by the scene's.
                const long remaining = std::max(0, sim.num_steps() - h.steps_taken());
                long steps = remaining;
                if (frames)
                    steps = std::min<long>(remaining, long(*frames) * sim.steps_per_frame());
                if (steps < remaining || h.step_offset() > 0)
                    options.max_steps = static_cast<int>(steps);
                if (!callback.is_none())
                    options.on_frame = [&h, &callback, &sim](const simulation::Progress& p) {
                        py::gil_scoped_acquire gil;
                        h.pull();
                        flush_log();
                        py::dict progress;
                        progress["frame"] = p.frame - 1;
                        progress["num_frames"] = p.num_frames;
                        progress["step"] = h.step_offset() + p.step;
                        progress["num_steps"] = h.step_offset() + p.num_steps;
                        progress["time"] = sim.state().t;
                        progress["elapsed_seconds"] = p.elapsed_seconds;
                        callback(progress);
                        h.push();
                    };
                h.push();
                simulation::RunSummary summary;
                try {
                    py::gil_scoped_release release;
                    summary = sim.run(options);
                } catch (...) {
                    h.pull();
                    throw;
                }
                h.pull();
                return summary_dict(summary);
            },
            py::arg("frames") = py::none(), py::arg("callback") = py::none(),
            py::arg("output_directory") = py::none(), py::call_guard<FlushLog>(),
            "Runs frames of steps_per_frame steps each (the library's Simulation::run, as the "
            "CLI's\n"
            "`sinew run` does), never past the scene's duration.\n\n"
            "Args:\n"
            "    frames: how many frames to advance; None: to the end of the scene's duration.\n"
            "    callback: called as callback(progress) after every frame, frame 0 (the state at\n"
            "        the start) included, with progress a dict: frame, num_frames, step,\n"
            "        num_steps, time, elapsed_seconds. It may read and write q and v, move spring\n"
            "        handles and change loads; the steps after it see the changes. An exception\n"
            "        it raises stops the run and comes out of run().\n"
            "    output_directory: where to write frame_NNNNN.vtu, frames.pvd, surface_NNNNN.obj,\n"
            "        stats.csv and summary.json (as the scene's output settings ask), starting at\n"
            "        frame 0; None writes nothing.\n\n"
            "Returns:\n"
            "    The run summary as a dict: steps, frames, simulated_time, wall_seconds,\n"
            "    steps_per_second, mean_iterations, max_iterations, total_backtracks,\n"
            "    not_converged_steps, diverged, diverged_at_step, message, output_directory.\n"
            "    A run that diverges stops there with diverged True (no exception).")
        .def(
            "stats",
            [](SimulationHandle& h) {
                const output::StatsTable& table = h.simulation().stats();
                py::list rows;
                for (const auto& row : h.earlier_rows())
                    rows.append(row_dict(table.columns(), row));
                for (auto row : stats_rows(table)) {
                    row[0] = std::to_string(std::stoi(row[0]) + h.step_offset());
                    rows.append(row_dict(table.columns(), row));
                }
                return rows;
            },
            "The stats of every step taken, one dict per step with the columns of stats.csv\n"
            "(numbers as int or float, status as str); see step().")
        .def(
            "energies",
            [](SimulationHandle& h) {
                const simulation::Model& model = h.simulation().model();
                py::dict d;
                d["kinetic"] = model.mass().kinetic_energy(h.v());
                double total = 0;
                const std::vector<double> values = model.potential().term_values(h.q());
                for (std::size_t i = 0; i < values.size(); ++i) {
                    d[py::str(std::string(model.potential().terms()[i]->name()))] = values[i];
                    total += values[i];
                }
                d["potential"] = total;
                d["total"] = total + d["kinetic"].cast<double>();
                return d;
            },
            "Energies at the current state (J): kinetic (1/2 v^T M v), each term of V by name\n"
            "(elastic, gravity, nodal_forces, springs), potential (their sum) and total.")
        .def("set_load_scale", &SimulationHandle::set_load_scale, py::arg("scale"),
             "Scales gravity and the nodal forces (1: as given). Kept across "
             "set_boundary_conditions().")
        .def(
            "set_boundary_conditions",
            [](SimulationHandle& h, const py::object& fixed, const py::object& prescribed) {
                nlohmann::json document = h.scene().document;
                if (!fixed.is_none()) document["fixed"] = to_scene_json(fixed, "/fixed");
                if (!prescribed.is_none())
                    document["prescribed"] = to_scene_json(prescribed, "/prescribed");
                h.rebuild(make_scene(std::move(document), h.scene().scene.source));
            },
            py::arg("fixed") = py::none(), py::arg("prescribed") = py::none(),
            py::call_guard<FlushLog>(),
            "Replaces the fixed and/or prescribed vertices between steps.\n\n"
            "Args:\n"
            "    fixed: the new list of the scene's 'fixed' entries, e.g.\n"
            "        [{'select': {'side': 'x_min'}, 'axes': 'xyz'}]; None keeps the current one.\n"
            "    prescribed: the new list of 'prescribed' entries (keyframes of a rigid motion);\n"
            "        None keeps the current one.\n\n"
            "The entries are validated as in a scene file (errors name /fixed/0/... paths) and\n"
            "the model is rebuilt (its DOF map and Hessian pattern depend on the fixed set). The\n"
            "state, time, step count, stats, spring handles (ids unchanged), nodal forces and "
            "load\n"
            "scale carry over; q and v stay the same arrays. Fixed vertices are held at their\n"
            "rest positions, so one that becomes fixed while displaced returns to rest in the\n"
            "next step. A multistep scheme (bdf2) restarts its history. Objectives made before\n"
            "keep evaluating the old model.\n\n"
            "Raises:\n"
            "    SceneError: an invalid entry or a selector that selects nothing; nothing changes.")
        .def(
            "write_frame",
            [](SimulationHandle& h, const std::filesystem::path& directory, int index) {
                h.push();
                h.simulation().write_frame(directory, index);
            },
            py::arg("directory"), py::arg("index"),
            "Writes the current state as frame `index` into `directory`: frame_NNNNN.vtu (point\n"
            "fields displacement, velocity; cell fields energy_density, J, region, material) with\n"
            "frames.pvd, and surface_NNNNN.obj, as the scene's output settings ask. Atomic.")
        .def(
            "write_stats",
            [](SimulationHandle& h, const std::filesystem::path& path) {
                if (h.step_offset() == 0) {
                    h.simulation().stats().write_csv(path);
                    return;
                }
                output::StatsTable table(h.simulation().stats().columns());
                for (const auto& row : h.earlier_rows()) table.add_row(row);
                for (auto row : stats_rows(h.simulation().stats())) {
                    row[0] = std::to_string(std::stoi(row[0]) + h.step_offset());
                    table.add_row(row);
                }
                table.write_csv(path);
            },
            py::arg("path"),
            "Writes the stats of every step taken as CSV (stats.csv's format), atomically.")
        .def("__repr__", [](SimulationHandle& h) {
            return fmt::format("<sinew.Simulation '{}': {} vertices, t = {}, {} of {} steps>",
                               h.scene().scene.name, h.q().size() / 3, h.simulation().state().t,
                               h.steps_taken(), h.simulation().num_steps());
        });

    model_class
        .def_property_readonly(
            "mesh", [](const ModelView& mv) { return mv.owner->simulation().model().mesh(); },
            "The mesh on its rest shape, after the scene's transform (a copy).")
        .def_property_readonly(
            "boundary",
            [](const ModelView& mv) {
                return rows_copy(mv.owner->simulation().model().boundary());
            },
            "(f, 3) int32 boundary triangles, outward.")
        .def_property_readonly(
            "rest_positions",
            [](const ModelView& mv) {
                const auto& sim = mv.owner->shared();
                return points_view(sim->model().rest_positions(), keep_simulation(sim), false);
            },
            "(n, 3) float64 rest positions X (a read-only view, no copy).")
        .def_property_readonly(
            "num_vertices",
            [](const ModelView& mv) {
                return mv.owner->simulation().model().mesh().num_vertices();
            },
            "n, the number of vertices.")
        .def_property_readonly(
            "num_tets",
            [](const ModelView& mv) { return mv.owner->simulation().model().mesh().num_tets(); },
            "m, the number of tets.")
        .def_property_readonly(
            "vertex_masses",
            [](const ModelView& mv) {
                return vector_copy(mv.owner->simulation().model().mass().vertex_masses());
            },
            "(n,) lumped vertex masses (kg).")
        .def_property_readonly(
            "total_mass",
            [](const ModelView& mv) { return mv.owner->simulation().model().mass().total(); },
            "The body's mass (kg).")
        .def_property_readonly(
            "density",
            [](const ModelView& mv) {
                return vector_copy(mv.owner->simulation().model().density());
            },
            "(m,) mass density of each tet (kg/m^3).")
        .def_property_readonly(
            "material_of_element",
            [](const ModelView& mv) {
                return vector_copy(mv.owner->simulation().model().material_of_element());
            },
            "(m,) index into the scene's materials of each tet.")
        .def_property_readonly(
            "num_free_dofs",
            [](const ModelView& mv) { return mv.owner->simulation().model().dofs().num_free(); },
            "k, the number of free DOFs (the unknowns of a step).")
        .def_property_readonly(
            "fixed_dofs",
            [](const ModelView& mv) {
                const fem::DofMap& dofs = mv.owner->simulation().model().dofs();
                py::array_t<bool> mask(
                    {static_cast<py::ssize_t>(dofs.num_full() / 3), py::ssize_t{3}});
                for (int i = 0; i < dofs.num_full(); ++i) mask.mutable_data()[i] = dofs.is_fixed(i);
                return mask;
            },
            "(n, 3) bool: True where a coordinate is fixed or prescribed (eliminated).")
        .def_property_readonly(
            "free_dofs",
            [](const ModelView& mv) {
                const fem::DofMap& dofs = mv.owner->simulation().model().dofs();
                py::array_t<int> free(dofs.num_free());
                for (int k = 0; k < dofs.num_free(); ++k)
                    free.mutable_data()[k] = dofs.full_index(k);
                return free;
            },
            "(k,) int32 full DOF index (3 vertex + coordinate) of each free DOF, increasing:\n"
            "q.ravel()[free_dofs] are the free coordinates.")
        .def_property_readonly(
            "length_scale",
            [](const ModelView& mv) {
                return mv.owner->simulation().model().system().length_scale;
            },
            "L, the diagonal of the rest shape's bounding box (m).")
        .def_property_readonly(
            "potential_terms",
            [](const ModelView& mv) {
                std::vector<std::string> names;
                for (const auto& term : mv.owner->simulation().model().potential().terms())
                    names.emplace_back(term->name());
                return names;
            },
            "Names of the terms of V, in order: elastic, [gravity,] nodal_forces, springs.")
        .def_property_readonly(
            "handles", [](const ModelView& mv) { return SpringHandlesView{mv.owner}; },
            py::keep_alive<0, 1>(), "The spring handles (SpringHandles).")
        .def_property_readonly(
            "nodal_forces", [](const ModelView& mv) { return NodalForcesView{mv.owner}; },
            py::keep_alive<0, 1>(), "The nodal forces (NodalForces).")
        .def(
            "restrict_to_free",
            [](const ModelView& mv, const py::handle& a) {
                const VecX full = to_dofs(a, mv.owner->q().size() / 3, "a");
                return vector_copy(mv.owner->simulation().model().dofs().restrict_to_free(full));
            },
            py::arg("a"), "The free entries (k,) of an (n, 3) or (3n,) array of DOF values.")
        .def(
            "scatter_free",
            [](const ModelView& mv, const py::handle& free, const py::handle& full) {
                const fem::DofMap& dofs = mv.owner->simulation().model().dofs();
                const DoubleArray f = DoubleArray::ensure(free);
                if (!f || f.ndim() != 1 || f.size() != dofs.num_free()) {
                    PyErr_Clear();
                    value_error(fmt::format("free: expected shape ({},)", dofs.num_free()));
                }
                VecX out = full.is_none() ? VecX(VecX::Zero(dofs.num_full()))
                                          : to_dofs(full, dofs.num_full() / 3, "full");
                dofs.scatter_free(Eigen::Map<const VecX>(f.data(), f.size()), out);
                return points_copy(out);
            },
            py::arg("free"), py::arg("full") = py::none(),
            "An (n, 3) array with the free entries from `free` (k,) and the others from `full`\n"
            "(zeros when None).")
        .def(
            "prescribe",
            [](const ModelView& mv, double t, const py::handle& q) {
                VecX out = q.is_none() ? mv.owner->q() : to_dofs(q, mv.owner->q().size() / 3, "q");
                mv.owner->simulation().model().prescribe(t, out);
                return points_copy(out);
            },
            py::arg("t"), py::arg("q") = py::none(),
            "A copy of q (default: the current positions) with the fixed and prescribed\n"
            "coordinates at their positions of time t.")
        .def(
            "potential_energy",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                return mv.owner->simulation().model().potential().value(
                    positions_or_current(*mv.owner, x, storage));
            },
            py::arg("x") = py::none(),
            (std::string(
                 "V(x), the total potential energy (J): the sum of potential_terms.\n\nArgs:\n") +
             X_ARG)
                .c_str())
        .def(
            "term_values",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                const energies::Potential& potential = mv.owner->simulation().model().potential();
                const std::vector<double> values =
                    potential.term_values(positions_or_current(*mv.owner, x, storage));
                py::dict d;
                for (std::size_t i = 0; i < values.size(); ++i)
                    d[py::str(std::string(potential.terms()[i]->name()))] = values[i];
                return d;
            },
            py::arg("x") = py::none(),
            (std::string("Each term of V at x, by name (J).\n\nArgs:\n") + X_ARG).c_str())
        .def(
            "potential_gradient",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                const VecX& positions = positions_or_current(*mv.owner, x, storage);
                VecX g = VecX::Zero(positions.size());
                mv.owner->simulation().model().potential().add_gradient(positions, 1.0, g);
                return points_copy(g);
            },
            py::arg("x") = py::none(),
            (std::string(
                 "dV/dx over all DOFs, (n, 3) (N; the negative of the forces).\n\nArgs:\n") +
             X_ARG)
                .c_str())
        .def(
            "potential_hessian",
            [](const ModelView& mv, const py::handle& x, const py::handle& projection, bool full) {
                VecX storage;
                const VecX& positions = positions_or_current(*mv.owner, x, storage);
                const simulation::Model& model = mv.owner->simulation().model();
                const fem::HessianPattern& pattern = *model.system().pattern;
                Eigen::SparseMatrix<double> H = pattern.make_matrix();
                VecX g = VecX::Zero(positions.size());
                model.potential().add_gradient_hessian(
                    positions, 1.0, g, pattern,
                    {H.valuePtr(), static_cast<std::size_t>(H.nonZeros())},
                    to_projection(projection));
                return sparse_matrix(H, full);
            },
            py::arg("x") = py::none(), py::arg("projection") = "none", py::arg("full") = true,
            (std::string(
                 "d2V/dx2 on the free DOFs (k x k, in the order of free_dofs).\n\nArgs:\n") +
             X_ARG +
             "    projection: 'none' (exact), 'clamp' or 'abs': each element's d2psi_dF2 "
             "projected.\n"
             "    full: True gives the full symmetric matrix, False its upper triangle (as "
             "stored).\n\n"
             "Returns:\n"
             "    scipy.sparse.csc_matrix; without SciPy, the CSC arrays (data, indices, indptr).")
                .c_str())
        .def(
            "energy_densities",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                return vector_copy(mv.owner->simulation().model().elastic().energy_densities(
                    positions_or_current(*mv.owner, x, storage)));
            },
            py::arg("x") = py::none(),
            (std::string("(m,) energy density psi of each tet (J/m^3).\n\nArgs:\n") + X_ARG)
                .c_str())
        .def(
            "stresses",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                return mat3_list(mv.owner->simulation().model().elastic().stresses(
                    positions_or_current(*mv.owner, x, storage)));
            },
            py::arg("x") = py::none(),
            (std::string("(m, 3, 3) first Piola-Kirchhoff stress of each tet (Pa).\n\nArgs:\n") +
             X_ARG)
                .c_str())
        .def(
            "deformation_gradients",
            [](const ModelView& mv, const py::handle& x) {
                VecX storage;
                return mat3_list(mv.owner->simulation().model().elastic().deformation_gradients(
                    positions_or_current(*mv.owner, x, storage)));
            },
            py::arg("x") = py::none(),
            (std::string("(m, 3, 3) deformation gradient F = Ds Dm^-1 of each tet.\n\nArgs:\n") +
             X_ARG)
                .c_str())
        .def(
            "kinetic_energy",
            [](const ModelView& mv, const py::handle& v) {
                VecX storage;
                const VecX& velocities =
                    v.is_none() ? mv.owner->v()
                                : (storage = to_dofs(v, mv.owner->v().size() / 3, "v"));
                return mv.owner->simulation().model().mass().kinetic_energy(velocities);
            },
            py::arg("v") = py::none(), "1/2 v^T M v (J); v defaults to the current velocities.")
        .def("__repr__", [](const ModelView& mv) {
            const simulation::Model& model = mv.owner->simulation().model();
            return fmt::format("<sinew.Model: {} vertices, {} tets, {} free DOFs>",
                               model.mesh().num_vertices(), model.mesh().num_tets(),
                               model.dofs().num_free());
        });
}

}  // namespace sinew::python
