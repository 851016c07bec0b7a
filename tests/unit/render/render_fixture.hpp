#pragma once
/// @file
/// Shared pieces of the render tests: a renderer that skips the test (saying why) when this
/// machine has no OpenGL, and a small known surface.

#include <memory>

#include <gtest/gtest.h>

#include <sinew/render/offscreen_context.hpp>
#include <sinew/render/renderer.hpp>

namespace sinew::testing {

/// A renderer of width × height, or nullptr with `reason` set when OpenGL is unavailable.
inline std::unique_ptr<render::Renderer> try_renderer(int width, int height, std::string& reason, int samples = 4)
{
    try {
        return std::make_unique<render::Renderer>(width, height, samples);
    } catch (const render::RenderUnavailable& e) {
        reason = e.what();
        return nullptr;
    }
}

/// Binds a renderer to `var`, or skips the test naming why there is no OpenGL here.
#define SINEW_REQUIRE_RENDERER(var, width, height)                                                  \
    std::string var##_reason;                                                                       \
    const auto var = ::sinew::testing::try_renderer(width, height, var##_reason);                   \
    if (!var) GTEST_SKIP() << "no headless OpenGL on this machine: " << var##_reason

/// The closed surface of the box [lo, hi]: 8 vertices, 12 outward triangles.
inline render::Surface box_surface(const Vec3& lo, const Vec3& hi)
{
    render::Surface s;
    s.x.resize(8, 3);
    for (int i = 0; i < 8; ++i)
        s.x.row(i) = Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()).transpose();
    s.F.resize(12, 3);
    s.F << 0, 2, 1, 1, 2, 3,  // z = lo
        4, 5, 6, 5, 7, 6,     // z = hi
        0, 1, 4, 1, 5, 4,     // y = lo
        2, 6, 3, 3, 6, 7,     // y = hi
        0, 4, 2, 2, 4, 6,     // x = lo
        1, 3, 5, 3, 7, 5;     // x = hi
    return s;
}

}  // namespace sinew::testing
