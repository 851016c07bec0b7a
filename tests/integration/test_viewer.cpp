// `sinew view` under Xvfb: a script grabs the front of a soft block fixed at its bottom, drags
// the cursor up, takes screenshots before and during the drag and quits. The grabbed vertex
// must have followed the drag (the viewer's --report), and the screenshots must be PNGs of the
// window whose body pixels moved up. Skips, saying why, without xvfb-run or without the viewer.

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/types.hpp>
#include <sinew/render/image.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr int WIDTH = 960;
constexpr int HEIGHT = 540;

/// The first `name` on PATH, or an empty path.
fs::path on_path(const std::string& name)
{
    const char* path = std::getenv("PATH");
    std::string rest = path ? path : "";
    while (!rest.empty()) {
        const std::size_t colon = rest.find(':');
        const fs::path candidate = fs::path(rest.substr(0, colon)) / name;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
        rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    }
    return {};
}

/// Pixels right of the control panel (x ≥ 360) that are strongly coloured: the body, coloured
/// by displacement, where background, ground and shadow are grey.
int body_pixels(const render::Image& image)
{
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 360; x < image.width; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 40) ++count;
        }
    return count;
}

/// The mean row of the pixels right of the panel that are much brighter in `b` than in `a`
/// (−1 when none), and their number: where the body moved most (displacement colours run from
/// dark to bright).
double brightened_mean_row(const render::Image& a, const render::Image& b, int& count)
{
    double sum = 0;
    count = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 360; x < a.width; ++x) {
            int d = 0;
            for (int c = 0; c < 3; ++c) d += int(b.pixel(x, y)[c]) - int(a.pixel(x, y)[c]);
            if (d > 200) {
                sum += y;
                ++count;
            }
        }
    return count > 0 ? sum / count : -1;
}

TEST(Viewer, ScriptedDragUnderXvfbMovesTheBodyAndTakesAScreenshot)
{
    SINEW_REQUIRE_CLI();
    const fs::path xvfb_run = on_path("xvfb-run");
    if (xvfb_run.empty()) GTEST_SKIP() << "xvfb-run is not installed (Debian: xvfb, xauth)";
    const fs::path tmp = temp_dir("viewer_drag");
    {
        std::ofstream scene(tmp / "scene.json");
        scene << R"({
  "mesh": {"box": {"min": [0, 0, 0], "max": [1, 1, 1], "cells": [4, 4, 4]}},
  "materials": [{"model": "neo_hookean", "youngs_modulus": 1e4, "poisson_ratio": 0.3, "density": 100}],
  "fixed": [{"select": {"side": "y_min"}}],
  "loads": {"gravity": [0, 0, 0]},
  "time": {"integrator": "backward_euler", "dt": 0.02, "duration": 100}
})";
    }
    {
        // The window's centre is the block's centre on screen: the ray from it hits the front.
        std::ofstream script(tmp / "drag.txt");
        script << "play\nwait 3\nscreenshot " << (tmp / "before.png").string() << "\n"
               << "press 480 270\ndrag 480 150 10   # 120 pixels up\nwait 40\nscreenshot\nrelease\nquit\n";
    }
    const fs::path after = tmp / "after.png";
    const fs::path report_file = tmp / "report.json";
    std::vector<std::string> command = {xvfb_run.string(), "-a", "-s", "-screen 0 1280x720x24", sinew_cli().string(),
                                        "view", (tmp / "scene.json").string(), "--script", (tmp / "drag.txt").string(),
                                        "--screenshot", after.string(), "--report", report_file.string(), "--width",
                                        std::to_string(WIDTH), "--height", std::to_string(HEIGHT), "--samples", "1"};
#if defined(__SANITIZE_ADDRESS__)
    // GLX and Mesa unload their drivers when the window closes, and LeakSanitizer then reports
    // what those keep (about 5 kB) as leaks of an unnamed library, which no suppression can
    // name. The viewer's process is still checked for every memory error, only not for leaks.
    const char* asan_options = std::getenv("ASAN_OPTIONS");
    command.insert(command.begin(),
                   {"env", "ASAN_OPTIONS=" + std::string(asan_options ? asan_options : "") + ":detect_leaks=0"});
#endif
    const ProcessResult r = run_process(command, 180s);
    if (r.exit_code == 1 && r.err.find("built without the viewer") != std::string::npos)
        GTEST_SKIP() << "this build has no viewer: " << r.err;
    ASSERT_EQ(r.exit_code, 0) << r.describe();

    std::ifstream in(report_file);
    ASSERT_TRUE(in) << "no report: " << r.describe();
    const nlohmann::json report = nlohmann::json::parse(in);
    ASSERT_EQ(report["grabs"].size(), 1u) << report.dump(2);
    const nlohmann::json& grab = report["grabs"][0];
    auto vec = [](const nlohmann::json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
    const Vec3 grabbed = vec(grab["grabbed_at"]);
    const Vec3 target = vec(grab["target"]);
    const Vec3 released = vec(grab["released_at"]);
    // The cursor went up the screen: the target lies above the grabbed point, and the vertex
    // followed it most of the way (a spring as stiff as the block, 40 steps to settle).
    EXPECT_GT(target.y() - grabbed.y(), 0.1) << report.dump(2);
    EXPECT_GT((released - grabbed).dot(target - grabbed), 0.2 * (target - grabbed).squaredNorm()) << report.dump(2);
    EXPECT_GT(released.y() - grabbed.y(), 0.05) << report.dump(2);

    const render::Image before = render::read_png(tmp / "before.png");
    const render::Image during = render::read_png(after);
    EXPECT_EQ(during.width, WIDTH);
    EXPECT_EQ(during.height, HEIGHT);
    ASSERT_EQ(before.width, WIDTH);
    EXPECT_GT(body_pixels(before), 20000) << "the body is not in the first screenshot";
    EXPECT_GT(body_pixels(during), 20000) << "the body is not in the second screenshot";
    // The body moved most above the press at row 270, where the cursor dragged it.
    int brightened = 0;
    const double row = brightened_mean_row(before, during, brightened);
    EXPECT_GT(brightened, 1000) << "the drag changed too few pixels";
    EXPECT_LT(row, 240) << "the displaced pixels lie around row " << row << ", not above the press at 270";
}

}  // namespace
}  // namespace sinew::testing
