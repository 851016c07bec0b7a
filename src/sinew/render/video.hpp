#pragma once
/// @file
/// MP4 videos from numbered PNG frames, through the ffmpeg program (Debian: ffmpeg).

#include <filesystem>
#include <string>

namespace sinew::render {

/// Encodes `frames_directory`/frame_00000.png, frame_00001.png, … into an H.264 MP4 (yuv420p,
/// plays everywhere) at `fps` frames per second by running `ffmpeg` (found on PATH) as a child
/// process, without a shell. The video is written beside `output` under a temporary name and
/// renamed into place, so a failed or interrupted encode leaves no partial file.
/// @param first_frame  number of the first PNG (frame_NNNNN.png)
/// @throws Error naming ffmpeg's exit status and its last lines of output when it fails, or
///         saying that ffmpeg is not installed
void encode_video(const std::filesystem::path& frames_directory, int first_frame, double fps,
                  const std::filesystem::path& output);

/// Whether an `ffmpeg` program can be run (for tests that skip without it).
bool ffmpeg_available();

}  // namespace sinew::render
