#pragma once
/// @file
/// The objects behind the Python classes Scene and Simulation. They add to the library's
/// types only what Python needs: the JSON a scene came from (to rebuild it with new boundary
/// conditions, to give it back as a dict) and position/velocity arrays whose address never
/// changes (the library's integrators replace the state's vectors at every step, so a NumPy
/// view of State::q itself would dangle).

#include <sinew/scene/scene.hpp>
#include <sinew/simulation/simulation.hpp>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

namespace sinew::python {

/// A validated scene and the JSON document it was made from.
struct SceneHandle {
    scene::Scene scene;
    nlohmann::json document;  ///< as given, before defaults were filled in
};

/// Reads, validates and converts; `source` names the document in messages and anchors
/// relative mesh paths ("" → the working directory).
SceneHandle make_scene(nlohmann::json document, const std::filesystem::path& source);

/// JSON of a Python value (dicts with str keys, lists, tuples, str, bool, int, float, None;
/// NumPy arrays and scalars through tolist()). Throws SceneError naming `path` (a JSON
/// pointer, e.g. "/fixed") for anything else.
nlohmann::json to_scene_json(const pybind11::handle& value, const std::string& path);

/// A Simulation plus the arrays Python reads and writes.
///
/// Invariant: whenever Python code runs, q() and v() hold the state. Before the library reads
/// the state, push() copies them in; after it changes the state, pull() copies it out. Both are
/// plain copies of 3#V doubles, nothing next to a step's cost.
class SimulationHandle {
public:
    /// Builds the model and integrator of `scene`. Throws SceneError naming the scene file.
    explicit SimulationHandle(SceneHandle scene);

    const SceneHandle& scene() const { return m_scene; }
    /// The library's simulation; call push() before using its state.
    simulation::Simulation& simulation() { return *m_simulation; }
    /// Shared ownership, for objects that must outlive a rebuild (objectives, views).
    const std::shared_ptr<simulation::Simulation>& shared() const { return m_simulation; }

    /// 3#V positions and velocities seen by Python; their addresses never change.
    VecX& q() { return m_q; }
    VecX& v() { return m_v; }
    /// Copies q(), v() into the simulation's state.
    void push();
    /// Copies the simulation's state into q(), v().
    void pull();

    /// Steps taken in all, across rebuilds.
    int steps_taken() const { return m_step_offset + m_simulation->steps_taken(); }
    /// Steps taken before the last rebuild.
    int step_offset() const { return m_step_offset; }
    /// Stats rows of the steps before the last rebuild ("step" already counted in all).
    const std::vector<std::vector<std::string>>& earlier_rows() const { return m_earlier_rows; }

    /// Notes a handle id given to Python, so that ids stay unique across rebuilds.
    void note_handle_id(int id) { m_max_handle_id = std::max(m_max_handle_id, id); }

    /// The load scale last set (gravity and nodal forces), carried over by rebuild().
    double load_scale() const { return m_load_scale; }
    void set_load_scale(double scale);

    /// Replaces the simulation by one built from `scene` (new boundary conditions), keeping
    /// the state, the time, the step count and stats, the nodal forces, the spring handles
    /// (with their ids) and the load scale. On an exception nothing changes.
    void rebuild(SceneHandle scene);

private:
    SceneHandle m_scene;
    std::shared_ptr<simulation::Simulation> m_simulation;
    VecX m_q;
    VecX m_v;
    int m_step_offset = 0;
    std::vector<std::vector<std::string>> m_earlier_rows;
    double m_load_scale = 1.0;
    int m_max_handle_id = -1;
};

/// Python's Model, SpringHandles and NodalForces: views of a simulation's model that look the
/// model up on every access, so they stay valid when set_boundary_conditions() rebuilds it.
/// Each keeps its Simulation's Python object alive (pybind11 keep_alive).
struct ModelView {
    SimulationHandle* owner;
};
struct SpringHandlesView {
    SimulationHandle* owner;
};
struct NodalForcesView {
    SimulationHandle* owner;
};

/// The rows of a stats table (StatsTable::rows(), or its CSV read back where that is missing).
std::vector<std::vector<std::string>> stats_rows(const output::StatsTable& table);

}  // namespace sinew::python
