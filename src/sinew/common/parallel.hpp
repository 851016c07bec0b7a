#pragma once
/// @file
/// Parallel loops whose results do not depend on the number of threads. Sums use a fixed
/// blocking (tbb::parallel_deterministic_reduce with a simple partitioner), so the order in
/// which floating-point values are added is the same with 1 or N threads: the same bits.

#include <cstddef>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

namespace sinew {

/// Size of the blocks of a deterministic reduction. Changing it changes round-off, not results.
inline constexpr std::size_t DETERMINISTIC_GRAIN = 256;

/// Calls body(i) for i in [0, n), in parallel. Iterations must be independent.
template <typename Body>
void parallel_for(std::size_t n, const Body& body, std::size_t grain = 64)
{
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
}

/// Σ_{i<n} term(i), with a summation order fixed by n alone (same bits for any thread count).
template <typename Term>
double deterministic_sum(std::size_t n, const Term& term)
{
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, DETERMINISTIC_GRAIN), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double partial) {
            for (std::size_t i = range.begin(); i != range.end(); ++i) partial += term(i);
            return partial;
        },
        [](double a, double b) { return a + b; }, tbb::simple_partitioner());
}

/// Limits the threads of Sinew's loops and of OpenBLAS while the object lives (0 = all cores).
class ThreadLimit {
public:
    explicit ThreadLimit(std::size_t threads);
    ~ThreadLimit();
    ThreadLimit(const ThreadLimit&) = delete;
    ThreadLimit& operator=(const ThreadLimit&) = delete;

private:
    struct Control;
    std::unique_ptr<Control> m_control;
};

/// Number of threads Sinew's loops will use now.
std::size_t max_threads();

}  // namespace sinew
