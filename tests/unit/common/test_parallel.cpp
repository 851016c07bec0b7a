#include <sinew/common/parallel.hpp>

#include <cmath>

#include <gtest/gtest.h>

namespace sinew {
namespace {

// Terms of wildly different magnitude make the sum's round-off depend on the order of
// addition, so equal bits with 1 and 2 threads show the order is fixed.
double term(std::size_t i) { return std::sin(double(i)) * std::pow(10.0, double(i % 17) - 8); }

TEST(DeterministicSum, SameBitsForAnyThreadCount)
{
    const std::size_t n = 100'003;
    double one_thread = 0;
    {
        ThreadLimit limit(1);
        one_thread = deterministic_sum(n, term);
    }
    double two_threads = 0;
    {
        ThreadLimit limit(2);
        two_threads = deterministic_sum(n, term);
    }
    EXPECT_EQ(one_thread, two_threads);
    double serial = 0;
    for (std::size_t i = 0; i < n; ++i) serial += term(i);
    EXPECT_NEAR(one_thread, serial, 1e-12 * std::abs(serial) + 1e-12);
}

TEST(ParallelFor, VisitsEveryIndexOnce)
{
    std::vector<int> visits(10'000, 0);
    parallel_for(visits.size(), [&](std::size_t i) { visits[i] += 1; });
    for (int v : visits) ASSERT_EQ(v, 1);
}

}  // namespace
}  // namespace sinew
