#pragma once
/// @file
/// A scalar expression of a point (x, y, z), for per-element material fields evaluated at tet
/// centroids. Parsed by muParser (Debian's libmuparser): + − * / ^, comparisons (< <= > >= ==
/// !=, giving 1 or 0), && ||, the ternary c ? a : b, functions sin cos tan asin acos atan sinh
/// cosh tanh exp ln log10 sqrt abs min max sum avg sign rint, and the constants _pi and _e.
///
/// Example:
///     SpatialExpression stiffness("1e5 * (1 + 9 * ((x-0.5)^2 + y^2 + z^2 < 0.04))");
///     double E = stiffness(Vec3(0.5, 0, 0));   // 1e6 inside the ball, 1e5 outside

#include <memory>
#include <string>

#include <sinew/common/types.hpp>

namespace sinew::scene {

class SpatialExpression {
public:
    /// Parses `text`. Throws Error with muParser's message (and the position of the problem)
    /// for a syntax error or a name other than x, y, z and the built-in functions and constants.
    explicit SpatialExpression(const std::string& text);
    ~SpatialExpression();
    SpatialExpression(SpatialExpression&&) noexcept;
    SpatialExpression& operator=(SpatialExpression&&) noexcept;

    /// The value at point p (may be ±∞ or NaN, e.g. 1/x at x = 0: callers check). Not
    /// thread-safe: one expression evaluates one point at a time.
    double operator()(const Vec3& p) const;

    const std::string& text() const { return m_text; }

private:
    struct Parser;  // muParser's parser and the variables it reads, kept out of this header
    std::string m_text;
    std::unique_ptr<Parser> m_parser;
};

}  // namespace sinew::scene
