// sinew: simulate soft, nonlinear, heterogeneous elastic solids. See `sinew --help`.

#include <cstdio>
#include <limits>

#include <CLI/CLI.hpp>

#include <sinew/common/error.hpp>

#include "commands.hpp"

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

    std::filesystem::path validate_scene;
    bool print = false;
    CLI::App* validate_cmd = app.add_subcommand("validate", "Check a scene (and its mesh) without running it");
    validate_cmd->add_option("scene", validate_scene, "Scene file (JSON)")->required();
    validate_cmd->add_flag("--print", print, "Print the scene with every default filled in");

    std::filesystem::path info_mesh;
    CLI::App* info_cmd = app.add_subcommand("info", "Counts, volume and element quality of a mesh");
    info_cmd->add_option("mesh", info_mesh, "Mesh file")->required();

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
        for (const CLI::App* sub : {run_cmd, validate_cmd, info_cmd, list_cmd, docs_cmd}) {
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
    try {
        if (*run_cmd) return run_command(run);
        if (*validate_cmd) return validate_command(validate_scene, print);
        if (*info_cmd) return info_command(info_mesh);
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
