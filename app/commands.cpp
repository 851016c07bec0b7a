#include "commands.hpp"

#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/mesh/mesh_statistics.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/optimization/linear_solver.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/scene/scene_spec.hpp>
#include <sinew/simulation/simulation.hpp>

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

}  // namespace

int run_command(const RunArguments& arguments)
{
    if (arguments.quiet) set_log_level(LogLevel::WARNING);
    scene::Scene scene = scene::load_scene(arguments.scene);
    if (arguments.threads) scene.threads = *arguments.threads;
    simulation::Simulation simulation =
        naming_scene_file(arguments.scene, [&] { return simulation::Simulation(scene); });
    const simulation::Model& model = simulation.model();
    info("{}: {} vertices, {} tets, {} free DOFs; {} steps of {} s with {}", arguments.scene.string(),
         model.mesh().num_vertices(), model.mesh().num_tets(), model.dofs().num_free(), simulation.num_steps(),
         scene.time.dt, scene.time.integrator);

    // A live progress line only on a terminal; logs and pipes stay plain.
    const bool live = !arguments.quiet && ::isatty(STDERR_FILENO);
    simulation::RunOptions options;
    options.output_directory = arguments.output;
    options.max_steps = arguments.max_steps;
    if (live)
        options.on_frame = [](const simulation::Progress& p) {
            const double rate = p.elapsed_seconds > 0 ? p.step / p.elapsed_seconds : 0;
            const double eta = rate > 0 ? (p.num_steps - p.step) / rate : 0;
            std::fprintf(stderr, "\r  frame %d/%d  step %d/%d  %.1f steps/s  ETA %s   ", p.frame, p.num_frames,
                         p.step, p.num_steps, rate, clock_time(eta).c_str());
            std::fflush(stderr);
        };
    const simulation::RunSummary summary = simulation.run(options);
    if (live) std::fprintf(stderr, "\n");

    if (summary.diverged) {
        std::fprintf(stderr, "error: %s\n", summary.message.c_str());
        std::fprintf(stderr, "frames up to the last good state are in %s\n", summary.output_directory.c_str());
        return EXIT_DIVERGED;
    }
    info("{} steps in {:.2f} s ({:.1f} steps/s), {:.2f} iterations per step (max {}), {} backtracks{}",
         summary.steps, summary.wall_seconds, summary.steps_per_second, summary.mean_iterations,
         summary.max_iterations, summary.total_backtracks,
         summary.not_converged_steps > 0 ? fmt::format(", {} steps not converged", summary.not_converged_steps) : "");
    info("results: {} ({} frames; open frames.pvd in ParaView)", summary.output_directory.string(), summary.frames);
    return 0;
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
