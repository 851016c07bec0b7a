#pragma once
/// @file
/// Viewer scripts: timed actions played through the same input path as the mouse, for tests
/// and demonstrations. One action per line, `#` starts a comment:
///
///     wait 10              # until the simulation has taken 10 more steps
///     frames 5             # draw 5 frames
///     play | pause | step | reset
///     press 640 360        # left button down at pixel (x, y) of the window (0, 0: top left)
///     drag 640 200 20      # move the cursor, button held, to (640, 200) over 20 frames
///     release              # left button up
///     screenshot [FILE]    # the window as a PNG (FILE, else --screenshot)
///     quit

#include <filesystem>
#include <string>
#include <vector>

namespace sinew::app {

struct ScriptAction {
    enum Kind { WAIT, FRAMES, PLAY, PAUSE, STEP, RESET, PRESS, DRAG, RELEASE, SCREENSHOT, QUIT };
    Kind kind = FRAMES;
    double x = 0, y = 0;  ///< PRESS, DRAG: the pixel
    int count = 0;        ///< WAIT: steps; FRAMES, DRAG: frames
    std::filesystem::path file;  ///< SCREENSHOT
    int line = 0;
};

/// Reads a script. Throws InputError naming the file and line of a bad action.
std::vector<ScriptAction> read_script(const std::filesystem::path& path);

}  // namespace sinew::app
