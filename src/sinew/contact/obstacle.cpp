#include <sinew/contact/obstacle.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include <sinew/common/error.hpp>

namespace sinew::contact {
namespace {

/// What time_of_impact() returns for a segment that never touches the obstacle.
constexpr double NO_IMPACT = std::numeric_limits<double>::infinity();

/// s as a time of impact along a segment: s itself within it (s ≤ 1, the end included),
/// NO_IMPACT beyond it.
double within_segment(double s) { return s <= 1 ? s : NO_IMPACT; }

}  // namespace

bool Obstacle::proximity(const Vec3& p, double cutoff, Proximity& out) const
{
    const Vec3 local = m_pose.R.transpose() * (p - m_pose.t);
    if (!local_proximity(local, cutoff, out)) return false;
    out.gradient = m_pose.R * out.gradient;
    out.hessian = m_pose.R * out.hessian * m_pose.R.transpose();
    out.closest = m_pose.R * out.closest + m_pose.t;
    return true;
}

double Obstacle::distance_lower_bound(const Vec3& p) const
{
    return local_distance_lower_bound(m_pose.R.transpose() * (p - m_pose.t));
}

double Obstacle::time_of_impact(const Vec3& p, const Vec3& dp) const
{
    return local_time_of_impact(m_pose.R.transpose() * (p - m_pose.t), m_pose.R.transpose() * dp);
}

namespace {

class HalfSpace final : public Obstacle {
public:
    HalfSpace(const Vec3& point, const Vec3& normal) : m_point(point), m_normal(normal.normalized())
    {
        if (!(normal.norm() > 0)) fail("half-space normal must not be zero");
    }
    std::string_view kind() const override { return "half_space"; }

protected:
    bool local_proximity(const Vec3& p, double cutoff, Proximity& out) const override
    {
        const double d = m_normal.dot(p - m_point);
        if (d >= cutoff) return false;
        out = {d, m_normal, Mat3::Zero(), p - d * m_normal};
        return true;
    }
    double local_time_of_impact(const Vec3& p, const Vec3& dp) const override
    {
        const double d = m_normal.dot(p - m_point);
        const double approach = -m_normal.dot(dp);
        if (d <= 0) return 0;
        if (approach <= 0) return NO_IMPACT;
        return within_segment(d / approach);
    }

private:
    Vec3 m_point;
    Vec3 m_normal;
};

class Sphere final : public Obstacle {
public:
    Sphere(const Vec3& center, double radius) : m_center(center), m_radius(radius)
    {
        if (!(radius > 0)) fail("sphere radius must be > 0, got {}", radius);
    }
    std::string_view kind() const override { return "sphere"; }

protected:
    bool local_proximity(const Vec3& p, double cutoff, Proximity& out) const override
    {
        const Vec3 r = p - m_center;
        const double length = r.norm();
        const double d = length - m_radius;
        if (d >= cutoff) return false;
        const Vec3 u = length > 0 ? Vec3(r / length) : Vec3::UnitY();
        out.distance = d;
        out.gradient = u;
        out.hessian = length > 0 ? Mat3((Mat3::Identity() - u * u.transpose()) / length) : Mat3::Zero();
        out.closest = m_center + m_radius * u;
        return true;
    }
    double local_time_of_impact(const Vec3& p, const Vec3& dp) const override
    {
        const Vec3 r = p - m_center;
        const double c = r.squaredNorm() - m_radius * m_radius;
        if (c <= 0) return 0;
        const double a = dp.squaredNorm();
        const double b = r.dot(dp);
        if (a == 0 || b >= 0) return NO_IMPACT;
        const double discriminant = b * b - a * c;
        if (discriminant < 0) return NO_IMPACT;
        const double s = (-b - std::sqrt(discriminant)) / a;
        return within_segment(std::max(s, 0.0));
    }

private:
    Vec3 m_center;
    double m_radius;
};

class Box final : public Obstacle {
public:
    Box(const Vec3& lo, const Vec3& hi) : m_center((lo + hi) / 2), m_half((hi - lo) / 2)
    {
        if ((hi - lo).minCoeff() <= 0) fail("box max must exceed min in every coordinate");
    }
    std::string_view kind() const override { return "box"; }

protected:
    bool local_proximity(const Vec3& p, double cutoff, Proximity& out) const override
    {
        const Vec3 q = p - m_center;
        const Vec3 excess = q.cwiseAbs() - m_half;
        if (excess.maxCoeff() <= 0) {  // inside: the nearest face, negative distance
            int axis = 0;
            excess.maxCoeff(&axis);
            out.distance = excess[axis];
            out.gradient = Vec3::Zero();
            out.gradient[axis] = q[axis] >= 0 ? 1 : -1;
            out.hessian.setZero();
            out.closest = p + out.gradient * (-out.distance);
            return true;
        }
        Vec3 outside = Vec3::Zero();
        Mat3 projector = Mat3::Zero();
        for (int i = 0; i < 3; ++i)
            if (excess[i] > 0) {
                outside[i] = q[i] >= 0 ? excess[i] : -excess[i];
                projector(i, i) = 1;
            }
        const double d = outside.norm();
        if (d >= cutoff) return false;
        const Vec3 g = outside / d;
        out.distance = d;
        out.gradient = g;
        // Face regions are flat (one positive excess); edge and corner regions are the
        // distance to a line or a point in the axes that exceed.
        out.hessian = projector.trace() > 1 ? Mat3((projector - g * g.transpose()) / d) : Mat3::Zero();
        out.closest = p - outside;
        return true;
    }
    double local_time_of_impact(const Vec3& p, const Vec3& dp) const override
    {
        const Vec3 q = p - m_center;
        if ((q.cwiseAbs() - m_half).maxCoeff() <= 0) return 0;
        // Slab test of the segment q + s·dp, s ∈ [0, 1].
        double enter = 0, exit = 1;
        for (int i = 0; i < 3; ++i) {
            if (dp[i] == 0) {
                if (std::abs(q[i]) > m_half[i]) return NO_IMPACT;
                continue;
            }
            double s0 = (-m_half[i] - q[i]) / dp[i];
            double s1 = (m_half[i] - q[i]) / dp[i];
            if (s0 > s1) std::swap(s0, s1);
            enter = std::max(enter, s0);
            exit = std::min(exit, s1);
            if (enter > exit) return NO_IMPACT;
        }
        return enter;
    }

private:
    Vec3 m_center;
    Vec3 m_half;
};

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, §5.1.5),
/// and which feature it lies on: 0 the face, 1 an edge, 2 a vertex; `edge` gets the edge's
/// unit direction for edge features.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature, Vec3& edge)
{
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    feature = 2;
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    feature = 1;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        edge = ab.normalized();
        return a + (d1 / (d1 - d3)) * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    feature = 2;
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    feature = 1;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        edge = ac.normalized();
        return a + (d2 / (d2 - d6)) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        edge = (c - b).normalized();
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    feature = 0;
    const double denominator = 1 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

/// Segment p + s·dp against triangle (a, b, c) (Möller–Trumbore): the crossing s or +∞.
double segment_triangle(const Vec3& p, const Vec3& dp, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 h = dp.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-300) return std::numeric_limits<double>::infinity();
    const double inverse = 1 / det;
    const Vec3 s = p - a;
    const double u = inverse * s.dot(h);
    if (u < 0 || u > 1) return std::numeric_limits<double>::infinity();
    const Vec3 q = s.cross(e1);
    const double v = inverse * dp.dot(q);
    if (v < 0 || u + v > 1) return std::numeric_limits<double>::infinity();
    const double t = inverse * e2.dot(q);
    return t >= 0 ? t : std::numeric_limits<double>::infinity();
}

class TriangleMesh final : public Obstacle {
public:
    TriangleMesh(const Points& V, const Triangles& F) : m_V(V), m_F(F)
    {
        if (F.rows() == 0) fail("obstacle mesh has no triangles");
        if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) fail("obstacle mesh triangle index out of range");
        double edges = 0;
        for (Eigen::Index f = 0; f < F.rows(); ++f)
            for (int k = 0; k < 3; ++k) edges += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
        m_cell = std::max(edges / double(3 * F.rows()), 1e-12);
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            Vec3 lo = V.row(F(f, 0)).transpose(), hi = lo;
            for (int k = 1; k < 3; ++k) {
                lo = lo.cwiseMin(V.row(F(f, k)).transpose());
                hi = hi.cwiseMax(V.row(F(f, k)).transpose());
            }
            for_each_cell(lo, hi, [&](std::int64_t key) { m_grid[key].push_back(static_cast<int>(f)); });
        }
        m_stamp.assign(static_cast<std::size_t>(F.rows()), 0);
        m_lo = V.colwise().minCoeff().transpose();
        m_hi = V.colwise().maxCoeff().transpose();
    }
    std::string_view kind() const override { return "mesh"; }

protected:
    bool local_proximity(const Vec3& p, double cutoff, Proximity& out) const override
    {
        double best = std::numeric_limits<double>::infinity();
        Vec3 best_point = Vec3::Zero(), best_edge = Vec3::Zero();
        int best_feature = 0;
        visit_triangles(p - Vec3::Constant(cutoff), p + Vec3::Constant(cutoff), [&](int f) {
            int feature = 0;
            Vec3 edge = Vec3::Zero();
            const Vec3 c = closest_point_on_triangle(p, m_V.row(m_F(f, 0)).transpose(), m_V.row(m_F(f, 1)).transpose(),
                                                     m_V.row(m_F(f, 2)).transpose(), feature, edge);
            const double d = (p - c).norm();
            if (d < best) {
                best = d;
                best_point = c;
                best_feature = feature;
                best_edge = edge;
            }
        });
        if (!(best < cutoff)) return false;
        out.distance = best;
        out.closest = best_point;
        out.gradient = best > 0 ? Vec3((p - best_point) / best) : Vec3::Zero();
        const Mat3 I = Mat3::Identity();
        const Vec3& g = out.gradient;
        if (best_feature == 0 || best <= 0)
            out.hessian.setZero();
        else if (best_feature == 1)
            out.hessian = (I - best_edge * best_edge.transpose() - g * g.transpose()) / best;
        else
            out.hessian = (I - g * g.transpose()) / best;
        return true;
    }
    double local_time_of_impact(const Vec3& p, const Vec3& dp) const override
    {
        double first = NO_IMPACT;
        visit_triangles(p.cwiseMin(p + dp), p.cwiseMax(p + dp), [&](int f) {
            first = std::min(first, segment_triangle(p, dp, m_V.row(m_F(f, 0)).transpose(),
                                                     m_V.row(m_F(f, 1)).transpose(), m_V.row(m_F(f, 2)).transpose()));
        });
        return within_segment(first);
    }
    /// The distance to the bounding box of the vertices.
    double local_distance_lower_bound(const Vec3& p) const override
    {
        return (m_lo - p).cwiseMax(p - m_hi).cwiseMax(0.0).norm();
    }

private:
    std::int64_t cell_index(double x) const { return static_cast<std::int64_t>(std::floor(x / m_cell)); }
    static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k)
    {
        return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
    }
    template <typename Visit>
    void for_each_cell(const Vec3& lo, const Vec3& hi, const Visit& visit) const
    {
        for (std::int64_t i = cell_index(lo.x()); i <= cell_index(hi.x()); ++i)
            for (std::int64_t j = cell_index(lo.y()); j <= cell_index(hi.y()); ++j)
                for (std::int64_t k = cell_index(lo.z()); k <= cell_index(hi.z()); ++k) visit(key(i, j, k));
    }
    /// Calls visit(f) once for each triangle in the cells overlapping [lo, hi] (all triangles
    /// when the box spans too many cells for the grid to help).
    template <typename Visit>
    void visit_triangles(const Vec3& lo, const Vec3& hi, const Visit& visit) const
    {
        const Vec3 cells = ((hi - lo) / m_cell).array() + 1;
        if (cells.prod() > 4096 || !cells.allFinite()) {
            for (Eigen::Index f = 0; f < m_F.rows(); ++f) visit(static_cast<int>(f));
            return;
        }
        // Stamps de-duplicate triangles spanning several cells; a thread-local pass counter
        // keeps concurrent queries independent.
        thread_local std::vector<unsigned> stamp;
        thread_local unsigned pass = 0;
        if (stamp.size() != m_stamp.size()) stamp.assign(m_stamp.size(), 0);
        if (++pass == 0) {
            std::fill(stamp.begin(), stamp.end(), 0);
            pass = 1;
        }
        for_each_cell(lo, hi, [&](std::int64_t k) {
            const auto it = m_grid.find(k);
            if (it == m_grid.end()) return;
            for (int f : it->second) {
                if (stamp[f] == pass) continue;
                stamp[f] = pass;
                visit(f);
            }
        });
    }

    Points m_V;
    Triangles m_F;
    Vec3 m_lo, m_hi;  // the vertices' bounding box
    double m_cell = 1;
    std::unordered_map<std::int64_t, std::vector<int>> m_grid;
    std::vector<unsigned> m_stamp;  // sizes the per-thread stamps
};

}  // namespace

std::unique_ptr<Obstacle> make_half_space(const Vec3& point, const Vec3& normal)
{
    return std::make_unique<HalfSpace>(point, normal);
}

std::unique_ptr<Obstacle> make_sphere(const Vec3& center, double radius)
{
    return std::make_unique<Sphere>(center, radius);
}

std::unique_ptr<Obstacle> make_box(const Vec3& min_corner, const Vec3& max_corner)
{
    return std::make_unique<Box>(min_corner, max_corner);
}

std::unique_ptr<Obstacle> make_triangle_mesh(const Points& V, const Triangles& F)
{
    return std::make_unique<TriangleMesh>(V, F);
}

}  // namespace sinew::contact
