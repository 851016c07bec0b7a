// sinew: simulate soft, nonlinear, heterogeneous elastic solids. See `sinew --help`.

#include <cstdio>
#include <limits>

#include <CLI/CLI.hpp>

#include <sinew/common/error.hpp>

#include "commands.hpp"
#include "fit_commands.hpp"
#include "sweep_command.hpp"
#include "viewer/view_command.hpp"

int main(int argc, char** argv)
{
    using namespace sinew::app;
    CLI::App app{"Sinew: nonlinear, heterogeneous soft solids with the finite element method.\n"
                 "Backward Euler as optimization, solved by Newton's method with a line search."};
    app.set_version_flag("--version", std::string("sinew ") + SINEW_VERSION);
    app.require_subcommand(1);

    RunArguments run;
    CLI::App* run_cmd = app.add_subcommand("run", "Simulate a scene and write its frames and stats");
    run_cmd->add_option("scene", run.scene, "Scene file (JSON)")->required();
    run_cmd->add_option("-o,--output", run.output, "Output folder (overrides the scene's)");
    // Integer ranges rather than CLI::PositiveNumber, whose message for 0 reads "Value 0 not in
    // range 0.000000 to 1797693…" (its bound is the smallest positive double).
    constexpr int int_max = std::numeric_limits<int>::max();
    run_cmd->add_option("--steps", run.max_steps, "Run at most this many steps")->check(CLI::Range(1, int_max));
    run_cmd->add_option("--threads", run.threads, "Threads for element loops (0: all)")->check(CLI::Range(0, int_max));
    run_cmd->add_flag("-q,--quiet", run.quiet, "Print only warnings and errors");
    run_cmd->add_option("--resume", run.resume, "Continue the interrupted run in this folder (its checkpoint.bin)");
    run_cmd->add_option("--checkpoint-every", run.checkpoint_every, "Write a checkpoint every N frames")
        ->check(CLI::Range(0, int_max));
    // For tests of the signal path; not part of the documented interface.
    run_cmd->add_option("--interrupt-after-steps", run.interrupt_after_steps)
        ->check(CLI::Range(1, int_max))
        ->group("");
    run_cmd->add_option("--petsc-options", run.petsc_options,
                        "PETSc options of the distributed path, e.g. \"-ksp_type gmres -pc_type hypre\" "
                        "(docs/distributed.md)");
    run_cmd->add_flag("--render", run.render,
                      "Render PNG frames as the run goes (into <output>/frames; see output.render)");

    std::filesystem::path validate_scene;
    bool print = false;
    CLI::App* validate_cmd = app.add_subcommand("validate", "Check a scene (and its mesh) without running it");
    validate_cmd->add_option("scene", validate_scene, "Scene file (JSON)")->required();
    validate_cmd->add_flag("--print", print, "Print the scene with every default filled in");

    std::filesystem::path info_mesh;
    CLI::App* info_cmd = app.add_subcommand("info", "Counts, volume and element quality of a mesh");
    info_cmd->add_option("mesh", info_mesh, "Mesh file")->required();

    TetrahedralizeArguments tet;
    CLI::App* tet_cmd = app.add_subcommand("tetrahedralize", "Fill a closed surface (.obj, .off, .stl, .ply) with tets");
    tet_cmd->add_option("surface", tet.input, "Surface mesh file")->required();
    tet_cmd->add_option("-o,--output", tet.output, "Tet mesh to write: .msh (Gmsh 2.2), .mesh (MEDIT) or .vtu")
        ->required();
    tet_cmd->add_option("-q,--quality", tet.max_radius_edge_ratio,
                        "Largest circumradius / shortest edge of a tet (>= 1; 0: no refinement)")
        ->capture_default_str();
    tet_cmd->add_option("--min-dihedral", tet.min_dihedral_degrees, "Smallest dihedral angle, degrees (0: none)")
        ->capture_default_str();
    tet_cmd->add_option("-a,--max-volume", tet.max_volume, "Largest tet volume, in the file's units cubed (0: none)")
        ->capture_default_str();
    tet_cmd->add_flag("-Y,--preserve-surface", tet.preserve_surface, "Keep the surface triangles exactly");
    tet_cmd->add_option("--weld-tolerance", tet.weld_tolerance,
                        "Merge vertices closer than this fraction of the bounding-box diagonal")
        ->capture_default_str();

    ConvertArguments convert;
    CLI::App* convert_cmd = app.add_subcommand("convert", "Convert a tet mesh (or a frame .vtu or .pvtu) to .msh, .mesh or .vtu");
    convert_cmd->add_option("input", convert.input, "Mesh file (any format of `sinew list`)")->required();
    convert_cmd->add_option("output", convert.output, "Mesh to write: .msh (Gmsh 2.2), .mesh (MEDIT) or .vtu")
        ->required();
    convert_cmd->add_flag("--corner-tets", convert.corner_tets, "Take the corner tets of quadratic tets");
    convert_cmd->add_option("--region-array", convert.region_array, "VTK cell array holding the region tags");

    RenderArguments render;
    CLI::App* render_cmd = app.add_subcommand("render", "PNG frames (and an MP4) of a run's surface, headless");
    render_cmd->add_option("run", render.run_directory, "Run folder (frames.pvd, frame_NNNNN.vtu)")->required();
    render_cmd->add_option("-o,--output", render.output, "Folder for frame_NNNNN.png")->required();
    render_cmd->add_option("--field", render.field, "Colour by this field (rank: the partition of a run's frame pieces)")
        ->check(CLI::IsMember({"displacement", "energy_density", "J", "region", "rank"}))
        ->capture_default_str();
    render_cmd->add_option("--width", render.width, "Image width (pixels)")->check(CLI::Range(16, 8192))->capture_default_str();
    render_cmd->add_option("--height", render.height, "Image height (pixels)")->check(CLI::Range(16, 8192))->capture_default_str();
    render_cmd->add_option("--samples", render.samples, "Multisampling (1: off)")->check(CLI::Range(1, 16))->capture_default_str();
    render_cmd->add_option("--video", render.video, "Also write an MP4 of the frames (needs ffmpeg)");
    render_cmd->add_option("--fps", render.fps, "Video frame rate (default: the run's, 1 / frame_dt)")
        ->check(CLI::Range(0.1, 240.0));
    render_cmd->add_option("--up", render.up, "World up axis: the ground's normal")
        ->check(CLI::IsMember({"+x", "-x", "+y", "-y", "+z", "-z", "x", "y", "z"}))
        ->capture_default_str();
    render_cmd->add_option("--view", render.view, "Viewing direction dx dy dz (target to eye)")->expected(3);
    render_cmd->add_option("--eye", render.eye, "Camera position x y z (overrides the framing)")->expected(3);
    render_cmd->add_option("--target", render.target, "Point looked at x y z")->expected(3);
    render_cmd->add_option("--fov", render.fov, "Vertical field of view (degrees)")->check(CLI::Range(1.0, 150.0))
        ->capture_default_str();
    render_cmd->add_option("--range", render.range, "Colour range min max (default: over the run)")->expected(2);
    render_cmd->add_flag("--no-color-bar", render.no_color_bar, "Leave out the colour bar");
    render_cmd->add_flag("-q,--quiet", render.quiet, "Print only warnings and errors");

    PlotArguments plot;
    CLI::App* plot_cmd = app.add_subcommand("plot", "PNG plots of a run's stats.csv (matplotlib)");
    plot_cmd->add_option("run", plot.run_directory, "Run folder (stats.csv)")->required();
    plot_cmd->add_option("-o,--output", plot.output, "Folder for the plots")->required();

    ViewArguments view;
    CLI::App* view_cmd = app.add_subcommand("view", "Interactive window: play, drag the body with the mouse, edit dt, E, integrator");
    view_cmd->add_option("scene", view.scene, "Scene file (JSON)")->required();
    view_cmd->add_option("--script", view.script, "Play these timed actions instead of the mouse, then quit");
    view_cmd->add_option("--screenshot", view.screenshot, "PNG for the script's screenshot (else its last frame)");
    view_cmd->add_option("--report", view.report, "Write steps, grabs and their final positions (JSON) on exit");
    view_cmd->add_option("--width", view.width, "Window width (pixels)")->check(CLI::Range(64, 8192))->capture_default_str();
    view_cmd->add_option("--height", view.height, "Window height (pixels)")->check(CLI::Range(64, 8192))->capture_default_str();
    view_cmd->add_option("--samples", view.samples, "Multisampling (1: off)")->check(CLI::Range(1, 16))->capture_default_str();
    view_cmd->add_flag("--paused", view.paused, "Start paused");

    FitCommands fitting;
    add_fit_commands(app, fitting);

    SweepCommand sweep;
    add_sweep_command(app, sweep);

    CLI::App* list_cmd = app.add_subcommand("list", "Materials, integrators, solvers and mesh formats");

    std::string topic = "scene";
    std::optional<std::filesystem::path> docs_output;
    CLI::App* docs_cmd = app.add_subcommand("docs", "Generate reference documentation");
    docs_cmd->add_option("topic", topic, "What to document")->check(CLI::IsMember({"scene"}));
    docs_cmd->add_option("-o,--output", docs_output, "Write to this file instead of stdout");

    // CLI11 reports a mistyped subcommand ("sinew rn scene.json") as "A subcommand is
    // required"; name the word it did not know instead.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : {run_cmd, validate_cmd, info_cmd, tet_cmd, convert_cmd, render_cmd, plot_cmd, view_cmd,
                                  fitting.capture, fitting.fit, sweep.command, list_cmd, docs_cmd}) {
            known = known || sub->get_name() == argv[1];
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!known) {
            std::fprintf(stderr,
                         "error: unknown subcommand '%s' (the subcommands are %s)\n"
                         "Run with --help for more information.\n",
                         argv[1], names.c_str());
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int status = app.exit(e);
        return status == 0 ? 0 : 2;
    }
    // A distributed run's ranks finalize MPI together once each has printed how it ended.
    struct EndSession {
        ~EndSession() { end_distributed_session(); }
    } end_session;
    try {
        if (*run_cmd) return run_command(run);
        if (*validate_cmd) return validate_command(validate_scene, print);
        if (*info_cmd) return info_command(info_mesh);
        if (*tet_cmd) return tetrahedralize_command(tet);
        if (*convert_cmd) return convert_command(convert);
        if (*render_cmd) return render_command(render);
        if (*plot_cmd) return plot_command(plot);
        if (*view_cmd) {
#ifdef SINEW_HAVE_VIEWER
            return view_command(view);
#else
            std::fprintf(stderr, "error: this sinew was built without the viewer (GLFW and Dear ImGui: "
                                 "scripts/install-dependencies.sh, then configure with -DSINEW_WITH_VIEWER=ON)\n");
            return EXIT_BAD_INPUT;
#endif
        }
        if (const std::optional<int> status = run_fit_commands(fitting)) return *status;
        if (const std::optional<int> status = run_sweep_command(sweep)) return *status;
        if (*list_cmd) return list_command();
        if (*docs_cmd) return docs_command(topic, docs_output);
    } catch (const sinew::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return EXIT_BAD_INPUT;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "error: out of memory\n");
        return EXIT_BAD_INPUT;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return EXIT_BAD_INPUT;
    }
    return 0;
}
