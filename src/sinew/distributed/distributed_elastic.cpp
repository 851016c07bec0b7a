#include <sinew/distributed/distributed_elastic.hpp>

#include <chrono>

#include <sinew/common/error.hpp>
#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::seconds_since;
using Clock = std::chrono::steady_clock;

DistributedElastic::DistributedElastic(const energies::ElasticEnergy& own, const fem::HessianPattern& pattern)
    : m_pattern(pattern), m_local(own)
{
    if (own.rest_shape().volume.size() != pattern.tets().rows())
        fail("DistributedElastic: {} elements in the rank's elastic energy, {} in its Hessian share",
             own.rest_shape().volume.size(), pattern.tets().rows());
}

double DistributedElastic::value(const VecX& x) const
{
    const auto start = Clock::now();
    const double local = m_local.value(x);
    m_element_seconds += seconds_since(start);
    return local;
}

void DistributedElastic::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    const auto start = Clock::now();
    m_local.add_gradient(x, weight, gradient);
    m_element_seconds += seconds_since(start);
}

void DistributedElastic::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                              const fem::HessianPattern& pattern, std::span<double> values,
                                              materials::PsdProjection projection) const
{
    if (&pattern != &m_pattern)
        fail("DistributedElastic: its Hessian goes into the rank's share pattern, not another one");
    const auto start = Clock::now();
    m_local.add_gradient_hessian(x, weight, gradient, m_pattern, values, projection);
    m_element_seconds += seconds_since(start);
}

}  // namespace sinew::distributed
