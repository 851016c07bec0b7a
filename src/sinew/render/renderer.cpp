#include <sinew/render/renderer.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/render/gl.hpp>
#include <sinew/render/offscreen_context.hpp>
#include <sinew/render/text.hpp>

namespace sinew::render {
namespace {

constexpr int SHADOW_SIZE = 2048;
constexpr std::array<float, 3> BACKGROUND = {0.925f, 0.933f, 0.945f};
constexpr std::array<float, 3> NEUTRAL = {0.80f, 0.62f, 0.52f};  // no field: a flesh tone

// Body and ground: Blinn–Phong with a sky/ground hemisphere ambient term and a shadow map
// filtered by 5×5 hardware-compared taps (percentage-closer filtering: a soft penumbra). The
// ground fades into the background with distance and carries a faint grid for scale.
constexpr const char* SCENE_VERTEX = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
uniform mat4 u_view_projection;
uniform mat4 u_light_matrix;
uniform float u_normal_offset;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_color;
out vec4 v_light;
void main() {
    v_position = a_position;
    v_normal = a_normal;
    v_color = a_color;
    v_light = u_light_matrix * vec4(a_position + u_normal_offset * a_normal, 1.0);
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

constexpr const char* SCENE_FRAGMENT = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec3 v_color;
in vec4 v_light;
uniform sampler2DShadow u_shadow;
uniform vec3 u_light_direction;
uniform vec3 u_eye;
uniform vec3 u_up;
uniform vec3 u_background;
uniform int u_ground;
uniform vec3 u_ground_center;
uniform float u_ground_radius;
uniform float u_grid_spacing;
uniform float u_shadow_spread;
out vec4 o_color;

float lit_fraction() {
    vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
    if (p.z >= 1.0) return 1.0;
    float sum = 0.0;
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            sum += texture(u_shadow, vec3(p.xy + vec2(i, j) * u_shadow_spread, p.z - 0.0005));
    return sum / 25.0;
}

void main() {
    float lit = lit_fraction();
    if (u_ground == 1) {
        vec3 d = v_position - u_ground_center;
        float r = length(d - dot(d, u_up) * u_up) / u_ground_radius;
        vec3 c = u_background * (0.97 - 0.42 * (1.0 - lit));
        // A faint grid, antialiased by its screen-space derivative.
        vec2 g = vec2(dot(d, normalize(cross(u_up, vec3(0.31, 0.52, 0.79)))),
                      dot(d, normalize(cross(u_up, cross(u_up, vec3(0.31, 0.52, 0.79))))));
        vec2 cell = abs(fract(g / u_grid_spacing - 0.5) - 0.5) / fwidth(g / u_grid_spacing);
        float line = 1.0 - min(min(cell.x, cell.y), 1.0);
        c *= 1.0 - 0.07 * line;
        o_color = vec4(mix(c, u_background, smoothstep(0.35, 1.0, r)), 1.0);
        return;
    }
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(u_eye - v_position);
    vec3 h = normalize(u_light_direction + v);
    float diffuse = max(dot(n, u_light_direction), 0.0);
    float specular = pow(max(dot(n, h), 0.0), 40.0) * 0.18;
    float hemisphere = 0.5 + 0.5 * dot(n, u_up);
    vec3 ambient = mix(vec3(0.30, 0.29, 0.28), vec3(0.46, 0.48, 0.52), hemisphere);
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
    // A weak unshadowed fill light from the viewer keeps faces turned from the key light legible.
    float fill = 0.22 * max(dot(n, v), 0.0);
    vec3 c = v_color * (ambient + 0.68 * diffuse * lit + fill) + vec3(specular * lit + rim);
    o_color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 1.1)), 1.0);
}
)";

constexpr const char* DEPTH_VERTEX = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_light_matrix;
void main() { gl_Position = u_light_matrix * vec4(a_position, 1.0); }
)";

constexpr const char* DEPTH_FRAGMENT = R"(#version 330 core
void main() {}
)";

GLuint compile(GLenum type, const char* source)
{
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        std::array<char, 4096> log{};
        glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
        glDeleteShader(shader);
        fail("render: a shader failed to compile: {}", log.data());
    }
    return shader;
}

GLuint link(const char* vertex, const char* fragment)
{
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        std::array<char, 4096> log{};
        glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
        glDeleteProgram(program);
        fail("render: a shader program failed to link: {}", log.data());
    }
    return program;
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

Eigen::Matrix4d orthographic(double half_width, double near, double far)
{
    Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
    p(0, 0) = 1 / half_width;
    p(1, 1) = 1 / half_width;
    p(2, 2) = -2 / (far - near);
    p(2, 3) = -(far + near) / (far - near);
    return p;
}

/// A unit vector perpendicular to the unit vector `n`.
Vec3 perpendicular(const Vec3& n)
{
    return n.cross(std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
}

/// The largest power of ten times 1, 2 or 5 not above `x` (> 0).
double nice_step(double x)
{
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= x) return m * p;
    return p;
}

std::string format_value(double v)
{
    if (v == 0) return "0";
    const double a = std::abs(v);
    if (a >= 1e-3 && a < 1e5) {
        std::string s = fmt::format("{:.4g}", v);
        return s;
    }
    return fmt::format("{:.2e}", v);
}

}  // namespace

struct Renderer::Impl {
    std::optional<OffscreenContext> context;  // empty: the caller's current context
    std::string description;
    int width = 0;
    int height = 0;
    int samples = 1;
    GLuint scene_program = 0;
    GLuint depth_program = 0;
    GLuint body_vao = 0, body_vbo = 0;
    GLuint ground_vao = 0, ground_vbo = 0;
    GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
    GLuint resolve_fbo = 0, resolve_color = 0;
    GLuint shadow_fbo = 0, shadow_texture = 0;

    Impl(int w, int h, int s, bool own_context) : width(w), height(h), samples(s)
    {
        if (own_context) {
            context.emplace();
            description = context->description();
        } else {
            const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
            const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
            if (renderer == nullptr || version == nullptr)
                throw RenderUnavailable("render: no OpenGL context is current on this thread");
            description = fmt::format("{}, OpenGL {}", renderer, version);
        }
        scene_program = link(SCENE_VERTEX, SCENE_FRAGMENT);
        depth_program = link(DEPTH_VERTEX, DEPTH_FRAGMENT);
        for (auto [vao, vbo] : {std::pair{&body_vao, &body_vbo}, std::pair{&ground_vao, &ground_vbo}}) {
            glGenVertexArrays(1, vao);
            glGenBuffers(1, vbo);
            glBindVertexArray(*vao);
            glBindBuffer(GL_ARRAY_BUFFER, *vbo);
            for (GLuint a = 0; a < 3; ++a) {
                glEnableVertexAttribArray(a);
                glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                                      reinterpret_cast<const void*>(static_cast<std::uintptr_t>(3 * a * sizeof(float))));
            }
        }
        glBindVertexArray(0);

        GLint max_samples = 1;
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
        samples = std::clamp(samples, 1, std::max(1, max_samples));
        glGenFramebuffers(1, &msaa_fbo);
        glGenRenderbuffers(1, &msaa_color);
        glGenRenderbuffers(1, &msaa_depth);
        glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
        glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
        glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
        check_framebuffer("image");

        glGenFramebuffers(1, &resolve_fbo);
        glGenRenderbuffers(1, &resolve_color);
        glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
        glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
        check_framebuffer("resolve");

        glGenTextures(1, &shadow_texture);
        glBindTexture(GL_TEXTURE_2D, shadow_texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, SHADOW_SIZE, SHADOW_SIZE, 0, GL_DEPTH_COMPONENT,
                     GL_UNSIGNED_INT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
        const float border[4] = {1, 1, 1, 1};
        glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        glGenFramebuffers(1, &shadow_fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture, 0);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        check_framebuffer("shadow map");
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }

    ~Impl()
    {
        glDeleteProgram(scene_program);
        glDeleteProgram(depth_program);
        glDeleteVertexArrays(1, &body_vao);
        glDeleteVertexArrays(1, &ground_vao);
        glDeleteBuffers(1, &body_vbo);
        glDeleteBuffers(1, &ground_vbo);
        glDeleteFramebuffers(1, &msaa_fbo);
        glDeleteFramebuffers(1, &resolve_fbo);
        glDeleteFramebuffers(1, &shadow_fbo);
        glDeleteRenderbuffers(1, &msaa_color);
        glDeleteRenderbuffers(1, &msaa_depth);
        glDeleteRenderbuffers(1, &resolve_color);
        glDeleteTextures(1, &shadow_texture);
    }

    static void check_framebuffer(const char* what)
    {
        const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE)
            throw RenderUnavailable(fmt::format("render: the OpenGL {} framebuffer is incomplete (status 0x{:x})",
                                                what, status));
    }

    void set_matrix(GLuint program, const char* name, const Eigen::Matrix4d& m) const
    {
        const Eigen::Matrix4f f = to_float(m);  // column-major, as OpenGL wants
        glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
    }
    static void set_vec3(GLuint program, const char* name, const Vec3& v)
    {
        glUniform3f(glGetUniformLocation(program, name), static_cast<float>(v.x()), static_cast<float>(v.y()),
                    static_cast<float>(v.z()));
    }
};

View view_of_box(const Vec3& lo, const Vec3& hi, double aspect, const Vec3& up, const std::optional<Vec3>& direction)
{
    View view;
    view.up = up.normalized();
    view.lo = lo;
    view.hi = hi;
    Vec3 d;
    if (direction) {
        d = *direction;
    } else {
        // Look across the thinnest horizontal axis, so a beam is seen from its long side, in a
        // three-quarter view from above: what is in front (a held end) hides little behind it.
        const Vec3 extent = hi - lo;
        int front = -1;
        for (int a = 0; a < 3; ++a) {
            if (std::abs(view.up[a]) > 0.9) continue;
            if (front < 0 || extent[a] < extent[front]) front = a;
        }
        const Vec3 f = Vec3::Unit(front);
        const Vec3 side = view.up.cross(f).normalized();
        d = f + 0.6 * view.up + 0.7 * side;
    }
    // Fit to 70 % of the width: the colour bar takes the right edge.
    view.camera = frame_box(lo, hi, 0.7 * aspect, d, view.up);
    return view;
}

Points corner_normals(const Points& x, const Triangles& F, double crease_degrees)
{
    const Eigen::Index nf = F.rows();
    Points face_normal(nf, 3);  // area-weighted (length = 2 × area)
    for (Eigen::Index f = 0; f < nf; ++f) {
        const Vec3 a = x.row(F(f, 0)), b = x.row(F(f, 1)), c = x.row(F(f, 2));
        face_normal.row(f) = (b - a).cross(c - a);
    }
    // Faces around each vertex, in CSR form.
    std::vector<int> start(static_cast<std::size_t>(x.rows()) + 1, 0);
    for (Eigen::Index f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(F(f, k)) + 1];
    for (std::size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
    std::vector<int> faces(static_cast<std::size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (Eigen::Index f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(F(f, k))]++)] = static_cast<int>(f);

    const double cos_crease = std::cos(crease_degrees * std::numbers::pi / 180);
    Points normals(3 * nf, 3);
    for (Eigen::Index f = 0; f < nf; ++f) {
        const Vec3 own = face_normal.row(f);
        const double own_norm = own.norm();
        for (int k = 0; k < 3; ++k) {
            const auto v = static_cast<std::size_t>(F(f, k));
            Vec3 sum = Vec3::Zero();
            for (int i = start[v]; i < start[v + 1]; ++i) {
                const Vec3 other = face_normal.row(faces[static_cast<std::size_t>(i)]);
                const double n = other.norm();
                if (own_norm == 0 || n == 0 || other.dot(own) >= cos_crease * n * own_norm) sum += other;
            }
            if (sum.norm() == 0) sum = own_norm > 0 ? own : Vec3::UnitZ();
            normals.row(3 * f + k) = sum.normalized();
        }
    }
    return normals;
}

Renderer::Renderer(int width, int height, int samples)
{
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        fail("render: image size {}×{} is outside 16…8192 pixels", width, height);
    m_impl = std::make_unique<Impl>(width, height, samples, true);
}

Renderer::Renderer(int width, int height, int samples, UseCurrentContext)
{
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        fail("render: image size {}×{} is outside 16…8192 pixels", width, height);
    m_impl = std::make_unique<Impl>(width, height, samples, false);
}

Renderer::~Renderer() = default;

int Renderer::width() const { return m_impl->width; }
int Renderer::height() const { return m_impl->height; }
const std::string& Renderer::device() const { return m_impl->description; }

Image Renderer::render(const Surface& surface, const View& view, const ColorScale& scale)
{
    Impl& gl = *m_impl;
    draw(surface, view, scale);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.resolve_fbo);
    glBlitFramebuffer(0, 0, gl.width, gl.height, 0, 0, gl.width, gl.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.resolve_fbo);
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(gl.width) * static_cast<std::size_t>(gl.height) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, gl.width, gl.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (const GLenum error = glGetError(); error != GL_NO_ERROR) fail("render: OpenGL error 0x{:x}", error);

    Image image(gl.width, gl.height);
    for (int y = 0; y < gl.height; ++y) {  // OpenGL's rows run bottom to top
        const std::uint8_t* row = rgba.data() + 4 * static_cast<std::size_t>(gl.width) * static_cast<std::size_t>(gl.height - 1 - y);
        for (int x = 0; x < gl.width; ++x)
            for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = row[4 * x + c];
    }
    if (scale.show_bar) draw_color_bar(image, scale);
    return image;
}

void Renderer::present(const Surface& surface, const View& view, const ColorScale& scale)
{
    Impl& gl = *m_impl;
    draw(surface, view, scale);
    // Resolving the multisampled image straight into the window's single-sampled back buffer.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, gl.width, gl.height, 0, 0, gl.width, gl.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (const GLenum error = glGetError(); error != GL_NO_ERROR) fail("render: OpenGL error 0x{:x}", error);
}

void Renderer::draw(const Surface& surface, const View& view, const ColorScale& scale)
{
    Impl& gl = *m_impl;
    if (gl.context) gl.context->make_current();
    const Eigen::Index nv = surface.x.rows();
    const Eigen::Index nf = surface.F.rows();
    if (nf > 0 && (surface.F.minCoeff() < 0 || surface.F.maxCoeff() >= nv))
        fail("render: a triangle's vertex index lies outside the {} vertices", nv);
    const Eigen::Index expected = surface.location == FieldLocation::VERTEX ? nv : nf;
    if (surface.values.size() != 0 && surface.values.size() != expected)
        fail("render: the field has {} values for {} {}", surface.values.size(), expected,
             surface.location == FieldLocation::VERTEX ? "vertices" : "triangles");

    // Coordinates relative to the scene's centre keep float precision wherever the body is.
    const Vec3 origin = 0.5 * (view.lo + view.hi);
    const double radius = std::max(0.5 * (view.hi - view.lo).norm(), 1e-9);
    const Vec3 up = view.up.normalized();

    auto color = [&](Eigen::Index f, int k) -> Color {
        if (surface.values.size() == 0) return {NEUTRAL[0], NEUTRAL[1], NEUTRAL[2]};
        const double v = surface.location == FieldLocation::VERTEX ? surface.values[surface.F(f, k)] : surface.values[f];
        if (scale.map == ColorMap::CATEGORICAL) return color_of(scale.map, v);
        const double t = scale.max > scale.min ? (v - scale.min) / (scale.max - scale.min) : 0.0;
        return color_of(scale.map, t);
    };
    const Points normals = corner_normals(surface.x, surface.F);
    std::vector<float> body(static_cast<std::size_t>(27 * nf));
    for (Eigen::Index f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            float* out = body.data() + 27 * f + 9 * k;
            const Vec3 p = surface.x.row(surface.F(f, k)).transpose() - origin;
            const Color c = color(f, k);
            for (int i = 0; i < 3; ++i) {
                out[i] = static_cast<float>(p[i]);
                out[3 + i] = static_cast<float>(normals(3 * f + k, i));
                out[6 + i] = c[static_cast<std::size_t>(i)];
            }
        }

    // The ground: a square under the scene box, a little below its lowest point.
    double lowest = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p((corner & 1 ? view.hi : view.lo).x(), (corner & 2 ? view.hi : view.lo).y(),
                     (corner & 4 ? view.hi : view.lo).z());
        lowest = std::min(lowest, (p - origin).dot(up));
    }
    const Vec3 ground_center = (lowest - 0.01 * radius) * up;
    const double ground_radius = 4 * radius;
    const Vec3 e1 = perpendicular(up);
    const Vec3 e2 = up.cross(e1);
    std::vector<float> ground;
    for (const auto& [s, t] : std::array<std::pair<double, double>, 6>{{{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}}}) {
        const Vec3 p = ground_center + ground_radius * (s * e1 + t * e2);
        for (int i = 0; i < 3; ++i) ground.push_back(static_cast<float>(p[i]));
        for (int i = 0; i < 3; ++i) ground.push_back(static_cast<float>(up[i]));
        for (int i = 0; i < 3; ++i) ground.push_back(BACKGROUND[static_cast<std::size_t>(i)]);
    }
    // e1 × e2 = up only if the quad's winding faces up; it is drawn two-sided anyway.

    // Camera and light, both relative to the origin.
    Camera camera = view.camera;
    camera.eye -= origin;
    camera.target -= origin;
    const double aspect = static_cast<double>(gl.width) / gl.height;
    const Eigen::Matrix4d view_projection = camera.projection(aspect) * camera.view();
    Vec3 towards_camera = camera.eye - camera.target;
    towards_camera -= towards_camera.dot(up) * up;
    if (towards_camera.norm() < 1e-12) towards_camera = e1;
    towards_camera.normalize();
    const Vec3 right = towards_camera.cross(up).normalized();
    // Key light from above, a little from the viewer's left and front: shadows fall behind
    // and to the right, where the ground shows them.
    const Vec3 light_direction = (1.7 * up - 0.6 * right + 0.9 * towards_camera).normalized();
    Camera light;
    light.eye = 3 * radius * light_direction;
    light.target = Vec3::Zero();
    light.up = perpendicular(light_direction);
    const Eigen::Matrix4d light_matrix = orthographic(1.05 * radius, 0.5 * radius, 8 * radius) * light.view();
    const double texel = 2.1 * radius / SHADOW_SIZE;

    glBindBuffer(GL_ARRAY_BUFFER, gl.body_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(body.size() * sizeof(float)), body.data(), GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, gl.ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ground.size() * sizeof(float)), ground.data(), GL_STREAM_DRAW);

    // Pass 1: depth from the light.
    glBindFramebuffer(GL_FRAMEBUFFER, gl.shadow_fbo);
    glViewport(0, 0, SHADOW_SIZE, SHADOW_SIZE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    glUseProgram(gl.depth_program);
    gl.set_matrix(gl.depth_program, "u_light_matrix", light_matrix);
    glBindVertexArray(gl.body_vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * nf));
    glDisable(GL_POLYGON_OFFSET_FILL);

    // Pass 2: ground, then body, multisampled.
    glBindFramebuffer(GL_FRAMEBUFFER, gl.msaa_fbo);
    glViewport(0, 0, gl.width, gl.height);
    glClearColor(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const GLuint p = gl.scene_program;
    glUseProgram(p);
    gl.set_matrix(p, "u_view_projection", view_projection);
    gl.set_matrix(p, "u_light_matrix", light_matrix);
    Impl::set_vec3(p, "u_light_direction", light_direction);
    Impl::set_vec3(p, "u_eye", camera.eye);
    Impl::set_vec3(p, "u_up", up);
    Impl::set_vec3(p, "u_background", Vec3(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2]));
    Impl::set_vec3(p, "u_ground_center", ground_center);
    glUniform1f(glGetUniformLocation(p, "u_ground_radius"), static_cast<float>(ground_radius));
    glUniform1f(glGetUniformLocation(p, "u_grid_spacing"), static_cast<float>(nice_step(radius / 2)));
    glUniform1f(glGetUniformLocation(p, "u_shadow_spread"), static_cast<float>(2.5 / SHADOW_SIZE));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl.shadow_texture);
    glUniform1i(glGetUniformLocation(p, "u_shadow"), 0);

    glUniform1i(glGetUniformLocation(p, "u_ground"), 1);
    glUniform1f(glGetUniformLocation(p, "u_normal_offset"), 0.0f);
    glBindVertexArray(gl.ground_vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glUniform1i(glGetUniformLocation(p, "u_ground"), 0);
    glUniform1f(glGetUniformLocation(p, "u_normal_offset"), static_cast<float>(1.5 * texel));
    glBindVertexArray(gl.body_vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * nf));
    glBindVertexArray(0);
}

void draw_color_bar(Image& image, const ColorScale& scale)
{
    const int unit = std::max(1, image.height / 360);  // font scale: 2 at 720 lines
    const int bar_width = 12 * unit;
    const int bar_height = image.height / 2;
    const int x0 = image.width - bar_width - 20 * unit - text_width("-0.000e+00", unit);
    const int y0 = (image.height - bar_height) / 2;
    const std::array<std::uint8_t, 3> ink = {40, 42, 48};
    auto to_byte = [](float c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255)); };
    auto fill = [&](int xa, int ya, int xb, int yb, std::array<std::uint8_t, 3> c) {
        for (int y = std::max(ya, 0); y < std::min(yb, image.height); ++y)
            for (int x = std::max(xa, 0); x < std::min(xb, image.width); ++x) {
                std::uint8_t* p = image.pixel(x, y);
                p[0] = c[0];
                p[1] = c[1];
                p[2] = c[2];
            }
    };
    if (!scale.label.empty()) {
        const int w = text_width(scale.label, unit);
        draw_text(image, std::min(x0, image.width - w - 4 * unit), y0 - text_height(unit) - 8 * unit, scale.label,
                  unit, ink);
    }
    fill(x0 - unit, y0 - unit, x0 + bar_width + unit, y0 + bar_height + unit, ink);  // frame
    if (scale.map == ColorMap::CATEGORICAL) {
        const int n = std::max<int>(1, static_cast<int>(scale.categories.size()));
        for (int i = 0; i < n; ++i) {
            const int ya = y0 + bar_height * i / n;
            const int yb = y0 + bar_height * (i + 1) / n;
            const int id = scale.categories.empty() ? 0 : scale.categories[static_cast<std::size_t>(i)];
            const Color c = color_of(scale.map, id);
            fill(x0, ya, x0 + bar_width, yb, {to_byte(c[0]), to_byte(c[1]), to_byte(c[2])});
            draw_text(image, x0 + bar_width + 6 * unit, (ya + yb - text_height(unit)) / 2, std::to_string(id), unit, ink);
        }
        return;
    }
    for (int y = 0; y < bar_height; ++y) {
        const double t = 1.0 - (y + 0.5) / bar_height;  // top = max
        const Color c = color_of(scale.map, t);
        fill(x0, y0 + y, x0 + bar_width, y0 + y + 1, {to_byte(c[0]), to_byte(c[1]), to_byte(c[2])});
    }
    for (int i = 0; i <= 4; ++i) {
        const double t = i / 4.0;
        const int y = y0 + static_cast<int>(std::lround((1 - t) * (bar_height - 1)));
        fill(x0 + bar_width, y, x0 + bar_width + 4 * unit, y + unit, ink);
        const double value = scale.min + t * (scale.max - scale.min);
        draw_text(image, x0 + bar_width + 6 * unit, y - text_height(unit) / 2, format_value(value), unit, ink);
    }
}

}  // namespace sinew::render
