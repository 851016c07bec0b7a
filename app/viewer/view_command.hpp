#pragma once
/// @file
/// `sinew view SCENE`: the interactive viewer (a GLFW window, OpenGL 3.3, Dear ImGui).

#include <filesystem>
#include <optional>

namespace sinew::app {

struct ViewArguments {
    std::filesystem::path scene;
    /// Timed actions to play instead of the mouse (script.hpp); the viewer quits at its end.
    std::optional<std::filesystem::path> script;
    /// Where the script's `screenshot` actions (and the end of a script without one) write.
    std::optional<std::filesystem::path> screenshot;
    /// A JSON report written on exit: steps, time, the drags and the final positions.
    std::optional<std::filesystem::path> report;
    int width = 1280;
    int height = 720;
    int samples = 4;
    bool paused = false;  ///< start paused (the script's `play` starts it)
};

/// Opens the window and runs until it is closed (or the script ends). Returns the exit status.
int view_command(const ViewArguments& arguments);

}  // namespace sinew::app
