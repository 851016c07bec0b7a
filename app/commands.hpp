#pragma once
/// @file
/// The sinew command-line program's subcommands. Each returns the process exit status:
/// 0 success, 1 bad input (the message names the file, line or JSON path), 3 a run stopped on
/// a failed step, 4 a run stopped at its wall-time budget.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sinew::app {

inline constexpr int EXIT_BAD_INPUT = 1;
inline constexpr int EXIT_DIVERGED = 3;
inline constexpr int EXIT_OUT_OF_TIME = 4;
/// An interrupted run exits with 128 + the signal's number (130 for SIGINT, 143 for SIGTERM).
inline constexpr int EXIT_SIGNAL_BASE = 128;

struct RunArguments {
    std::filesystem::path scene;
    std::optional<std::filesystem::path> output;
    std::optional<int> max_steps;
    std::optional<int> threads;
    bool quiet = false;
    /// The folder of an interrupted run to continue (its checkpoint.bin).
    std::optional<std::filesystem::path> resume;
    std::optional<int> checkpoint_every;
    /// For tests of the signal path: raise SIGINT after this many steps of this process.
    std::optional<int> interrupt_after_steps;
    /// Render PNG frames as the run goes (the scene's output.render settings, or defaults).
    bool render = false;
    /// PETSc options for the distributed path (after the scene's solver.petsc_options).
    std::string petsc_options;
};

struct RenderArguments {
    std::filesystem::path run_directory;
    std::filesystem::path output;  ///< folder of the frame_NNNNN.png images
    std::string field = "displacement";
    int width = 1280;
    int height = 720;
    int samples = 4;
    std::optional<std::filesystem::path> video;
    std::optional<double> fps;
    std::string up = "+y";
    std::vector<double> view;    ///< 3 components, or empty
    std::vector<double> eye;     ///< 3 components, or empty
    std::vector<double> target;  ///< 3 components, or empty
    std::vector<double> range;   ///< min, max, or empty
    double fov = 30;
    bool no_color_bar = false;
    bool quiet = false;
};

struct PlotArguments {
    std::filesystem::path run_directory;
    std::filesystem::path output;
};

struct TetrahedralizeArguments {
    std::filesystem::path input;
    std::filesystem::path output;
    double max_radius_edge_ratio = 1.5;
    double min_dihedral_degrees = 0;
    double max_volume = 0;
    bool preserve_surface = false;
    double weld_tolerance = 1e-7;
};

struct ConvertArguments {
    std::filesystem::path input;
    std::filesystem::path output;
    bool corner_tets = false;
    std::string region_array;
};

int run_command(const RunArguments& arguments);
/// Ends the MPI session a distributed run_command started (PETSc and MPI finalized), if any;
/// main() calls it once it has printed what the run ended with. Collective on its ranks.
void end_distributed_session();
int validate_command(const std::filesystem::path& scene, bool print);
int info_command(const std::filesystem::path& mesh);
int tetrahedralize_command(const TetrahedralizeArguments& arguments);
int convert_command(const ConvertArguments& arguments);
int list_command();
int docs_command(const std::string& topic, const std::optional<std::filesystem::path>& output);
int render_command(const RenderArguments& arguments);
int plot_command(const PlotArguments& arguments);

}  // namespace sinew::app
