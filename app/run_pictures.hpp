#pragma once
/// @file
/// Rendering during `sinew run` (--render, or the scene's output.render block).

#include <filesystem>
#include <memory>

#include <sinew/scene/scene.hpp>

namespace sinew::render {
class LiveRenderer;
}

namespace sinew::app {

/// Renders each frame a run writes, and encodes the video the scene asks for when it ends.
class RunPictures {
public:
    /// @param settings  what to render (the scene's output.render, or defaults)
    /// @param output_directory  the run's output folder
    /// @param frame_dt  seconds between frames (the video's frame rate is its inverse)
    /// @param pieces  the frames are .pvtu files of per-rank pieces (output.distributed_frames)
    /// @throws RenderUnavailable without OpenGL, before the run starts
    RunPictures(const scene::OutputSettings::Render& settings, std::filesystem::path output_directory, double frame_dt,
                bool pieces = false);
    ~RunPictures();

    /// Renders frame_NNNNN.vtu (or .pvtu) of the output folder, NNNNN = `index`.
    void frame_written(int index);
    /// Logs what was rendered and encodes the video, if any.
    void finish();

private:
    scene::OutputSettings::Render m_settings;
    std::filesystem::path m_output;
    double m_frame_dt;
    bool m_pieces;
    std::unique_ptr<render::LiveRenderer> m_renderer;
    int m_first = -1;
};

}  // namespace sinew::app
