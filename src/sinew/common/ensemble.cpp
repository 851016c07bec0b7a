#include <sinew/common/ensemble.hpp>

#include <exception>
#include <numeric>

#include <sinew/common/error.hpp>

namespace sinew {
namespace {

class RoundRobinQueue : public TaskQueue {
public:
    RoundRobinQueue(int rank, int size, int num_tasks) : m_next(rank), m_step(size), m_num_tasks(num_tasks) {}

    int next() override
    {
        if (m_next >= m_num_tasks) return -1;
        const int task = m_next;
        m_next += m_step;
        return task;
    }

    void stop() override { m_next = m_num_tasks; }

private:
    int m_next;
    int m_step;
    int m_num_tasks;
};

}  // namespace

std::unique_ptr<TaskQueue> round_robin_queue(int rank, int size, int num_tasks)
{
    if (size < 1 || rank < 0 || rank >= size) fail("round_robin_queue: no rank {} among {}", rank, size);
    return std::make_unique<RoundRobinQueue>(rank, size, num_tasks);
}

std::unique_ptr<TaskQueue> Ensemble::queue(int num_tasks) const
{
    return round_robin_queue(0, 1, num_tasks);
}

std::vector<int> Ensemble::sum(std::span<const int> values) const
{
    return {values.begin(), values.end()};
}

void Ensemble::share(std::span<double> buffers, std::span<const int> sizes, std::span<const int> ranks) const
{
    (void)buffers;
    (void)sizes;
    (void)ranks;  // one rank: every buffer is already here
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

TaskResults run_tasks(const Ensemble& ensemble, std::span<const int> sizes,
                      const std::function<void(int task, std::span<double> buffer)>& work)
{
    for (int size : sizes)
        if (size < 0) fail("run_tasks: a task's buffer cannot have {} entries", size);
    const int num_tasks = static_cast<int>(sizes.size());
    const std::size_t n = sizes.size();
    TaskResults results;
    results.buffers.assign(task_offset(sizes, num_tasks), 0.0);

    // Per task, summed over the ranks in one collective: how many ranks ran it, the rank that
    // did (0 where none) and whether it failed; last, how many ranks' queues gave a task out of
    // range. Every rank then holds the same counts, so the checks below throw on every rank
    // alike or on none.
    std::vector<int> marks(3 * n + 1, 0);
    std::exception_ptr failure;
    std::string message;
    {
        const std::unique_ptr<TaskQueue> queue = ensemble.queue(num_tasks);
        for (int task = queue->next(); task >= 0; task = queue->next()) {
            if (task >= num_tasks) {
                // A queue's fault; reported after the exchange, so no rank is left waiting.
                message = fmt::format("run_tasks: the queue gave task {} of {}", task, num_tasks);
                failure = std::make_exception_ptr(Error(message));
                marks[3 * n] = 1;
                queue->stop();
                break;
            }
            const std::size_t k = static_cast<std::size_t>(task);
            ++marks[k];
            marks[n + k] = ensemble.rank();
            try {
                work(task, std::span<double>(results.buffers.data() + task_offset(sizes, task), static_cast<std::size_t>(sizes[k])));
            } catch (const std::exception& e) {
                failure = std::current_exception();
                message = e.what();
            } catch (...) {
                failure = std::current_exception();
                message = "an exception that is not a std::exception";
            }
            if (failure) {
                marks[2 * n + k] = 1;
                queue->stop();
                break;
            }
        }
    }  // the queue is released (collectively) before the exchange
    const std::vector<int> all = ensemble.sum(marks);
    if (all.size() != marks.size()) fail("run_tasks: the ensemble summed {} counts into {}", marks.size(), all.size());

    int first_failed = -1;
    for (std::size_t k = 0; k < n && first_failed < 0; ++k)
        if (all[2 * n + k] > 0) first_failed = static_cast<int>(k);
    const bool queue_failed = all[3 * n] > 0;
    results.ranks.assign(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
        if (all[k] > 1) fail("run_tasks: task {} of {} ran on {} ranks, not once", k, num_tasks, all[k]);
        if (all[k] == 1) results.ranks[k] = all[n + k];
    }
    if (first_failed < 0 && !queue_failed)  // else the stopped queue left tasks out
        for (std::size_t k = 0; k < n; ++k)
            if (all[k] == 0) fail("run_tasks: no rank ran task {} of {}", k, num_tasks);
    ensemble.share(results.buffers, sizes, results.ranks);

    if (first_failed >= 0) {
        // The lowest failed task's failure, as a serial loop over the tasks would meet first.
        const int root = results.ranks[static_cast<std::size_t>(first_failed)];
        const std::string text = ensemble.broadcast(message, root);
        if (root == ensemble.rank()) std::rethrow_exception(failure);
        throw Error(fmt::format("{} (task {}, on rank {})", text, first_failed, root));
    }
    if (queue_failed) {
        if (failure) std::rethrow_exception(failure);
        throw Error("run_tasks: another rank's task queue failed (its error names the task)");
    }
    return results;
}

}  // namespace sinew
