#include "picking.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace sinew::app {

Ray pixel_ray(const render::Camera& camera, double px, double py, int width, int height)
{
    const Eigen::Matrix4d inverse =
        (camera.projection(static_cast<double>(width) / height) * camera.view()).inverse();
    const double x = 2 * (px + 0.5) / width - 1;   // normalized device coordinates
    const double y = 1 - 2 * (py + 0.5) / height;  // (the window's rows run top to bottom)
    auto unproject = [&](double z) {
        const Eigen::Vector4d p = inverse * Eigen::Vector4d(x, y, z, 1);
        return Vec3(p.head<3>() / p.w());
    };
    const Vec3 near = unproject(-1);
    const Vec3 far = unproject(1);
    return {near, (far - near).normalized()};
}

std::optional<Pick> pick_vertex(const Ray& ray, const VecX& q, const Triangles& F)
{
    auto x = [&](int v) { return Vec3(q.segment<3>(3 * v)); };
    double best = std::numeric_limits<double>::infinity();
    std::optional<Pick> pick;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        // Möller–Trumbore, both sides of the triangle.
        const Vec3 a = x(F(f, 0));
        const Vec3 e1 = x(F(f, 1)) - a;
        const Vec3 e2 = x(F(f, 2)) - a;
        const Vec3 p = ray.direction.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-300) continue;
        const Vec3 s = ray.origin - a;
        const double u = s.dot(p) / det;
        if (u < 0 || u > 1) continue;
        const Vec3 qv = s.cross(e1);
        const double v = ray.direction.dot(qv) / det;
        if (v < 0 || u + v > 1) continue;
        const double t = e2.dot(qv) / det;
        if (t <= 0 || t >= best) continue;
        best = t;
        const Vec3 hit = ray.origin + t * ray.direction;
        Pick candidate{F(f, 0), hit};
        for (int k = 1; k < 3; ++k)
            if ((x(F(f, k)) - hit).squaredNorm() < (x(candidate.vertex) - hit).squaredNorm()) candidate.vertex = F(f, k);
        pick = candidate;
    }
    return pick;
}

Vec3 on_plane(const Ray& ray, const Vec3& point, const Vec3& normal)
{
    const double denominator = ray.direction.dot(normal);
    if (std::abs(denominator) < 1e-12) return point;
    return ray.origin + ((point - ray.origin).dot(normal) / denominator) * ray.direction;
}

}  // namespace sinew::app
