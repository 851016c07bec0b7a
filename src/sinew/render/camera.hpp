#pragma once
/// @file
/// A perspective camera and its automatic framing of a bounding box.

#include <Eigen/Core>

#include <sinew/common/types.hpp>

namespace sinew::render {

/// A perspective pinhole camera.
struct Camera {
    Vec3 eye{0, 0, 1};          ///< position
    Vec3 target{0, 0, 0};       ///< the point looked at (image centre)
    Vec3 up{0, 1, 0};           ///< world direction that appears upward in the image
    double fov_y_degrees = 30;  ///< vertical field of view
    double near = 0.01;         ///< clip distances, > 0
    double far = 100;

    /// The 4×4 world → view matrix (right-handed, looking down −z).
    Eigen::Matrix4d view() const;
    /// The 4×4 OpenGL projection matrix for width / height `aspect`.
    Eigen::Matrix4d projection(double aspect) const;
};

/// A camera that shows the whole box [lo, hi] with a margin, seen from `direction` (from the
/// target towards the eye; need not be unit) with `up` upward.
///
/// The distance is the least at which all eight corners of the box fit the field of view with
/// `margin` (1.1: 10 % spare), kept between half and all of the distance at which the box's
/// bounding sphere fits the smaller field of view; near and far enclose the sphere and a
/// ground plane around it.
/// @param lo, hi  the box corners (hi ≥ lo componentwise; a flat or point box is widened)
/// @param aspect  image width / height
Camera frame_box(const Vec3& lo, const Vec3& hi, double aspect, const Vec3& direction, const Vec3& up,
                 double fov_y_degrees = 30, double margin = 1.1);

}  // namespace sinew::render
