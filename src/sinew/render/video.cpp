#include <sinew/render/video.hpp>

#include <unistd.h>

#include <vector>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/render/process.hpp>

namespace sinew::render {

bool ffmpeg_available()
{
    const std::filesystem::path log = std::filesystem::temp_directory_path() / fmt::format("sinew-ffmpeg-{}.log", ::getpid());
    const ProcessResult result = run_process({"ffmpeg", "-hide_banner", "-version"}, log);
    std::error_code ignored;
    std::filesystem::remove(log, ignored);
    return result.started && result.status == 0;
}

void encode_video(const std::filesystem::path& frames_directory, int first_frame, double fps,
                  const std::filesystem::path& output)
{
    if (!(fps > 0)) fail("{}: the frame rate must be positive, not {}", output.string(), fps);
    const std::filesystem::path target = std::filesystem::absolute(output);
    std::filesystem::create_directories(target.parent_path());
    // ffmpeg picks the container from the extension, so the temporary name keeps it.
    const std::string stem = target.stem().string();
    const std::filesystem::path partial =
        target.parent_path() / fmt::format(".{}.partial-{}{}", stem, ::getpid(), target.extension().string());
    const std::filesystem::path log = target.parent_path() / fmt::format(".{}.ffmpeg-{}.log", stem, ::getpid());
    const std::vector<std::string> arguments = {
        "ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-framerate", fmt::format("{:.6g}", fps),
        "-start_number", std::to_string(first_frame), "-i", (frames_directory / "frame_%05d.png").string(),
        // Even sizes for yuv420p (plays everywhere); constant quality; no encoder tag, so the
        // same frames give the same file.
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18",
        "-preset", "medium", "-movflags", "+faststart", "-map_metadata", "-1", "-fflags", "+bitexact",
        "-flags:v", "+bitexact", partial.string()};
    const ProcessResult result = run_process(arguments, log);
    std::error_code ignored;
    if (!result.started || result.status != 0) {
        const std::string tail = result.started ? last_lines(log, 8) : "";
        std::filesystem::remove(partial, ignored);
        std::filesystem::remove(log, ignored);
        if (!result.started)
            fail("{}: cannot run ffmpeg ({}); install it (Debian: ffmpeg) to write videos", output.string(), result.error);
        fail("{}: ffmpeg failed with exit status {}:{}", output.string(), result.status, tail);
    }
    std::filesystem::remove(log, ignored);
    std::filesystem::rename(partial, target);
}

}  // namespace sinew::render
