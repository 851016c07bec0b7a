#pragma once
/// @file
/// The driver: scene → model → integrator loop → writers, with progress. Thin by design; the
/// physics lives in the modules it wires together.
///
/// Example:
///     auto scene = sinew::scene::load_scene("examples/01_cantilever/scene.json");
///     sinew::simulation::Simulation sim(scene);
///     sim.step();                                   // one time step
///     RunSummary summary = sim.run({.output_directory = "out"});   // the rest, with outputs

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>

#include <sinew/common/parallel.hpp>
#include <sinew/output/point_cache.hpp>
#include <sinew/output/stats_table.hpp>
#include <sinew/simulation/display_mesh.hpp>
#include <sinew/simulation/failure_diagnostic.hpp>
#include <sinew/simulation/model.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::simulation {

/// Where a run is, for progress displays.
struct Progress {
    int frame = 0;          ///< frames written so far (including frame 0)
    int num_frames = 0;
    int step = 0;
    int num_steps = 0;
    double elapsed_seconds = 0;
};

/// One process's share of each .vtu frame when a scene writes its frames as pieces
/// (output.distributed_frames = "pieces", docs/distributed.md): piece `index` of `count`, the
/// given elements with the points they use.
struct FramePiece {
    int index = 0;  ///< this piece, 0 … count − 1 (the rank); the `rank` cell array
    int count = 1;  ///< pieces per frame (the ranks)
    std::vector<int> elements;  ///< the piece's elements, increasing (empty: every element)
    /// Called by every piece's process once its piece of a frame is written, before the
    /// .pvtu naming all pieces is: waits until all are written (a barrier across the ranks),
    /// so a .pvtu never names a missing piece. Null on one process.
    std::function<void()> wait_for_pieces;
};

/// How the processes of a distributed run gather what each computes on its own elements when
/// the model keeps only those (Model's ChooseElements): a whole frame's cell fields, a
/// failed step's diagnosis, and the state, which each process holds on its elements'
/// vertices alone. Every process calls them, so they may communicate.
struct ElementExchange {
    /// `local` holds `components` values per element of this process's Model::elastic_elements(),
    /// in that order. Returns, on the process that writes the whole frame, every element's
    /// values in mesh order; elsewhere, nothing.
    std::function<std::vector<double>(std::span<const double> local, int components)> gather_elements;
    /// `values` holds `components` values per vertex of the mesh, current on the vertices this
    /// process holds. Returns, on the process that writes the whole frame, every vertex's values
    /// from the process that owns it; elsewhere, nothing. Null: every process holds every vertex.
    std::function<std::vector<double>(std::span<const double> values, int components)> gather_vertices;
};

struct RunOptions {
    /// Overrides the scene's output directory when set.
    std::optional<std::filesystem::path> output_directory;
    /// Runs at most this many steps (tests, previews); the scene's duration otherwise.
    std::optional<int> max_steps;
    bool write_outputs = true;
    /// With write_outputs false: still write this process's piece of each frame when the
    /// scene writes pieces (the other ranks of a distributed run; set_frame_piece).
    bool write_frame_piece = false;
    /// Called after every frame.
    std::function<void(const Progress&)> on_frame;
    /// Polled after every step: when it returns true (a signal handler's flag), the run writes
    /// a checkpoint and stops with summary.interrupted set.
    std::function<bool()> should_stop;
    /// In a distributed run, where every process steps the same state: true on every process
    /// when `local` is true on any (Session::any_rank), so that a stop seen by one process (its
    /// signal, its clock past time.max_wall_seconds) stops all of them after the same step.
    /// Collective. Null: one process.
    std::function<bool(bool local)> any_process;
};

struct RunSummary {
    int steps = 0;
    int frames = 0;
    double simulated_time = 0;
    double wall_seconds = 0;
    double steps_per_second = 0;
    double mean_iterations = 0;   ///< Newton (or gradient) iterations per step
    int max_iterations = 0;
    int total_backtracks = 0;
    int not_converged_steps = 0;
    /// The run stopped on a step that failed: it diverged, or (with time.on_not_converged =
    /// "stop") did not converge even at the deepest split. The state is the last good one,
    /// written as `checkpoint`.
    bool diverged = false;
    int diverged_at_step = -1;
    std::string message;           ///< why it stopped
    /// The elements at the positions where the failed step's solve gave up (set with diverged).
    std::optional<FailureDiagnostic> failure;
    bool out_of_time = false;      ///< stopped by time.max_wall_seconds, after a checkpoint
    bool interrupted = false;      ///< stopped by RunOptions::should_stop, after a checkpoint
    std::filesystem::path checkpoint;  ///< the last checkpoint written ("" when none)
    std::filesystem::path output_directory;
};

class Simulation {
public:
    /// Builds the model and the integrator. Throws on bad scene content (SceneError with path).
    /// @param processes  how several processes build the model together (Model's constructor;
    ///        the ranks of a distributed run: BodySplit::across_ranks); empty: this process
    ///        alone, the whole body
    explicit Simulation(const scene::Scene& scene, const AcrossProcesses& processes = {});

    const scene::Scene& scene() const { return m_scene; }
    Model& model() { return *m_model; }
    const Model& model() const { return *m_model; }
    /// The state. A process that holds some vertices alone (a rank of a distributed run,
    /// MechanicalSystem::held_free_dofs) has it current on those, NaN on the free DOFs of the
    /// others: whole_state() gathers it.
    const time_integration::State& state() const { return m_state; }
    time_integration::State& state() { return m_state; }
    /// The state with every vertex's entries: state() where this process holds them all;
    /// otherwise (ElementExchange::gather_vertices) gathered from their owners on the process
    /// that writes the whole frame, and empty elsewhere. Collective then.
    time_integration::State whole_state() const;
    time_integration::TimeIntegrator& integrator() { return *m_integrator; }
    /// Steps the scene's duration asks for.
    int num_steps() const { return m_num_steps; }
    int steps_per_frame() const { return m_steps_per_frame; }
    int steps_taken() const { return m_steps_taken; }
    /// Frames written so far: the last one is frame_(frames_written() − 1).
    int frames_written() const { return m_frames_written; }

    /// Advances one step of the scene's dt and records its stats row. A step that fails (or
    /// trips the scene's iteration or error limits) is redone as two half steps, recursively,
    /// up to time.max_splits times; the report then sums the substeps and says how many.
    time_integration::StepReport step();

    /// Runs the remaining steps, writing frames (frame 0 first) and stats as it goes.
    /// Stops early, with summary.diverged set, when a step diverges.
    RunSummary run(const RunOptions& options);

    /// Writes the current state as frame `index` into `directory` (vtu and/or obj per scene).
    /// With output.distributed_frames = "pieces": frame_NNNNN/piece_RRRR.vtu of this process's
    /// piece (set_frame_piece) and frame_NNNNN.pvtu naming every piece.
    void write_frame(const std::filesystem::path& directory, int index) { write_frame(directory, index, true); }

    /// The piece of each frame this process writes when the scene writes pieces; by default
    /// piece 0 of 1 with every element. `piece.elements` must be valid element indices.
    void set_frame_piece(FramePiece piece);
    const FramePiece& frame_piece() const { return m_piece; }
    /// Needed, before run(), by a model that keeps some elements only: how its frames' element
    /// fields, failure diagnoses and state are made whole. Its process's piece, if the scene
    /// writes pieces, must be those elements.
    void set_element_exchange(ElementExchange exchange) { m_exchange = std::move(exchange); }

    /// The stats collected so far, one row per step.
    const output::StatsTable& stats() const { return m_stats; }

    /// Writes everything needed to continue this run (simulation/checkpoint.hpp) to `path`.
    /// Where the processes hold some vertices each, every one calls it (it gathers the state
    /// and the integrator's history), and the one that writes the whole frame writes it.
    void save_checkpoint(const std::filesystem::path& path) const;
    /// Continues from a checkpoint of the same scene: state, step and frame counters, .pvd
    /// entries, stats rows, spring handles and the integrator's history are restored, so that
    /// run() reaches the bit-identical state of an uninterrupted run. `output_directory` holds
    /// the interrupted run's files (its point caches are reloaded and cut to the checkpoint).
    /// Throws InputError when the checkpoint is unreadable or belongs to another scene.
    void resume(const std::filesystem::path& checkpoint, const std::filesystem::path& output_directory);
    /// Steps advance `system` instead of the model's own view (the distributed path's rank-local
    /// potential, docs/distributed.md), and the stats take its terms' energies; it must describe
    /// the same body with the same terms and outlive the simulation's use of it. Null restores
    /// the model's view.
    void use_system(const time_integration::MechanicalSystem* system) { m_system_override = system; }

    /// The embedded display mesh (output.display), or nullptr.
    const DisplayMesh* display() const { return m_display.get(); }

private:
    /// ½ vᵀMv of the state, on every process (collective where the stepped system is a part).
    double kinetic_energy() const;
    void record_stats(const time_integration::StepReport& report);
    /// everything false: only this process's frame piece (pieces scenes), or its part in
    /// gathering the whole frame's element fields (a model that keeps some elements only).
    void write_frame(const std::filesystem::path& directory, int index, bool everything);
    /// x (3#V) with every vertex's entries from its owner, on the writing process (empty on the
    /// others) where the processes hold some vertices each (collective then); x elsewhere.
    VecX whole_vector(const VecX& x) const;
    /// The diagnosis of the elements at q, on the process writing the summary (collective
    /// when the model keeps some elements only).
    FailureDiagnostic diagnose(const VecX& q) const;
    /// One step of size h from `before` (the current state: the caller's copy, which a failed
    /// step returns to; one copy for the whole recursion, not one per call), split
    /// recursively while it fails (depth: splits so far).
    time_integration::StepReport advance(double h, int depth, const time_integration::State& before);

    scene::Scene m_scene;
    std::unique_ptr<ThreadLimit> m_threads;
    std::unique_ptr<Model> m_model;
    std::unique_ptr<time_integration::TimeIntegrator> m_integrator;
    const time_integration::MechanicalSystem* m_system_override = nullptr;
    time_integration::State m_state;
    int m_num_steps = 0;
    int m_steps_per_frame = 1;
    int m_steps_taken = 0;
    output::StatsTable m_stats;
    std::vector<std::pair<double, std::string>> m_frames;  // for the .pvd
    int m_frames_written = 0;                               // frames 0 … m_frames_written − 1 done
    std::unique_ptr<DisplayMesh> m_display;
    FramePiece m_piece;  // output.distributed_frames = "pieces"
    ElementExchange m_exchange;  // a model that keeps some elements only
    output::PointCache m_surface_cache;  // output.pc2: the boundary surface per frame
    output::PointCache m_display_cache;  // and the display mesh
    std::vector<int> m_surface_vertices; // the boundary vertices, in surface_NNNNN.obj's order
};

}  // namespace sinew::simulation
