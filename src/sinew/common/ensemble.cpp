#include <sinew/common/ensemble.hpp>

#include <numeric>

#include <sinew/common/error.hpp>

namespace sinew {

void Ensemble::share(std::span<double> buffers, std::span<const int> sizes) const
{
    (void)buffers;
    (void)sizes;  // one rank: every buffer is already here
}

std::string Ensemble::broadcast(const std::string& text, int root) const
{
    (void)root;
    return text;
}

std::size_t task_offset(std::span<const int> sizes, int task)
{
    return static_cast<std::size_t>(std::accumulate(sizes.begin(), sizes.begin() + task, 0L));
}

std::vector<double> run_tasks(const Ensemble& ensemble, std::span<const int> sizes,
                              const std::function<void(int task, std::span<double> buffer)>& work)
{
    for (int size : sizes)
        if (size < 0) fail("run_tasks: a task's buffer cannot have {} entries", size);
    std::vector<double> buffers(task_offset(sizes, static_cast<int>(sizes.size())), 0.0);
    std::size_t offset = 0;
    for (int task = 0; task < static_cast<int>(sizes.size()); ++task) {
        const std::size_t n = static_cast<std::size_t>(sizes[static_cast<std::size_t>(task)]);
        if (ensemble.runs(task)) work(task, std::span<double>(buffers.data() + offset, n));
        offset += n;
    }
    ensemble.share(buffers, sizes);
    return buffers;
}

}  // namespace sinew
