#pragma once
/// @file
/// A headless OpenGL 3.3 core context through EGL (Mesa: surfaceless platform, llvmpipe on a
/// machine without a GPU or a display), for rendering into framebuffer objects.

#include <memory>
#include <string>

#include <sinew/common/error.hpp>

namespace sinew::render {

/// The OpenGL stack cannot give a context here (no EGL library or vendor, no Mesa driver, no
/// OpenGL 3.3). The message says which step failed and which Debian packages provide it.
class RenderUnavailable : public Error {
public:
    using Error::Error;
};

/// An OpenGL 3.3 core context with no window, current on the constructing thread.
///
/// Tries EGL's surfaceless platform (EGL_MESA_platform_surfaceless) first and the default
/// display with a 1×1 pbuffer second. Not copyable; the context is destroyed with the object,
/// while the EGL display it was made on stays initialized for the rest of the process.
class OffscreenContext {
public:
    /// @throws RenderUnavailable when no context can be made
    OffscreenContext();
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    /// Makes the context current on the calling thread.
    void make_current() const;
    /// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6" or the like.
    const std::string& description() const { return m_description; }

private:
    struct Egl;
    std::unique_ptr<Egl> m_egl;
    std::string m_description;
};

}  // namespace sinew::render
