#pragma once
/// @file
/// Pictures of a run folder (frames.pvd + frame_NNNNN.vtu, as `sinew run` writes them): the
/// boundary surface of each frame coloured by a field, framed over the whole run.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/render/renderer.hpp>

namespace sinew::render {

/// One entry of a .pvd collection.
struct PvdFrame {
    double time = 0;
    std::filesystem::path file;  ///< absolute, or relative to the current folder
};

/// The DataSets of a ParaView .pvd collection, in file order, their paths resolved against the
/// .pvd's folder.
/// @throws InputError naming the file (and line) when it is missing or holds no DataSet
std::vector<PvdFrame> read_pvd(const std::filesystem::path& pvd);

/// The boundary triangles of a tet mesh and the tet each one belongs to.
struct BoundarySurface {
    Triangles F;   ///< #F×3, outward (mesh::boundary_faces)
    VecXi owner;   ///< #F tet indices
};

/// The boundary surface of `T` with the owning tet of each triangle.
BoundarySurface boundary_surface(const Tets& T);

/// The fields a run can be coloured by: displacement (magnitude, per vertex), energy_density,
/// J (per tet, shown on its boundary triangles), region (the tet's tag) and rank (the MPI rank
/// that held the tet, in the joined frame pieces of a distributed run: its partition).
const std::vector<std::string>& available_fields();

/// The surface of one frame coloured by `field`.
/// @param frame  a frame read with mesh::read_vtu (positions, point_data, cell_data, region)
/// @throws InputError naming `source` when the frame lacks the field
Surface frame_surface(const mesh::TetMesh& frame, const BoundarySurface& boundary, const std::string& field,
                      const std::filesystem::path& source);

/// Options of `sinew render` and of rendering during a run.
struct RenderOptions {
    std::string field = "displacement";  ///< one of available_fields()
    int width = 1280;
    int height = 720;
    int samples = 4;                      ///< multisampling
    Vec3 up{0, 1, 0};                     ///< world up (the ground's normal)
    std::optional<Vec3> view_direction;   ///< from the target towards the eye
    std::optional<Vec3> eye;              ///< camera position (overrides the automatic one)
    std::optional<Vec3> target;           ///< the point looked at
    double fov_y_degrees = 30;
    std::optional<std::pair<double, double>> range;  ///< colour range (else over the run)
    bool color_bar = true;
};

/// What a render of frames did.
struct RenderSummary {
    int frames = 0;
    double seconds = 0;           ///< wall time of the whole command
    double render_seconds = 0;    ///< drawing + reading back + PNG writing, all frames
    double fps = 25;              ///< frame rate of the run's frames (1 / frame time step)
    int first_frame = 0;
    std::string device;           ///< the OpenGL implementation
};

/// The colour scale of `field` for values over a whole run.
/// @param values  every frame's surface values (the range is taken over all of them)
ColorScale color_scale_of(const std::string& field, const std::vector<VecX>& values,
                          const std::optional<std::pair<double, double>>& range);

/// The view of a box under `options` (automatic framing, overridden by eye / target / fov).
View view_of(const Vec3& lo, const Vec3& hi, const RenderOptions& options);

/// Renders every frame of the run in `run_directory` (its frames.pvd) to
/// `frames_directory`/frame_NNNNN.png, NNNNN as in the .vtu names. The camera frames the
/// bounding box of all frames and the colour range spans all frames, so a sequence of images
/// shares one scale. Every image is written atomically.
/// @param on_frame  called after each image with (index, count)
/// @throws InputError for a missing or broken run folder, RenderUnavailable without OpenGL
RenderSummary render_run(const std::filesystem::path& run_directory, const std::filesystem::path& frames_directory,
                         const RenderOptions& options, const std::function<void(int, int)>& on_frame = {});

/// Renders frames one at a time as a run writes them (`sinew run --render`). The view is fixed
/// by the first frame: seen as render_run would see that frame alone, framing its bounding box
/// grown on every side by 35 % of its half-diagonal, so that a body moving within about a
/// third of its size stays in the picture; the colour range only grows (each image's bar shows
/// its range) unless options.range fixes it.
class LiveRenderer {
public:
    /// @throws RenderUnavailable without OpenGL
    LiveRenderer(const RenderOptions& options, std::filesystem::path frames_directory);
    /// Renders `vtu` (frame_NNNNN.vtu) to frames_directory/frame_NNNNN.png.
    void render(const std::filesystem::path& vtu);
    int frames() const { return m_frames; }
    double render_seconds() const { return m_seconds; }

private:
    RenderOptions m_options;
    std::filesystem::path m_directory;
    Renderer m_renderer;
    std::optional<BoundarySurface> m_boundary;
    std::optional<View> m_view;
    double m_min = 0, m_max = 0;
    std::vector<int> m_categories;
    int m_frames = 0;
    double m_seconds = 0;
};

}  // namespace sinew::render
