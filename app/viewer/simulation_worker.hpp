#pragma once
/// @file
/// The viewer's simulation thread. It owns the Simulation: it steps while playing, applies the
/// UI's commands between steps, and publishes snapshots of the state. The UI thread never
/// touches the Simulation, so drawing never waits for a step and nothing is shared unguarded:
///
///  - commands go UI → worker through a mutex-protected queue (send());
///  - snapshots go worker → UI through a double buffer: the worker fills the back snapshot
///    without a lock (the UI never reads it) and swaps it to the front under the mutex; the UI
///    copies the front under the same mutex (latest()).
///
///     SimulationWorker worker(scene);
///     worker.send({.kind = Command::PLAY});
///     Snapshot s;
///     if (worker.latest(s)) draw(s.q);

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::app {

/// A request of the UI, applied by the worker between two steps.
struct Command {
    enum Kind {
        PLAY,
        PAUSE,
        STEP,         ///< one step (when paused)
        RESET,        ///< rebuild from the (edited) scene, back to the rest state
        ATTACH,       ///< grab `vertex` with a spring of `stiffness` to `target`
        MOVE,         ///< move the grabbed vertex's target
        RELEASE,      ///< let go
        SET_PARAMETERS,  ///< new dt, integrator, linear solver, Young's modulus: rebuild, keeping the state
    };
    Kind kind = PLAY;
    int vertex = -1;
    Vec3 target = Vec3::Zero();
    double stiffness = 0;
    double dt = 0;
    std::string integrator;
    std::string linear_solver;  ///< Newton's linear solver ("": leave it)
    double youngs_modulus = 0;  ///< 0: leave the materials as they are
};

/// What the UI draws: the state after some step, and the recent energies.
struct Snapshot {
    std::uint64_t version = 0;  ///< increases with every publication
    VecX q;                     ///< positions, interleaved (3 #V)
    int steps = 0;              ///< steps since the last (re)start from rest
    double t = 0;
    bool playing = false;
    int grabbed_vertex = -1;    ///< -1: none
    Vec3 target = Vec3::Zero(); ///< the grabbed vertex's spring target
    std::vector<std::string> term_names;      ///< "kinetic", then the potential's terms
    std::vector<std::vector<float>> history;  ///< per term, its values over the last steps
    double step_seconds = 0;    ///< wall time of the last step
    std::string message;        ///< the last rebuild's note or a failed step's reason
};

class SimulationWorker {
public:
    /// Builds the Simulation (in the calling thread, so scene errors throw here) and starts
    /// the thread, paused or playing.
    SimulationWorker(const scene::Scene& scene, bool playing);
    /// Stops the thread after its current step and joins it.
    ~SimulationWorker();
    SimulationWorker(const SimulationWorker&) = delete;
    SimulationWorker& operator=(const SimulationWorker&) = delete;

    /// Queues a command; it is applied before the next step.
    void send(const Command& command);
    /// Copies the newest snapshot into `out` when it is newer than `out`; returns whether it was.
    bool latest(Snapshot& out) const;
    /// #F×3 boundary triangles of the body (the same through every rebuild: same mesh).
    const Triangles& boundary() const { return m_boundary; }
private:
    void loop();
    /// One step of the simulation, its energies appended to the history.
    void step();
    void publish();
    void rebuild(bool keep_state);
    void apply(const Command& command);

    // The Simulation and what goes with it: the worker thread's only (after the constructor).
    struct State;
    std::unique_ptr<State> m_state;

    mutable std::mutex m_queue_mutex;
    mutable std::condition_variable m_queue_changed;
    std::deque<Command> m_queue;
    bool m_quit = false;

    mutable std::mutex m_snapshot_mutex;
    mutable std::condition_variable m_published;
    Snapshot m_snapshots[2];
    int m_front = 0;

    Triangles m_boundary;  // written by the constructor only
    std::thread m_thread;
};

}  // namespace sinew::app
