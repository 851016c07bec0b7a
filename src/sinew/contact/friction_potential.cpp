#include <sinew/contact/friction_potential.hpp>

#include <Eigen/Geometry>

#include <cmath>

#include <sinew/common/error.hpp>
#include <sinew/contact/barrier.hpp>

namespace sinew::contact {

double friction_f0(double y, double e)
{
    if (y >= e) return y;
    return -y * y * y / (3 * e * e) + y * y / e + e / 3;
}

double friction_f1_over_y(double y, double e)
{
    if (y >= e) return 1 / y;
    return -y / (e * e) + 2 / e;
}

double friction_f1_derivative(double y, double e)
{
    if (y >= e) return 0;
    return -2 * y / (e * e) + 2 / e;
}

FrictionPotential::FrictionPotential(double epsilon_v) : m_epsilon_v(epsilon_v)
{
    if (!(epsilon_v > 0) || !std::isfinite(epsilon_v)) fail("friction epsilon_v must be > 0, got {}", epsilon_v);
}

void FrictionPotential::lag(const ContactPotential& contact, const std::vector<ContactPotential::Pair>& pairs,
                            const std::vector<Vec3>& obstacle_motion, const VecX& x_start, double h)
{
    m_epsilon = m_epsilon_v * h;
    m_pairs.clear();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const ContactPotential::Pair& p = pairs[k];
        const double mu = contact.obstacles()[p.obstacle].friction;
        if (mu <= 0 || (m_keeps && !m_keeps(p.vertex))) continue;
        const double lambda = contact.stiffness() * std::abs(barrier_first_derivative(p.proximity.distance, contact.dhat()));
        const Vec3 n = p.proximity.gradient;
        // Any orthonormal tangent pair works: the friction force depends only on the plane.
        const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
        const Vec3 t1 = n.cross(helper).normalized();
        const Vec3 t2 = n.cross(t1);
        Pair pair;
        pair.vertex = p.vertex;
        pair.mu_lambda = mu * lambda;
        pair.T.col(0) = t1;
        pair.T.col(1) = t2;
        pair.anchor = x_start.segment<3>(3 * p.vertex) + obstacle_motion[k];
        m_pairs.push_back(pair);
    }
}

double FrictionPotential::value(const VecX& x) const
{
    double sum = 0;
    for (const Pair& p : m_pairs) {
        const Eigen::Vector2d u = p.T.transpose() * (x.segment<3>(3 * p.vertex) - p.anchor);
        sum += p.mu_lambda * friction_f0(u.norm(), m_epsilon);
    }
    return sum;
}

void FrictionPotential::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    for (const Pair& p : m_pairs) {
        const Eigen::Vector2d u = p.T.transpose() * (x.segment<3>(3 * p.vertex) - p.anchor);
        gradient.segment<3>(3 * p.vertex) += weight * p.mu_lambda * friction_f1_over_y(u.norm(), m_epsilon) * (p.T * u);
    }
}

void FrictionPotential::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                             const fem::HessianPattern& pattern, std::span<double> values,
                                             PsdProjection) const
{
    for (const Pair& p : m_pairs) {
        const Eigen::Vector2d u = p.T.transpose() * (x.segment<3>(3 * p.vertex) - p.anchor);
        const double y = u.norm();
        const double f1_over_y = friction_f1_over_y(y, m_epsilon);
        gradient.segment<3>(3 * p.vertex) += weight * p.mu_lambda * f1_over_y * (p.T * u);
        // ∇²ᵤ f₀(|u|) = f₁′ ûûᵀ + (f₁/y)(I − ûûᵀ): positive semi-definite, no projection needed.
        Eigen::Matrix2d H2 = f1_over_y * Eigen::Matrix2d::Identity();
        if (y > 1e-14 * m_epsilon) {
            const Eigen::Vector2d u_hat = u / y;
            H2 += (friction_f1_derivative(y, m_epsilon) - f1_over_y) * u_hat * u_hat.transpose();
        }
        pattern.add_vertex_block(p.vertex, weight * p.mu_lambda * (p.T * H2 * p.T.transpose()), values);
    }
}

}  // namespace sinew::contact
