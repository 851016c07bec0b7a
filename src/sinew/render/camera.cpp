#include <sinew/render/camera.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace sinew::render {

Eigen::Matrix4d Camera::view() const
{
    const Vec3 f = (target - eye).normalized();
    Vec3 s = f.cross(up);
    // An up parallel to the view direction would give no side vector: take any perpendicular.
    if (s.norm() < 1e-12) s = f.cross(std::abs(f.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
    s.normalize();
    const Vec3 u = s.cross(f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(eye);
    m(1, 3) = -u.dot(eye);
    m(2, 3) = f.dot(eye);
    return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const
{
    const double t = 1.0 / std::tan(0.5 * fov_y_degrees * std::numbers::pi / 180);
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = (far + near) / (near - far);
    p(2, 3) = 2 * far * near / (near - far);
    p(3, 2) = -1;
    return p;
}

Camera frame_box(const Vec3& lo, const Vec3& hi, double aspect, const Vec3& direction, const Vec3& up,
                 double fov_y_degrees, double margin)
{
    Camera camera;
    camera.target = 0.5 * (lo + hi);
    double radius = 0.5 * (hi - lo).norm();
    if (!(radius > 0)) radius = 1;
    const double half_fov = 0.5 * fov_y_degrees * std::numbers::pi / 180;
    // The smaller of the two half-angles bounds what fits.
    const double half_fit = aspect >= 1 ? half_fov : std::atan(std::tan(half_fov) * aspect);
    const Vec3 d = direction.norm() > 0 ? direction.normalized() : Vec3(1, 1, 1).normalized();
    camera.up = up;
    // The distance at which every corner of the box fits the field of view, with the margin;
    // never closer than the one at which the bounding sphere fits the smaller field (so a
    // turning body does not jump out of view), nor farther.
    const double tan_y = std::tan(half_fov);
    const double tan_x = tan_y * aspect;
    camera.eye = camera.target + d;
    const Eigen::Matrix4d view = camera.view();
    double distance = 0;
    for (int c = 0; c < 8; ++c) {
        const Vec3 p((c & 1 ? hi : lo).x(), (c & 2 ? hi : lo).y(), (c & 4 ? hi : lo).z());
        const Vec3 q = view.block<3, 3>(0, 0) * (p - camera.target);  // camera axes, z towards the eye
        distance = std::max({distance, q.z() + margin * std::abs(q.x()) / tan_x, q.z() + margin * std::abs(q.y()) / tan_y});
    }
    distance = std::clamp(distance, 0.5 * margin * radius / std::sin(half_fit), margin * radius / std::sin(half_fit));
    camera.eye = camera.target + distance * d;
    camera.fov_y_degrees = fov_y_degrees;
    camera.near = std::max(1e-4 * distance, distance - 4 * radius);
    camera.far = distance + 8 * radius;
    return camera;
}

}  // namespace sinew::render
