#pragma once
/// @file
/// Mouse picking for the viewer: the ray through a pixel, the first surface triangle it hits
/// and that triangle's vertex nearest to the hit, and the drag plane through a grabbed vertex.

#include <optional>

#include <sinew/common/types.hpp>
#include <sinew/render/camera.hpp>

namespace sinew::app {

struct Ray {
    Vec3 origin;
    Vec3 direction;  ///< unit
};

/// The ray from the camera through pixel (px, py) of a width × height window ((0, 0): top left).
Ray pixel_ray(const render::Camera& camera, double px, double py, int width, int height);

struct Pick {
    int vertex = -1;  ///< the hit triangle's vertex nearest to the hit point
    Vec3 hit;         ///< where the ray meets the surface
};

/// The first triangle of `F` (over positions q, interleaved 3 #V) that `ray` hits, if any.
std::optional<Pick> pick_vertex(const Ray& ray, const VecX& q, const Triangles& F);

/// Where `ray` meets the plane through `point` with normal `normal` (the camera's viewing
/// direction: a plane facing the camera); `point` itself when they are parallel.
Vec3 on_plane(const Ray& ray, const Vec3& point, const Vec3& normal);

}  // namespace sinew::app
