#include "commands.hpp"
#include "ensemble_launch.hpp"
#include "run_pictures.hpp"

#include <cctype>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/mesh/mesh_statistics.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/read_surface.hpp>
#include <sinew/mesh/tetrahedralize.hpp>
#include <sinew/mesh/validate_mesh.hpp>
#include <sinew/mesh/write_medit.hpp>
#include <sinew/mesh/write_msh.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/optimization/linear_solver.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/scene/scene_spec.hpp>
#include <sinew/simulation/simulation.hpp>
#ifdef SINEW_HAVE_PETSC
#include <sinew/distributed/distributed_system.hpp>
#include <sinew/distributed/frame_pieces.hpp>
#include <sinew/distributed/session.hpp>
#endif

namespace sinew::app {
namespace {

std::string clock_time(double seconds)
{
    const long s = std::lround(seconds);
    return s >= 3600 ? fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60)
                     : fmt::format("{}:{:02d}", s / 60, s % 60);
}

/// Runs `build` (which builds the model of the scene at `scene_path`), naming the scene file in
/// its SceneErrors: the model's checks (a selector that selects nothing, a missing region, bad
/// material parameters) know the JSON path but not the file, unlike load_scene()'s.
/// `build` returns a prvalue, so the object is built in place and never moved (Model's
/// callbacks capture `this`).
template <typename Build>
auto naming_scene_file(const std::filesystem::path& scene_path, Build&& build)
{
    try {
        return build();
    } catch (const SceneError& e) {
        throw e.with_source(scene_path.string());
    }
}

/// The signal that asked the run to stop (0: none). Set by the handler, read at step boundaries:
/// the handler does nothing else, because almost nothing is safe inside one.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) { g_stop_signal = signal; }

std::string lower_extension(const std::filesystem::path& path)
{
    std::string extension = path.extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return extension;
}

/// Writes a tet mesh as .msh (Gmsh 2.2), .mesh (MEDIT) or .vtu, by extension.
void write_mesh_file(const std::filesystem::path& path, const mesh::TetMesh& mesh)
{
    const std::string extension = lower_extension(path);
    if (extension == ".msh") {
        mesh::write_msh(path, mesh);
    } else if (extension == ".mesh") {
        mesh::write_medit(path, mesh);
    } else if (extension == ".vtu") {
        std::vector<output::Field> cell_fields;
        for (const auto& [name, values] : mesh.cell_data)
            if (name != "region") cell_fields.push_back({name, 1, std::vector<double>(values.data(), values.data() + values.size())});
        std::vector<output::IntField> int_fields = {
            {"region", std::vector<int>(mesh.region.data(), mesh.region.data() + mesh.region.size())}};
        output::write_vtu(path, mesh.X, mesh.T, {}, cell_fields, int_fields);
    } else {
        throw Error(fmt::format("{}: cannot write '{}' files; the output must end in .msh (Gmsh 2.2), .mesh "
                                "(MEDIT) or .vtu (VTK)", path.string(), extension));
    }
}

/// What a "continue with" hint puts before `sinew run`: the launcher, for a run on several ranks.
std::string relaunch_prefix(int ranks) { return ranks > 1 ? fmt::format("mpirun -n {} ", ranks) : std::string(); }

#ifdef SINEW_HAVE_PETSC
/// A distributed run's session, which outlives run_command until end_distributed_session():
/// an error thrown while the ranks set up together (a malformed mesh, a bad scene) is printed
/// by main() on every rank while MPI still runs, and only then do the ranks finalize together.
/// Finalized before printing, the first rank to exit with an error status could make mpirun
/// end the job before the others had printed theirs.
std::unique_ptr<distributed::Session>& distributed_session()
{
    static std::unique_ptr<distributed::Session> session;
    return session;
}
#endif

}  // namespace

void end_distributed_session()
{
#ifdef SINEW_HAVE_PETSC
    distributed_session().reset();
#endif
}

int run_command(const RunArguments& arguments)
{
    if (arguments.quiet) set_log_level(LogLevel::WARNING);
    scene::Scene scene = scene::load_scene(arguments.scene);
    if (arguments.threads) scene.threads = *arguments.threads;
    if (arguments.checkpoint_every) scene.output.checkpoint_every = *arguments.checkpoint_every;
    // Several ranks, or a scene that asks for PETSc's solver: the distributed path
    // (docs/distributed.md). A plain run never initializes MPI.
    const int ranks = launched_ranks();
    const bool distributed = ranks > 1 || scene.integrator_options.optimizer.linear_solver == "petsc";
#ifdef SINEW_HAVE_PETSC
    if (!distributed && !arguments.petsc_options.empty())
        fail("--petsc-options applies to the distributed path only: run under mpirun with several ranks, or "
             "set solver.linear_solver to \"petsc\" (docs/distributed.md)");
    std::unique_ptr<distributed::Session>& session = distributed_session();
    distributed::DistributedSettings distributed_settings;
    if (distributed) {
        session = std::make_unique<distributed::Session>(scene.petsc_options, arguments.petsc_options);
        if (session->rank() != 0) set_log_level(LogLevel::WARNING);
        try {
            distributed_settings = distributed::prepare_scene(scene, session->size());
        } catch (const SceneError& e) {
            throw e.with_source(arguments.scene.string());
        }
    }
#else
    if (distributed)
        fail("this sinew was built without PETSc, so it cannot run {}: configure with -DSINEW_WITH_PETSC=ON "
             "(Debian: petsc-dev openmpi-bin; docs/distributed.md)",
             ranks > 1 ? fmt::format("across {} MPI ranks", ranks) : std::string("solver.linear_solver = \"petsc\""));
    if (!arguments.petsc_options.empty()) fail("--petsc-options needs a build with PETSc (-DSINEW_WITH_PETSC=ON)");
#endif
#ifdef SINEW_HAVE_PETSC
    // On the distributed path rank 0 reads the mesh for all, and each rank's model keeps its own
    // elements only (BodySplit).
    std::unique_ptr<distributed::BodySplit> split;
    simulation::AcrossProcesses processes;
    if (session) {
        split = std::make_unique<distributed::BodySplit>(*session, scene.partitioner);
        processes = split->across_ranks();
    }
#else
    const simulation::AcrossProcesses processes;
#endif
    simulation::Simulation simulation =
        naming_scene_file(arguments.scene, [&] { return simulation::Simulation(scene, processes); });
#ifdef SINEW_HAVE_PETSC
    std::unique_ptr<distributed::DistributedSystem> body;
    if (session) {
        body = std::make_unique<distributed::DistributedSystem>(*session, simulation.model(), *split,
                                                                distributed_settings);
        simulation.use_system(&body->system());
        simulation.set_frame_piece(distributed::frame_piece(*session, *body));
        simulation.set_element_exchange(body->element_exchange());
        // Only whole frames need the whole mesh's elements, on rank 0, which writes them; every
        // other rank, and rank 0 too where the frames are pieces, keeps its own elements alone,
        // in the mesh and the partition.
        const scene::OutputSettings& out = scene.output;
        const bool whole_frames = (out.vtu && out.distributed_frames != "pieces") || out.msh || out.medit;
        if (session->rank() != 0 || !whole_frames) simulation.model().keep_mesh_elements_of_elastic();
        split->keep_partition_in_use();
    }
    const bool writes = !session || session->rank() == 0;
#else
    const bool writes = true;
#endif
    // From here on the ranks step together, and an error may strike one of them alone (a frame
    // rank 0 cannot write, a picture it cannot draw): that rank would unwind into PETSc's
    // finalization while the others wait in the step's next reduction, and the job would hang.
    // So on several ranks an error ends the whole job (Session::end_job) once it is printed.
    const auto step_and_report = [&]() -> int {
        std::optional<std::filesystem::path> output = arguments.output;
        if (arguments.resume) {
            if (!output) output = *arguments.resume;
            simulation.resume(*arguments.resume / "checkpoint.bin", *output);
            info("resuming {} at step {} (t = {} s) from {}", arguments.scene.string(), simulation.steps_taken(),
                 simulation.state().t, (*arguments.resume / "checkpoint.bin").string());
        }
        const simulation::Model& model = simulation.model();
        info("{}: {} vertices, {} tets, {} free DOFs; {} steps of {} s with {}", arguments.scene.string(),
             model.mesh().num_vertices(), model.num_tets(), model.dofs().num_free(), simulation.num_steps(),
             scene.time.dt, scene.time.integrator);

        // A live progress line only on a terminal; logs and pipes stay plain.
        const bool live = !arguments.quiet && writes && ::isatty(STDERR_FILENO);
        simulation::RunOptions options;
        options.output_directory = output;
        options.max_steps = arguments.max_steps;
        // Other ranks step along and write nothing; rank 0 has the whole state.
        options.write_outputs = writes;
        options.write_frame_piece = true;  // output.distributed_frames = "pieces": every rank its own
        // SIGINT (Ctrl-C) and SIGTERM stop the run at the next step boundary, after a checkpoint.
        // Under mpirun every rank gets the signal (mpirun sends SIGTERM to all), perhaps during
        // different steps: the ranks agree after each step (any_process), so all stop after the same one.
        g_stop_signal = 0;
        std::signal(SIGINT, request_stop);
        std::signal(SIGTERM, request_stop);
        int steps_here = 0;
        options.should_stop = [&] {
            if (arguments.interrupt_after_steps && ++steps_here == *arguments.interrupt_after_steps) std::raise(SIGINT);
            return g_stop_signal != 0;
        };
#ifdef SINEW_HAVE_PETSC
        if (session) options.any_process = [&session = *session](bool local) { return session.any_rank(local); };
#endif
        if (live)
            options.on_frame = [](const simulation::Progress& p) {
                const double rate = p.elapsed_seconds > 0 ? p.step / p.elapsed_seconds : 0;
                const double eta = rate > 0 ? (p.num_steps - p.step) / rate : 0;
                std::fprintf(stderr, "\r  frame %d/%d  step %d/%d  %.1f steps/s  ETA %s   ", p.frame, p.num_frames,
                             p.step, p.num_steps, rate, clock_time(eta).c_str());
                std::fflush(stderr);
            };
        // Pictures as the run goes: the renderer starts before the run, so a machine without
        // OpenGL fails at once, not after the simulation.
        std::unique_ptr<RunPictures> pictures;
        if (arguments.render || scene.output.render) {
            if (!scene.output.vtu)
                throw SceneError("/output/vtu", "rendering draws the .vtu frames: output.vtu must be true",
                                 arguments.scene.string());
            // Rank 0 holds the whole state and draws each frame once it is on disk: its own
            // frame_NNNNN.vtu, or the .pvtu of every rank's pieces (written after all of them).
            if (writes) {
                const double frame_dt = scene.time.frame_dt > 0 ? scene.time.frame_dt : scene.time.dt;
                pictures = std::make_unique<RunPictures>(scene.output.render.value_or(scene::OutputSettings::Render{}),
                                                         output.value_or(scene.output.directory), frame_dt,
                                                         scene.output.distributed_frames == "pieces");
                options.on_frame = [&, progress = options.on_frame](const simulation::Progress& p) {
                    pictures->frame_written(simulation.frames_written() - 1);
                    if (progress) progress(p);
                };
            }
        }
        const simulation::RunSummary summary = simulation.run(options);
        if (live) std::fprintf(stderr, "\n");
#ifdef SINEW_HAVE_PETSC
        if (body) {
            const std::string report = body->rank_report();
            info("distributed over {} rank{}:\n{}", session->size(), session->size() == 1 ? "" : "s", report);
        }
#endif
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        if (summary.interrupted) {
            // A rank that saw no signal itself stopped with the one that did.
            const int signal = g_stop_signal != 0 ? static_cast<int>(g_stop_signal) : SIGTERM;
            if (!writes) return EXIT_SIGNAL_BASE + signal;  // rank 0 says it, once
            std::fprintf(stderr,
                         "interrupted by %s at step %d (t = %.6g s): checkpoint written to %s\n"
                         "continue with: %ssinew run %s --resume %s\n",
                         g_stop_signal == 0 ? "a signal to another rank" : signal == SIGTERM ? "SIGTERM" : "SIGINT",
                         simulation.steps_taken(), simulation.state().t, summary.checkpoint.c_str(),
                         relaunch_prefix(ranks).c_str(), arguments.scene.c_str(), summary.output_directory.c_str());
            return EXIT_SIGNAL_BASE + signal;
        }

        const auto resume_hint = [&] {
            if (!summary.checkpoint.empty())
                std::fprintf(stderr, "the last good state (step %d, t = %.6g s) is in %s\n", simulation.steps_taken(),
                             simulation.state().t, summary.checkpoint.c_str());
        };
        if (summary.diverged) {
            if (!writes) return EXIT_DIVERGED;  // rank 0 says it, once
            std::fprintf(stderr, "error: %s\n", summary.message.c_str());
            if (summary.failure) std::fprintf(stderr, "%s", simulation::describe(*summary.failure).c_str());
            std::fprintf(stderr, "frames up to the last good state are in %s\n", summary.output_directory.c_str());
            resume_hint();
            return EXIT_DIVERGED;
        }
        if (summary.out_of_time) {
            if (!writes) return EXIT_OUT_OF_TIME;
            std::fprintf(stderr, "stopped at the wall-time budget (time.max_wall_seconds = %g s) after step %d\n",
                         scene.time.max_wall_seconds, simulation.steps_taken());
            resume_hint();
            std::fprintf(stderr, "continue with: %ssinew run %s --resume %s\n", relaunch_prefix(ranks).c_str(),
                         arguments.scene.c_str(), summary.output_directory.c_str());
            return EXIT_OUT_OF_TIME;
        }
        info("{} steps in {:.2f} s ({:.1f} steps/s), {:.2f} iterations per step (max {}), {} backtracks{}",
             summary.steps, summary.wall_seconds, summary.steps_per_second, summary.mean_iterations,
             summary.max_iterations, summary.total_backtracks,
             summary.not_converged_steps > 0 ? fmt::format(", {} steps not converged", summary.not_converged_steps) : "");
        info("results: {} ({} frames; open frames.pvd in ParaView)", summary.output_directory.string(), summary.frames);
        if (pictures) pictures->finish();
        return 0;
    };
#ifdef SINEW_HAVE_PETSC
    if (session && session->size() > 1) {
        try {
            return step_and_report();
        } catch (const std::exception& e) {
            session->end_job(e.what(), EXIT_BAD_INPUT);
        }
    }
#endif
    return step_and_report();
}

int validate_command(const std::filesystem::path& scene_path, bool print)
{
    const scene::Scene scene = scene::load_scene(scene_path);
    // Building the model resolves the mesh, the selectors and the material parameters too.
    const simulation::Model model = naming_scene_file(scene_path, [&] { return simulation::Model(scene); });
    if (print) {
        std::printf("%s\n", scene::complete_scene_json(scene::read_json_file(scene_path)).dump(2).c_str());
        return 0;
    }
    std::printf("%s: valid (%d vertices, %d tets, %d free DOFs, %zu material%s)\n", scene_path.c_str(),
                model.mesh().num_vertices(), model.mesh().num_tets(), model.dofs().num_free(),
                scene.materials.size(), scene.materials.size() == 1 ? "" : "s");
    return 0;
}

int info_command(const std::filesystem::path& mesh_path)
{
    const mesh::TetMesh mesh = mesh::read_mesh(mesh_path);
    const mesh::MeshStatistics s = mesh::mesh_statistics(mesh);
    std::string out = fmt::format("{}\n  vertices        {}{}\n  tets            {}\n  boundary faces  {}\n",
                                  mesh_path.string(), s.num_vertices,
                                  s.num_unused_vertices ? fmt::format(" ({} used by no tet)", s.num_unused_vertices) : "",
                                  s.num_tets, s.num_boundary_faces);
    out += fmt::format("  bounding box    [{:.6g}, {:.6g}, {:.6g}] – [{:.6g}, {:.6g}, {:.6g}]\n", s.bbox_min.x(),
                       s.bbox_min.y(), s.bbox_min.z(), s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z());
    out += fmt::format("  volume          {:.6g} (tets: min {:.3g}, mean {:.3g}, max {:.3g})\n", s.total_volume,
                       s.min_volume, s.mean_volume, s.max_volume);
    out += fmt::format("  quality         min {:.3f}, mean {:.3f} (mean ratio: 1 = regular tet)\n", s.min_quality,
                       s.mean_quality);
    out += "  regions\n";
    for (const mesh::RegionCount& r : s.regions)
        out += fmt::format("    {:>6}  {:>9} tets{}\n", r.tag, r.num_tets, r.name.empty() ? "" : "  " + r.name);
    std::printf("%s", out.c_str());
    return 0;
}

int tetrahedralize_command(const TetrahedralizeArguments& arguments)
{
    if (!mesh::is_surface_file(arguments.input))
        throw InputError(arguments.input, 0, "not a surface file: expected .obj, .off, .stl or .ply");
    mesh::SurfaceReadOptions read;
    read.weld_tolerance = arguments.weld_tolerance;
    const mesh::SurfaceMesh surface = mesh::read_surface(arguments.input, read);
    mesh::TetrahedralizeOptions options;
    options.max_radius_edge_ratio = arguments.max_radius_edge_ratio;
    options.min_dihedral_degrees = arguments.min_dihedral_degrees;
    options.max_volume = arguments.max_volume;
    options.preserve_surface = arguments.preserve_surface;
    mesh::TetMesh mesh = mesh::tetrahedralize(surface, options, arguments.input);
    mesh::validate_mesh(mesh, arguments.input);
    write_mesh_file(arguments.output, mesh);
    std::printf("%s: %d triangles, %d vertices after welding -> %s: %d tets on %d vertices (TetGen -%s)\n",
                arguments.input.c_str(), surface.num_triangles(), surface.num_vertices(), arguments.output.c_str(),
                mesh.num_tets(), mesh.num_vertices(), options.switches().c_str());
    return 0;
}

int convert_command(const ConvertArguments& arguments)
{
    mesh::ReadOptions options;
    options.corner_tets = arguments.corner_tets;
    options.region_array = arguments.region_array;
    const mesh::TetMesh mesh = mesh::read_mesh(arguments.input, options);
    write_mesh_file(arguments.output, mesh);
    std::printf("%s -> %s: %d vertices, %d tets\n", arguments.input.c_str(), arguments.output.c_str(),
                mesh.num_vertices(), mesh.num_tets());
    return 0;
}

int list_command()
{
    std::printf("materials:\n");
    for (const std::string& name : materials::available_materials()) {
        const auto material = materials::make_material(name);
        std::string parameters;
        for (std::string_view p : material->parameter_names()) parameters += (parameters.empty() ? "" : ", ") + std::string(p);
        std::printf("  %-24s %s  [%s]\n", name.c_str(), std::string(material->description()).c_str(), parameters.c_str());
    }
    std::printf("integrators:\n");
    for (const std::string& name : time_integration::available_integrators()) std::printf("  %s\n", name.c_str());
    std::printf("linear solvers:\n");
    for (const std::string& name : optimization::available_linear_solvers()) std::printf("  %s\n", name.c_str());
    std::printf("mesh formats:\n");
    for (const auto& [extension, description] : mesh::supported_mesh_formats())
        std::printf("  %-8s %s\n", extension.c_str(), description.c_str());
    std::printf("tetrahedral mesher:\n  %s\n", mesh::tetrahedralizer_description().c_str());
    return 0;
}

int docs_command(const std::string& topic, const std::optional<std::filesystem::path>& output)
{
    (void)topic;  // "scene" is the only topic so far
    const std::string text = scene::scene_reference_markdown();
    if (output)
        write_file_atomically(*output, text);
    else
        std::printf("%s", text.c_str());
    return 0;
}

}  // namespace sinew::app
