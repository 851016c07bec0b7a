#include <sinew/common/parallel.hpp>

#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include <sinew/common/blas_threads.hpp>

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

// The limit holds for the limit's lifetime, in loops too, and ends with it; 0 sets none.
TEST(ThreadLimit, LimitsTheLoopsWhileItLives)
{
    const std::size_t all = max_threads();
    const int blas_before = blas_threads();
    {
        const ThreadLimit none(0);
        EXPECT_EQ(max_threads(), all);
    }
    {
        const auto limit = std::make_unique<ThreadLimit>(1);  // as a Simulation holds it
        EXPECT_EQ(max_threads(), 1u);
        std::mutex mutex;
        std::set<std::thread::id> threads;
        parallel_for(200'000, [&](std::size_t) {
            const std::lock_guard<std::mutex> lock(mutex);
            threads.insert(std::this_thread::get_id());
        });
        EXPECT_EQ(threads.size(), 1u);
        // CHOLMOD's BLAS too, where it is OpenBLAS (else blas_threads() is −1 throughout).
        if (blas_before > 0) {
            EXPECT_EQ(blas_threads(), 1);
        }
    }
    EXPECT_EQ(max_threads(), all);
    EXPECT_EQ(blas_threads(), blas_before);
}

TEST(ParallelFor, VisitsEveryIndexOnce)
{
    std::vector<int> visits(10'000, 0);
    parallel_for(visits.size(), [&](std::size_t i) { visits[i] += 1; });
    for (int v : visits) ASSERT_EQ(v, 1);
}

}  // namespace
}  // namespace sinew
