// Pictures through the command line: `sinew render` of a short cantilever run (PNG frames that
// show the body, a colour bar, the same bytes twice, an MP4), `sinew run --render`, `sinew plot`,
// and the failures a user can meet (no OpenGL, no run folder, no stats).

#include <cstdlib>
#include <fstream>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/render/image.hpp>
#include <sinew/render/run_frames.hpp>
#include <sinew/render/video.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

constexpr const char* NO_GL = "no OpenGL available";

fs::path cantilever() { return source_dir() / "examples" / "01_cantilever" / "scene.json"; }

/// A short run of the default example in `dir`/run (8 steps: 3 frames).
fs::path short_run(const fs::path& dir)
{
    const ProcessResult r = run_sinew({"run", cantilever().string(), "-o", (dir / "run").string(), "--steps", "8", "-q"}, 120s);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    return dir / "run";
}

/// Skips the test when `r` failed for want of OpenGL, quoting the message.
#define SKIP_WITHOUT_GL(r)                                                                \
    if ((r).exit_code == 1 && (r).err.find(NO_GL) != std::string::npos)                   \
    GTEST_SKIP() << "no headless OpenGL on this machine: " << (r).err

TEST(Pictures, RenderWritesOneFrameOfTheBodyPerRunFrameAndAVideo)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_render");
    const fs::path run = short_run(tmp);
    const bool video = render::ffmpeg_available();
    std::vector<std::string> arguments = {"render", run.string(), "-o", (tmp / "frames").string(), "--width", "320",
                                          "--height", "180"};
    if (video) arguments.insert(arguments.end(), {"--video", (tmp / "cantilever.mp4").string()});
    const ProcessResult r = run_sinew(arguments, 120s);
    SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("ms per frame")) << r.describe();
    const std::size_t frames = render::read_pvd(run / "frames.pvd").size();
    ASSERT_EQ(frames, 3u);
    for (std::size_t i = 0; i < frames; ++i) {
        const fs::path png = tmp / "frames" / fmt::format("frame_{:05d}.png", i);
        ASSERT_TRUE(fs::exists(png)) << png;
        const render::Image image = render::read_png(png);
        EXPECT_EQ(image.width, 320);
        EXPECT_EQ(image.height, 180);
        // Coloured (body or bar) pixels left of the bar region: the beam is in the picture.
        int body = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width * 2 / 3; ++x) {
                const std::uint8_t* p = image.pixel(x, y);
                body += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 40;
            }
        EXPECT_GT(body, 500) << png;
    }
    if (!video) GTEST_SKIP() << "ffmpeg is not installed: the video was not tested";
    const std::string mp4 = read_text(tmp / "cantilever.mp4");
    ASSERT_GT(mp4.size(), 1000u);
    EXPECT_EQ(mp4.substr(4, 4), "ftyp") << "an MP4 starts with its ftyp box";
    EXPECT_THAT(r.err, HasSubstr("cantilever.mp4"));
}

TEST(Pictures, RenderingARunTwiceGivesTheSameBytes)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_twice");
    const fs::path run = short_run(tmp);
    for (const char* out : {"a", "b"}) {
        const ProcessResult r = run_sinew({"render", run.string(), "-o", (tmp / out).string(), "--width", "200",
                                           "--height", "120", "--field", "energy_density", "-q"}, 120s);
        SKIP_WITHOUT_GL(r);
        ASSERT_EQ(r.exit_code, 0) << r.describe();
    }
    for (int i = 0; i < 3; ++i) {
        const std::string name = fmt::format("frame_{:05d}.png", i);
        EXPECT_TRUE(read_text(tmp / "a" / name) == read_text(tmp / "b" / name)) << name << " differs";
    }
}

TEST(Pictures, EveryFieldRenders)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_fields");
    const fs::path run = short_run(tmp);
    for (const std::string& field : render::available_fields()) {
        // A serial run has no ranks: FramePieces.* renders the rank field of a run in pieces,
        // and checks that this one is refused.
        if (field == "rank") continue;
        const ProcessResult r = run_sinew({"render", run.string(), "-o", (tmp / field).string(), "--width", "64",
                                           "--height", "48", "--field", field, "--samples", "1", "-q"}, 120s);
        SKIP_WITHOUT_GL(r);
        ASSERT_EQ(r.exit_code, 0) << r.describe();
        EXPECT_TRUE(fs::exists(tmp / field / "frame_00002.png")) << field;
    }
}

TEST(Pictures, RunWithRenderDrawsFramesAsItGoes)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_live");
    const ProcessResult r = run_sinew({"run", cantilever().string(), "-o", (tmp / "run").string(), "--steps", "8",
                                       "--render", "-q"}, 120s);
    SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    for (int i = 0; i < 3; ++i) {
        const fs::path png = tmp / "run" / "frames" / fmt::format("frame_{:05d}.png", i);
        ASSERT_TRUE(fs::exists(png)) << png;
        EXPECT_EQ(render::read_png(png).width, 1280);
    }
}

TEST(Pictures, WithoutOpenGLRenderFailsSayingWhy)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_no_gl");
    const fs::path run = short_run(tmp);
    // glvnd finds no EGL vendor library: what a machine without Mesa's EGL sees.
    ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json", 1);
    const ProcessResult r = run_sinew({"render", run.string(), "-o", (tmp / "frames").string()}, 60s);
    ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_THAT(r.err, HasSubstr(NO_GL)) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("Debian")) << r.describe();
}

TEST(Pictures, RenderOfAFolderThatIsNoRunNamesTheFile)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_no_run");
    const ProcessResult r = run_sinew({"render", (tmp / "nothing").string(), "-o", (tmp / "frames").string()}, 60s);
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("frames.pvd")) << r.describe();
}

TEST(Pictures, PlotWritesPngsOfTheStats)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_plot");
    const fs::path run = short_run(tmp);
    const ProcessResult r = run_sinew({"plot", run.string(), "-o", (tmp / "plots").string()}, 120s);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    for (const char* name : {"energy.png", "iterations.png", "residual.png", "step_time.png", "overview.png"}) {
        const fs::path png = tmp / "plots" / name;
        ASSERT_TRUE(fs::exists(png)) << png;
        const render::Image image = render::read_png(png);
        EXPECT_GT(image.width, 300) << name;
        EXPECT_GT(image.height, 200) << name;
    }
    for (const auto& entry : fs::directory_iterator(tmp / "plots"))
        EXPECT_EQ(entry.path().extension(), ".png") << "left behind: " << entry.path();
}

TEST(Pictures, PlotWithoutStatsNamesTheFile)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("pictures_plot_bad");
    fs::create_directories(tmp / "run");
    ProcessResult r = run_sinew({"plot", (tmp / "run").string(), "-o", (tmp / "plots").string()}, 60s);
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("stats.csv")) << r.describe();
    std::ofstream(tmp / "run" / "stats.csv") << "step,time\n1,0.01,7\n";
    r = run_sinew({"plot", (tmp / "run").string(), "-o", (tmp / "plots").string()}, 60s);
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("stats.csv:2")) << r.describe();
}

}  // namespace
}  // namespace sinew::testing
