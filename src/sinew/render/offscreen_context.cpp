#include <sinew/render/offscreen_context.hpp>

#include <cstring>
#include <string>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <fmt/format.h>

#include <sinew/render/gl.hpp>

namespace sinew::render {

struct OffscreenContext::Egl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLSurface surface = EGL_NO_SURFACE;
    EGLContext context = EGL_NO_CONTEXT;
};

namespace {

constexpr const char* PACKAGES = "Debian: libegl1 libgl1-mesa-dri (libegl-dev to build)";

bool has_extension(const char* extensions, const char* name)
{
    if (!extensions) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(extensions, name); p; p = std::strstr(p + n, name))
        if ((p == extensions || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

EGLContext create_core_context(EGLDisplay display, EGLConfig config)
{
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    return eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
}

/// The process's EGL display, initialized on first use and never terminated. eglTerminate makes
/// Mesa unload its driver, so a display per context would load the driver again for every
/// render (the run's frames, the tests) and leave the driver's allocations to LeakSanitizer as
/// leaks of an unloaded, unnamed library. EGL keeps one display per platform anyway.
struct SharedDisplay {
    EGLDisplay display = EGL_NO_DISPLAY;
    bool surfaceless = false;
    std::string error;  // why there is no display, when there is none
};

SharedDisplay open_display()
{
    SharedDisplay shared;
    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (get_platform_display) {
            shared.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            shared.surfaceless = shared.display != EGL_NO_DISPLAY && eglInitialize(shared.display, nullptr, nullptr);
            if (!shared.surfaceless) shared.display = EGL_NO_DISPLAY;
        }
    }
    if (!shared.surfaceless) {
        shared.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        if (shared.display == EGL_NO_DISPLAY || !eglInitialize(shared.display, nullptr, nullptr)) {
            shared.error = fmt::format(
                "no OpenGL available for rendering: EGL found no display (error 0x{:x}); an EGL vendor "
                "library and Mesa's drivers are needed ({})", eglGetError(), PACKAGES);
            shared.display = EGL_NO_DISPLAY;
        }
    }
    return shared;
}

const SharedDisplay& shared_display()
{
    static const SharedDisplay shared = open_display();  // initialized once, thread-safe
    return shared;
}

}  // namespace

OffscreenContext::OffscreenContext() : m_egl(std::make_unique<Egl>())
{
    Egl& egl = *m_egl;
    const SharedDisplay& shared = shared_display();
    if (shared.display == EGL_NO_DISPLAY) throw RenderUnavailable(shared.error);
    egl.display = shared.display;
    const bool surfaceless = shared.surfaceless;
    // The bound API is per thread, so every context binds it.
    if (!eglBindAPI(EGL_OPENGL_API))
        throw RenderUnavailable(fmt::format("no OpenGL available for rendering: EGL does not offer desktop "
                                            "OpenGL (error 0x{:x}; {})", eglGetError(), PACKAGES));
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    eglChooseConfig(egl.display, config_attributes, &config, 1, &num_configs);
    const char* display_extensions = eglQueryString(egl.display, EGL_EXTENSIONS);
    const bool configless = has_extension(display_extensions, "EGL_KHR_no_config_context") ||
                            has_extension(display_extensions, "EGL_MESA_configless_context");
    if (num_configs > 0) {
        const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        // Surfaceless contexts need no surface; a pbuffer keeps other platforms happy.
        if (!surfaceless || !has_extension(display_extensions, "EGL_KHR_surfaceless_context"))
            egl.surface = eglCreatePbufferSurface(egl.display, config, pbuffer_attributes);
        egl.context = create_core_context(egl.display, config);
    } else if (configless) {
        egl.context = create_core_context(egl.display, EGL_NO_CONFIG_KHR);
    }
    if (egl.context == EGL_NO_CONTEXT) {
        const EGLint error = eglGetError();
        if (egl.surface != EGL_NO_SURFACE) eglDestroySurface(egl.display, egl.surface);
        throw RenderUnavailable(fmt::format("no OpenGL available for rendering: EGL could not create an OpenGL "
                                            "3.3 core context (error 0x{:x}; {})", error, PACKAGES));
    }
    make_current();
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    m_description = fmt::format("{}, OpenGL {}", renderer ? renderer : "?", version ? version : "?");
}

OffscreenContext::~OffscreenContext()
{
    eglMakeCurrent(m_egl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(m_egl->display, m_egl->context);
    if (m_egl->surface != EGL_NO_SURFACE) eglDestroySurface(m_egl->display, m_egl->surface);
}

void OffscreenContext::make_current() const
{
    if (!eglMakeCurrent(m_egl->display, m_egl->surface, m_egl->surface, m_egl->context))
        throw RenderUnavailable(
            fmt::format("no OpenGL available for rendering: eglMakeCurrent failed (error 0x{:x})", eglGetError()));
}

}  // namespace sinew::render
