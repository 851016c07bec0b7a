#include <sinew/contact/contact_potential.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include <Eigen/Eigenvalues>

#include <sinew/common/error.hpp>
#include <sinew/common/parallel.hpp>
#include <sinew/contact/barrier.hpp>

namespace sinew::contact {
namespace {

constexpr double CCD_SAFETY = 0.8;  // fraction of the time of impact a step may take

Mat3 project_psd3(const Mat3& H, PsdProjection projection)
{
    if (projection == PsdProjection::NONE) return H;
    Eigen::SelfAdjointEigenSolver<Mat3> eigen(H);
    Vec3 lambda = eigen.eigenvalues();
    if (lambda.minCoeff() >= 0) return H;
    for (int i = 0; i < 3; ++i) lambda[i] = projection == PsdProjection::ABS ? std::abs(lambda[i]) : std::max(lambda[i], 0.0);
    return eigen.eigenvectors() * lambda.asDiagonal() * eigen.eigenvectors().transpose();
}

std::mutex& record_mutex()
{
    static std::mutex mutex;
    return mutex;
}

}  // namespace

ContactPotential::ContactPotential(std::vector<int> surface_vertices, double dhat, double stiffness)
    : m_vertices(std::move(surface_vertices)), m_dhat(dhat), m_kappa(stiffness),
      m_min_seen(std::numeric_limits<double>::infinity())
{
    if (!(dhat > 0) || !std::isfinite(dhat)) fail("contact dhat must be a positive distance, got {}", dhat);
    set_stiffness(stiffness);
}

void ContactPotential::set_stiffness(double kappa)
{
    if (!(kappa > 0) || !std::isfinite(kappa)) fail("barrier stiffness must be positive, got {}", kappa);
    m_kappa = kappa;
}

int ContactPotential::add_obstacle(std::unique_ptr<Obstacle> obstacle, double friction)
{
    if (!(friction >= 0) || !std::isfinite(friction)) fail("friction coefficient must be ≥ 0, got {}", friction);
    m_obstacles.push_back({std::move(obstacle), friction});
    return static_cast<int>(m_obstacles.size()) - 1;
}

void ContactPotential::keep_terms_of(std::vector<int> vertices)
{
    std::vector<int> surface = m_vertices, kept = vertices;
    std::sort(surface.begin(), surface.end());
    std::sort(kept.begin(), kept.end());
    if (std::adjacent_find(kept.begin(), kept.end()) != kept.end())
        fail("contact: the vertices to keep name vertex {} twice", *std::adjacent_find(kept.begin(), kept.end()));
    for (int v : kept)
        if (!std::binary_search(surface.begin(), surface.end(), v))
            fail("contact: vertex {} to keep is not a surface vertex", v);
    m_term_vertices = std::move(vertices);
    m_kept = true;
}

void ContactPotential::adopt_records(double min_distance_seen, long infeasible_evaluations) const
{
    std::lock_guard lock(record_mutex());
    m_min_seen = min_distance_seen;
    m_infeasible = infeasible_evaluations;
}

void ContactPotential::record(double distance) const
{
    std::lock_guard lock(record_mutex());
    m_min_seen = std::min(m_min_seen, distance);
}

double ContactPotential::value(const VecX& x) const
{
    const std::vector<int>& terms = term_vertices();
    if (m_obstacles.empty()) return 0;
    bool infeasible = false;
    const double sum = deterministic_sum(terms.size(), [&](std::size_t i) {
        const Vec3 p = x.segment<3>(3 * terms[i]);
        double vertex_sum = 0;
        for (const ContactObstacle& o : m_obstacles) {
            Proximity near;
            if (!o.obstacle->proximity(p, m_dhat, near)) continue;
            if (near.distance <= 0) infeasible = true;
            vertex_sum += barrier(near.distance, m_dhat);
        }
        return vertex_sum;
    });
    if (infeasible) {
        std::lock_guard lock(record_mutex());
        ++m_infeasible;
    }
    return m_kappa * sum;
}

bool ContactPotential::vertex_terms(const Vec3& p, Vec3& g, Mat3* H) const
{
    bool any = false;
    g.setZero();
    if (H) H->setZero();
    for (const ContactObstacle& o : m_obstacles) {
        Proximity near;
        if (!o.obstacle->proximity(p, m_dhat, near)) continue;
        record(near.distance);
        any = true;
        const double b1 = barrier_first_derivative(near.distance, m_dhat);
        g += m_kappa * b1 * near.gradient;
        if (H) {
            const double b2 = barrier_second_derivative(near.distance, m_dhat);
            *H += m_kappa * (b2 * near.gradient * near.gradient.transpose() + b1 * near.hessian);
        }
    }
    return any;
}

void ContactPotential::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    const std::vector<int>& terms = term_vertices();
    if (m_obstacles.empty()) return;
    // Each surface vertex is distinct, so the writes never collide.
    parallel_for(terms.size(), [&](std::size_t i) {
        const int v = terms[i];
        Vec3 g;
        if (vertex_terms(x.segment<3>(3 * v), g, nullptr)) gradient.segment<3>(3 * v) += weight * g;
    });
}

void ContactPotential::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                            const fem::HessianPattern& pattern, std::span<double> values,
                                            PsdProjection projection) const
{
    const std::vector<int>& terms = term_vertices();
    if (m_obstacles.empty()) return;
    parallel_for(terms.size(), [&](std::size_t i) {
        const int v = terms[i];
        Vec3 g;
        Mat3 H;
        if (!vertex_terms(x.segment<3>(3 * v), g, &H)) return;
        gradient.segment<3>(3 * v) += weight * g;
        // b'·∇²d is negative semi-definite where the obstacle is convex: project per vertex.
        pattern.add_vertex_block(v, weight * project_psd3(H, projection), values);
    });
}

double ContactPotential::max_step_size(const VecX& x, const VecX& dx) const
{
    const std::vector<int>& terms = term_vertices();
    if (m_obstacles.empty() || terms.empty()) return 1.0;
    const double no_impact = std::numeric_limits<double>::infinity();
    std::vector<double> per_vertex(terms.size(), no_impact);
    parallel_for(terms.size(), [&](std::size_t i) {
        const int v = terms[i];
        const Vec3 p = x.segment<3>(3 * v), dp = dx.segment<3>(3 * v);
        if (dp.squaredNorm() == 0) return;
        double toi = no_impact;
        for (const ContactObstacle& o : m_obstacles) toi = std::min(toi, o.obstacle->time_of_impact(p, dp));
        per_vertex[i] = toi;
    });
    // A segment that ends on an obstacle (toi = 1) is bounded too: its end is infeasible.
    const double toi = *std::min_element(per_vertex.begin(), per_vertex.end());
    return toi > 1 ? 1.0 : CCD_SAFETY * toi;
}

double ContactPotential::min_distance(const VecX& x) const
{
    // Within d̂ the obstacles' searches are culled (a mesh obstacle's grid): when some vertex is
    // that close, the smallest gap is the smallest found there, exactly.
    const std::vector<int>& vertices = term_vertices();
    double best = std::numeric_limits<double>::infinity();
    for (int v : vertices)
        for (const ContactObstacle& o : m_obstacles) {
            Proximity near;
            if (o.obstacle->proximity(x.segment<3>(3 * v), m_dhat, near)) best = std::min(best, near.distance);
        }
    if (best < m_dhat) return best;
    // Nothing that close: search every vertex, in increasing order of a lower bound of its
    // distance, each search cut off at the smallest gap found so far. An unbounded search of a
    // mesh obstacle visits every triangle; so only the first few do, and the vertices whose
    // bound reaches the gap found are not searched at all.
    std::vector<std::pair<double, int>> order(vertices.size());
    for (const ContactObstacle& o : m_obstacles) {
        for (std::size_t i = 0; i < vertices.size(); ++i)
            order[i] = {o.obstacle->distance_lower_bound(x.segment<3>(3 * vertices[i])), vertices[i]};
        std::sort(order.begin(), order.end());
        for (const auto& [bound, v] : order) {
            if (bound >= best) break;
            Proximity near;
            if (o.obstacle->proximity(x.segment<3>(3 * v), best, near)) best = std::min(best, near.distance);
        }
    }
    return best;
}

std::vector<Vec3> ContactPotential::obstacle_forces(const VecX& x) const
{
    std::vector<Vec3> forces(m_obstacles.size(), Vec3::Zero());
    for (const Pair& pair : active_pairs(x))
        forces[pair.obstacle] -= m_kappa * barrier_first_derivative(pair.proximity.distance, m_dhat) *
                                 pair.proximity.gradient;
    return forces;
}

std::vector<ContactPotential::Pair> ContactPotential::active_pairs(const VecX& x) const
{
    std::vector<Pair> pairs;
    for (int v : term_vertices())
        for (std::size_t o = 0; o < m_obstacles.size(); ++o) {
            Proximity near;
            if (m_obstacles[o].obstacle->proximity(x.segment<3>(3 * v), m_dhat, near) && near.distance > 0)
                pairs.push_back({v, static_cast<int>(o), near});
        }
    return pairs;
}

}  // namespace sinew::contact
