// `sinew render`, `sinew plot` and rendering during `sinew run`.

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/render/process.hpp>
#include <sinew/render/run_frames.hpp>
#include <sinew/render/video.hpp>

#include "commands.hpp"
#include "plot_script.hpp"
#include "run_pictures.hpp"

namespace sinew::app {
namespace {

Vec3 up_axis(const std::string& name)
{
    const char axis = name.back();
    const double sign = name.front() == '-' ? -1 : 1;
    return sign * Vec3::Unit(axis - 'x');
}

std::optional<Vec3> vec3_of(const std::vector<double>& v)
{
    if (v.size() != 3) return std::nullopt;
    return Vec3(v[0], v[1], v[2]);
}

}  // namespace

int render_command(const RenderArguments& arguments)
{
    if (arguments.quiet) set_log_level(LogLevel::WARNING);
    render::RenderOptions options;
    options.field = arguments.field;
    options.width = arguments.width;
    options.height = arguments.height;
    options.samples = arguments.samples;
    options.up = up_axis(arguments.up);
    options.view_direction = vec3_of(arguments.view);
    options.eye = vec3_of(arguments.eye);
    options.target = vec3_of(arguments.target);
    options.fov_y_degrees = arguments.fov;
    options.color_bar = !arguments.no_color_bar;
    if (arguments.range.size() == 2) {
        if (!(arguments.range[1] > arguments.range[0]))
            throw Error(fmt::format("--range {} {}: the maximum must exceed the minimum", arguments.range[0],
                                    arguments.range[1]));
        options.range = std::pair{arguments.range[0], arguments.range[1]};
    }
    const bool live = !arguments.quiet && ::isatty(STDERR_FILENO);
    const render::RenderSummary summary =
        render::render_run(arguments.run_directory, arguments.output, options, [&](int done, int count) {
            if (!live) return;
            std::fprintf(stderr, "\r  rendered %d/%d   ", done, count);
            std::fflush(stderr);
        });
    if (live) std::fprintf(stderr, "\n");
    info("{} frames of {}×{} coloured by {} -> {} ({:.1f} ms per frame; {:.2f} s in all; {})", summary.frames,
         options.width, options.height, options.field, arguments.output.string(),
         1e3 * summary.render_seconds / std::max(1, summary.frames), summary.seconds, summary.device);
    if (arguments.video) {
        const double fps = arguments.fps.value_or(summary.fps);
        render::encode_video(arguments.output, summary.first_frame, fps, *arguments.video);
        info("video: {} ({} frames at {:.3g} fps)", arguments.video->string(), summary.frames, fps);
    }
    return 0;
}

int plot_command(const PlotArguments& arguments)
{
    const std::filesystem::path stats = arguments.run_directory / "stats.csv";
    if (!std::filesystem::exists(stats))
        throw InputError(stats, 0, "no such file: `sinew plot` needs a run folder written by `sinew run`");
    const std::filesystem::path python = "/usr/bin/python3";
    if (!std::filesystem::exists(python))
        throw Error("sinew plot runs /usr/bin/python3 with matplotlib (Debian: python3-matplotlib); "
                    "/usr/bin/python3 is missing");
    std::filesystem::create_directories(arguments.output);
    const std::filesystem::path script = arguments.output / fmt::format(".plot_stats-{}.py", ::getpid());
    const std::filesystem::path log = arguments.output / fmt::format(".plot_stats-{}.log", ::getpid());
    write_file_atomically(script, PLOT_SCRIPT);
    const render::ProcessResult result = render::run_process(
        {python.string(), "-B", script.string(), arguments.run_directory.string(), arguments.output.string()}, log);
    const std::string output = render::last_lines(log, 12);
    std::error_code ignored;
    std::filesystem::remove(script, ignored);
    std::filesystem::remove(log, ignored);
    if (!result.started) throw Error(fmt::format("cannot run {}: {}", python.string(), result.error));
    if (result.status != 0) {
        // The script's own messages already name the file and the problem.
        std::string message = output;
        const auto first = message.find_first_not_of(" \n");
        message = first == std::string::npos ? "" : message.substr(first);
        if (message.rfind("error: ", 0) == 0) message = message.substr(7);
        throw Error(message.empty() ? fmt::format("the plot script failed with exit status {}", result.status) : message);
    }
    info("plots of {} -> {}", stats.string(), arguments.output.string());
    return 0;
}

RunPictures::RunPictures(const scene::OutputSettings::Render& settings, std::filesystem::path output_directory,
                         double frame_dt, bool pieces)
    : m_settings(settings), m_output(std::move(output_directory)), m_frame_dt(frame_dt), m_pieces(pieces)
{
    render::RenderOptions options;
    options.field = settings.field;
    options.width = settings.width;
    options.height = settings.height;
    m_renderer = std::make_unique<render::LiveRenderer>(options, m_output / settings.directory);
}

RunPictures::~RunPictures() = default;

void RunPictures::frame_written(int index)
{
    if (m_first < 0) m_first = index;
    m_renderer->render(m_output / fmt::format("frame_{:05d}.{}", index, m_pieces ? "pvtu" : "vtu"));
}

void RunPictures::finish()
{
    const int frames = m_renderer->frames();
    info("rendered {} frames to {} ({:.1f} ms per frame)", frames, (m_output / m_settings.directory).string(),
         1e3 * m_renderer->render_seconds() / std::max(1, frames));
    if (m_settings.video.empty() || frames == 0) return;
    const std::filesystem::path video = m_settings.video.is_absolute() ? m_settings.video : m_output / m_settings.video;
    if (!render::ffmpeg_available()) {
        warn("no video: ffmpeg is not installed (Debian: ffmpeg); the frames are in {}",
             (m_output / m_settings.directory).string());
        return;
    }
    const double fps = std::clamp(m_frame_dt > 0 ? 1 / m_frame_dt : 25.0, 1.0, 120.0);
    render::encode_video(m_output / m_settings.directory, std::max(0, m_first), fps, video);
    info("video: {}", video.string());
}

}  // namespace sinew::app
