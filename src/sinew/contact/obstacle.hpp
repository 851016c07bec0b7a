#pragma once
/// @file
/// Kinematic obstacles the body's surface vertices must not touch: half-spaces, spheres,
/// boxes, triangle meshes. Each is defined in its own frame and placed by a rigid pose that
/// the simulation updates along the obstacle's keyframes.

#include <memory>
#include <string_view>

#include <sinew/common/types.hpp>

namespace sinew::contact {

/// The distance from a point to an obstacle and its first two derivatives in the point.
struct Proximity {
    double distance = 0;           ///< > 0 outside; ≤ 0 means touching or penetrating
    Vec3 gradient = Vec3::Zero();  ///< ∂d/∂p (the outward unit normal at the closest point)
    Mat3 hessian = Mat3::Zero();   ///< ∂²d/∂p²
    Vec3 closest = Vec3::Zero();   ///< closest point on the obstacle (world frame)
};

/// A rigid placement x_world = R x_local + t.
struct Pose {
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
};

class Obstacle {
public:
    virtual ~Obstacle() = default;

    virtual std::string_view kind() const = 0;

    /// The proximity of world point p if its distance is below `cutoff`; false otherwise.
    bool proximity(const Vec3& p, double cutoff, Proximity& out) const;

    /// A cheap lower bound of world point p's distance (0 where the obstacle has none), so a
    /// search for the smallest distance of many points can order them and skip those that
    /// cannot come closer than one found.
    double distance_lower_bound(const Vec3& p) const;

    /// The first time of impact along the segment: the smallest s ∈ [0, 1] where p + s·dp
    /// touches the obstacle (so p + σ·dp has positive distance for every σ < s), and +∞ when
    /// the segment never touches it, so that a segment ending on the surface (s = 1) is told
    /// from one that stays clear. World frame.
    double time_of_impact(const Vec3& p, const Vec3& dp) const;

    const Pose& pose() const { return m_pose; }
    void set_pose(const Pose& pose) { m_pose = pose; }

protected:
    /// The same in the obstacle's own frame.
    virtual bool local_proximity(const Vec3& p, double cutoff, Proximity& out) const = 0;
    virtual double local_time_of_impact(const Vec3& p, const Vec3& dp) const = 0;
    virtual double local_distance_lower_bound(const Vec3& /*p*/) const { return 0; }

private:
    Pose m_pose;
};

/// {x : (x − point)·normal ≥ 0} is free space; the plane through `point` is the obstacle's
/// surface (the ground is a half-space with normal +y).
std::unique_ptr<Obstacle> make_half_space(const Vec3& point, const Vec3& normal);

/// A solid ball the body stays outside of.
std::unique_ptr<Obstacle> make_sphere(const Vec3& center, double radius);

/// A solid axis-aligned box (in its own frame) the body stays outside of.
std::unique_ptr<Obstacle> make_box(const Vec3& min_corner, const Vec3& max_corner);

/// A triangle surface (open or closed) the body's vertices may not cross. Its distance is
/// unsigned: the body starts on one side and continuous collision checks keep it there.
/// @param V  #V×3 vertices;  @param F  #F×3 triangles
std::unique_ptr<Obstacle> make_triangle_mesh(const Points& V, const Triangles& F);

}  // namespace sinew::contact
