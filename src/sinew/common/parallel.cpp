#include <sinew/common/parallel.hpp>

#include <tbb/global_control.h>

namespace sinew {

struct ThreadLimit::Control {
    // Constructed in place: a global_control limits TBB from its construction to its
    // destruction, so a copy or move would leave the limit with the destroyed temporary.
    explicit Control(std::size_t threads) : control(tbb::global_control::max_allowed_parallelism, threads) {}
    tbb::global_control control;
};

ThreadLimit::ThreadLimit(std::size_t threads)
{
    if (threads > 0) m_control = std::make_unique<Control>(threads);
}

ThreadLimit::~ThreadLimit() = default;

std::size_t max_threads()
{
    return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
}

}  // namespace sinew
