#pragma once
/// @file
/// The OpenGL surface renderer: a triangle surface coloured by a scalar field, with smooth
/// normals, a ground plane that receives a soft shadow, and a colour bar; offscreen into an
/// Image. One renderer serves `sinew render`, `sinew run --render` and the tests.
///
///     render::Renderer renderer(1280, 720);                    // headless OpenGL context
///     render::Surface surface{x, F, values, render::FieldLocation::VERTEX};
///     render::View view = render::view_of_box(lo, hi, 1280.0 / 720, Vec3::UnitY());
///     render::ColorScale scale{render::ColorMap::SEQUENTIAL, 0, max, "displacement (m)"};
///     render::write_png("frame.png", renderer.render(surface, view, scale));

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/render/camera.hpp>
#include <sinew/render/color_map.hpp>
#include <sinew/render/image.hpp>

namespace sinew::render {

/// Where the values of a surface's field live.
enum class FieldLocation {
    VERTEX,  ///< one value per vertex, interpolated across triangles
    FACE,    ///< one value per triangle, constant on it
};

/// What to draw: a triangle surface and a scalar field on it.
struct Surface {
    Points x;      ///< #V×3 vertex positions
    Triangles F;   ///< #F×3 triangles, counter-clockwise seen from outside
    VecX values;   ///< #V (VERTEX) or #F (FACE) values; empty: one neutral colour
    FieldLocation location = FieldLocation::VERTEX;
};

/// How values map to colours, and the colour bar that explains it.
struct ColorScale {
    ColorMap map = ColorMap::SEQUENTIAL;
    double min = 0;         ///< value at the bottom of the bar (SEQUENTIAL, DIVERGING)
    double max = 1;         ///< value at the top; max ≤ min colours everything as min
    std::string label;      ///< printed above the bar
    bool show_bar = true;
    std::vector<int> categories;  ///< CATEGORICAL: the ids the bar lists
};

/// Where the camera is and what the scene holds.
struct View {
    Camera camera;
    Vec3 up{0, 1, 0};  ///< unit world up direction: the ground plane's normal
    Vec3 lo{-1, -1, -1};  ///< box that holds every surface that will be drawn with this view
    Vec3 hi{1, 1, 1};     ///< (the whole run): the ground lies under it, the shadow map covers it
};

/// The default view of a box: a three-quarter view from above, mostly across its thinnest
/// horizontal extent (a beam from its long side), framed by frame_box.
/// @param up  world up (unit), e.g. (0, 1, 0) for gravity along −y
/// @param direction  overrides the viewing direction (target → eye) when set
View view_of_box(const Vec3& lo, const Vec3& hi, double aspect, const Vec3& up,
                 const std::optional<Vec3>& direction = std::nullopt);

/// Asks a Renderer to draw with the OpenGL 3.3 context current on the calling thread (a
/// window's) instead of creating its own headless one.
struct UseCurrentContext {};

/// Renders surfaces offscreen with OpenGL 3.3 (headless EGL, see OffscreenContext), or into
/// the window of an existing context (UseCurrentContext, then present()).
///
/// The output depends only on the inputs and the OpenGL implementation: the same surface and
/// view give the same bytes. Not thread-safe; use one renderer per thread.
class Renderer {
public:
    /// @param width, height  image size in pixels, 16…8192
    /// @param samples  multisampling (1: off, 4: smooth edges)
    /// @throws RenderUnavailable when there is no OpenGL; Error for a bad size
    Renderer(int width, int height, int samples = 4);
    /// The same, drawing with the context current on this thread, which must stay current
    /// (and alive) whenever the renderer is used or destroyed. width, height: its framebuffer's.
    Renderer(int width, int height, int samples, UseCurrentContext);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Draws `surface` seen through `view`, coloured by `scale`, with the colour bar.
    /// @throws Error when the field's size matches neither #V nor #F as its location says, or an
    ///         index is out of range
    Image render(const Surface& surface, const View& view, const ColorScale& scale);

    /// Draws `surface` as render() does, without the colour bar (it is drawn on the CPU), into
    /// the current context's default framebuffer (a window's back buffer, width × height).
    void present(const Surface& surface, const View& view, const ColorScale& scale);

    int width() const;
    int height() const;
    /// The OpenGL implementation, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 …".
    const std::string& device() const;

private:
    /// Both passes (shadow map, then the multisampled image) into the renderer's framebuffers.
    void draw(const Surface& surface, const View& view, const ColorScale& scale);

    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Per-corner normals of a surface: the area-weighted mean of the normals of the triangles
/// around each vertex that lie within `crease_degrees` of the corner's own triangle, so that
/// curved surfaces shade smoothly and a box keeps its edges.
/// @return #F*3 × 3 unit normals, corner (f, k) in row 3 f + k
Points corner_normals(const Points& x, const Triangles& F, double crease_degrees = 50);

/// Draws the colour bar of `scale` into `image` at its right edge (Renderer::render does).
void draw_color_bar(Image& image, const ColorScale& scale);

}  // namespace sinew::render
