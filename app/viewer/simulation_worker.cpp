#include "simulation_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/fem/mass_matrix.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::app {
namespace {

constexpr std::size_t HISTORY = 600;  // steps the energy plot shows

}  // namespace

struct SimulationWorker::State {
    scene::Scene scene;  // as edited by SET_PARAMETERS
    std::unique_ptr<simulation::Simulation> sim;
    bool playing = false;
    int steps = 0;
    int handle = -1;  // the grab's SpringHandles id, -1: none
    int grabbed_vertex = -1;
    Vec3 target = Vec3::Zero();
    double stiffness = 0;
    std::vector<std::string> term_names;
    std::vector<std::vector<float>> history;
    double step_seconds = 0;
    std::string message;
};

SimulationWorker::SimulationWorker(const scene::Scene& scene, bool playing) : m_state(std::make_unique<State>())
{
    m_state->scene = scene;
    // A user dragging the body wants it to keep moving: an unconverged step shows its last
    // iterate (and the stats count it) instead of pausing the session.
    m_state->scene.time.on_not_converged = "continue";
    m_state->playing = playing;
    rebuild(false);
    m_boundary = m_state->sim->model().boundary();
    publish();
    m_thread = std::thread([this] { loop(); });
}

SimulationWorker::~SimulationWorker()
{
    {
        const std::lock_guard lock(m_queue_mutex);
        m_quit = true;
    }
    m_queue_changed.notify_all();
    m_thread.join();
}

void SimulationWorker::send(const Command& command)
{
    {
        const std::lock_guard lock(m_queue_mutex);
        m_queue.push_back(command);
    }
    m_queue_changed.notify_all();
}

bool SimulationWorker::latest(Snapshot& out) const
{
    const std::lock_guard lock(m_snapshot_mutex);
    const Snapshot& front = m_snapshots[m_front];
    if (front.version <= out.version) return false;
    out = front;
    return true;
}

void SimulationWorker::loop()
{
    using Clock = std::chrono::steady_clock;
    // Playing paces the steps to real time: step k + 1 starts no earlier than dt after step k.
    Clock::time_point next_step = Clock::now();
    for (;;) {
        std::deque<Command> commands;
        {
            std::unique_lock lock(m_queue_mutex);
            auto woken = [&] { return m_quit || !m_queue.empty(); };
            if (m_state->playing)
                m_queue_changed.wait_until(lock, next_step, woken);
            else
                m_queue_changed.wait(lock, woken);
            if (m_quit) return;
            commands.swap(m_queue);
        }
        bool step_once = false;
        for (const Command& c : commands) {
            if (c.kind == Command::STEP) step_once = true;
            if (c.kind == Command::PLAY) next_step = Clock::now();
            try {
                apply(c);
            } catch (const std::exception& e) {
                m_state->message = e.what();
                m_state->playing = false;
            }
        }
        const Clock::time_point start = Clock::now();
        if (step_once || (m_state->playing && start >= next_step)) {
            next_step = std::max(next_step, start - std::chrono::milliseconds(100)) +
                        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m_state->scene.time.dt));
            step();
        } else if (commands.empty()) {
            continue;
        }
        publish();
    }
}

void SimulationWorker::step()
{
    State& s = *m_state;
    const auto start = std::chrono::steady_clock::now();
    try {
        const time_integration::StepReport report = s.sim->step();
        ++s.steps;
        if (report.status == time_integration::StepStatus::DIVERGED) {
            s.message = fmt::format("step {} failed: {}; paused (lower dt, or reset)", s.steps, report.message);
            s.playing = false;
        }
    } catch (const std::exception& e) {
        s.message = fmt::format("step {} failed: {}", s.steps + 1, e.what());
        s.playing = false;
    }
    s.step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const simulation::Model& model = s.sim->model();
    const time_integration::State& state = s.sim->state();
    std::vector<double> values = {model.mass().kinetic_energy(state.v)};
    for (const auto& term : model.potential().terms()) values.push_back(term->value(state.q));
    for (std::size_t i = 0; i < values.size() && i < s.history.size(); ++i) {
        auto& h = s.history[i];
        if (h.size() == HISTORY) h.erase(h.begin());
        h.push_back(static_cast<float>(values[i]));
    }
}

void SimulationWorker::publish()
{
    const State& s = *m_state;
    // The back snapshot is the worker's alone: fill it without the lock, then swap.
    Snapshot& back = m_snapshots[1 - m_front];
    back.version = m_snapshots[m_front].version + 1;
    back.q = s.sim->state().q;
    back.steps = s.steps;
    back.t = s.sim->state().t;
    back.playing = s.playing;
    back.grabbed_vertex = s.grabbed_vertex;
    back.target = s.target;
    back.term_names = s.term_names;
    back.history = s.history;
    back.step_seconds = s.step_seconds;
    back.message = s.message;
    {
        const std::lock_guard lock(m_snapshot_mutex);
        m_front = 1 - m_front;
    }
}

void SimulationWorker::rebuild(bool keep_state)
{
    State& s = *m_state;
    std::optional<time_integration::State> kept;
    if (keep_state && s.sim) kept = s.sim->state();
    auto sim = std::make_unique<simulation::Simulation>(s.scene);
    if (kept) {
        // Same mesh, same DOF layout: positions, velocities and time carry over. The
        // integrator's history (BDF2's previous step, Newmark's acceleration) starts afresh.
        sim->state() = *kept;
    } else {
        s.steps = 0;
        s.grabbed_vertex = -1;
    }
    s.sim = std::move(sim);
    s.handle = -1;
    if (s.grabbed_vertex >= 0) s.handle = s.sim->model().handles().attach(s.grabbed_vertex, s.target, s.stiffness);
    s.term_names = {"kinetic"};
    for (const auto& term : s.sim->model().potential().terms()) s.term_names.emplace_back(term->name());
    if (!keep_state || s.history.size() != s.term_names.size()) s.history.assign(s.term_names.size(), {});
}

void SimulationWorker::apply(const Command& c)
{
    State& s = *m_state;
    switch (c.kind) {
    case Command::PLAY: s.playing = true; break;
    case Command::PAUSE:
    case Command::STEP: s.playing = false; break;
    case Command::RESET:
        s.message.clear();
        rebuild(false);
        break;
    case Command::ATTACH:
        if (s.handle >= 0) s.sim->model().handles().release(s.handle);
        s.grabbed_vertex = c.vertex;
        s.target = c.target;
        s.stiffness = c.stiffness;
        s.handle = s.sim->model().handles().attach(c.vertex, c.target, c.stiffness);
        break;
    case Command::MOVE:
        if (s.handle < 0) break;
        s.target = c.target;
        s.sim->model().handles().move(s.handle, c.target);
        break;
    case Command::RELEASE:
        if (s.handle >= 0) s.sim->model().handles().release(s.handle);
        s.handle = -1;
        s.grabbed_vertex = -1;
        break;
    case Command::SET_PARAMETERS: {
        scene::Scene edited = s.scene;
        if (c.dt > 0) edited.time.dt = c.dt;
        if (!c.integrator.empty()) edited.time.integrator = c.integrator;
        if (!c.linear_solver.empty()) edited.integrator_options.optimizer.linear_solver = c.linear_solver;
        if (c.youngs_modulus > 0)
            for (scene::MaterialAssignment& m : edited.materials)
                if (m.youngs_modulus && m.youngs_modulus->kind == scene::ScalarField::Kind::CONSTANT)
                    m.youngs_modulus->value = c.youngs_modulus;
        const scene::Scene previous = s.scene;
        s.scene = edited;
        try {
            rebuild(true);
        } catch (...) {
            s.scene = previous;
            throw;
        }
        s.message = fmt::format("rebuilt: {} with {}, dt {:g} s (state kept)", s.scene.time.integrator,
                                s.scene.integrator_options.optimizer.linear_solver, s.scene.time.dt);
        break;
    }
    }
}

}  // namespace sinew::app
