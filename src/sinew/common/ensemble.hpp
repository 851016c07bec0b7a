#pragma once
/// @file
/// Independent tasks spread over the processes of an ensemble run (docs/distributed.md,
/// "Ensemble mode"). Each rank takes tasks from the ensemble's queue and runs them; then every
/// rank receives every task's result, a buffer of doubles whose length all ranks know
/// beforehand, and the rank that ran it. Which rank runs which task depends on the queue (the
/// MPI ensemble's default hands the next task to whichever rank is free, so it is known only
/// afterwards); the results do not: a task's buffer is computed by the same serial code
/// whichever rank runs it and copied bit for bit, so ranks that combine them in task order
/// hold identical numbers and take identical decisions. This class is the serial ensemble (one
/// rank runs every task in order); the distributed module derives the MPI one, so modules
/// that use it need not know MPI.
///
/// Example:
///     const std::vector<int> sizes(num_probes, 2);
///     const TaskResults all = run_tasks(ensemble, sizes, [&](int task, std::span<double> out) {
///         out[0] = solve(task).energy;  // only the tasks this rank takes
///         out[1] = 1;
///     });
///     // all.buffers: every task's 2 doubles, in task order, on every rank
///     // all.ranks[k]: the rank that ran task k

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sinew {

/// How an ensemble hands out its tasks.
enum class Schedule {
    ROUND_ROBIN,  ///< task k on rank k mod size: fixed beforehand, reproducible
    DYNAMIC,      ///< each rank that is free takes the lowest task not yet taken
};

/// The tasks of one run_tasks call as this rank takes them. Made by Ensemble::queue.
class TaskQueue {
public:
    virtual ~TaskQueue() = default;
    /// The next task for this rank to run, in increasing order; −1 when none is left for it.
    virtual int next() = 0;
    /// Hands out no more tasks, to this rank and, where the queue is shared, to the others
    /// (they finish the tasks they hold). Called when a task failed, so the ensemble stops soon.
    virtual void stop() = 0;
};

class Ensemble {
public:
    virtual ~Ensemble() = default;

    /// This process's index among the ensemble's, 0 … size() − 1.
    virtual int rank() const { return 0; }
    /// Processes in the ensemble.
    virtual int size() const { return 1; }

    /// The queue of `num_tasks` tasks (0 … num_tasks − 1) for this rank. Collective: every rank
    /// calls it with the same count, before taking any of them. The serial ensemble's gives
    /// every task in order.
    virtual std::unique_ptr<TaskQueue> queue(int num_tasks) const;

    /// Element-wise sum over the ranks of `values` (the same length on every rank), returned on
    /// every rank. Collective. The serial ensemble returns `values`.
    virtual std::vector<int> sum(std::span<const int> values) const;

    /// Gives every rank every task's buffer. `buffers` holds the tasks' buffers back to back in
    /// task order, task k's being sizes[k] doubles; `ranks[k]` is the rank that ran task k (the
    /// same on every rank), or −1 for a task nobody ran (its buffer stays as it is, zero). On
    /// entry the buffers of this rank's tasks are filled, on return every task's is, copied from
    /// the rank that ran it. Collective. The serial ensemble has nothing to do.
    virtual void share(std::span<double> buffers, std::span<const int> sizes, std::span<const int> ranks) const;

    /// `text` as given on rank `root`, returned on every rank. Collective.
    virtual std::string broadcast(const std::string& text, int root) const;
};

/// What run_tasks returns, the same on every rank.
struct TaskResults {
    /// Every task's buffer, back to back in task order (task k's from task_offset(sizes, k)).
    std::vector<double> buffers;
    /// ranks[k]: the rank that ran task k.
    std::vector<int> ranks;
};

/// Runs work(task, buffer) for each task this rank takes from ensemble.queue (buffer: its
/// sizes[task] doubles, zero on entry), then shares: returns every task's buffer and the rank
/// that ran it, on every rank. Collective. Checks that every task ran exactly once.
///
/// An exception from `work` does not leave the other ranks waiting: this rank stops taking
/// tasks (and stops the queue for all), every rank still meets in the exchange, and then the
/// failure of the lowest task is thrown on every rank: the rank that ran it rethrows its own
/// exception, the others an Error with its message. Work that can go on after a failure
/// should catch what it expects and report it in its buffer instead.
///
/// @param ensemble  the ranks and their queue
/// @param sizes     sizes[k]: the length of task k's buffer (≥ 0), the same on every rank
/// @param work      work(task, buffer): fills task `task`'s buffer; called on one rank per task
TaskResults run_tasks(const Ensemble& ensemble, std::span<const int> sizes,
                      const std::function<void(int task, std::span<double> buffer)>& work);

/// Offset of task `task`'s buffer in the concatenation of buffers of `sizes`.
std::size_t task_offset(std::span<const int> sizes, int task);

/// The queue of a fixed assignment: task k goes to rank k mod `size`, so rank `rank` takes
/// rank, rank + size, … below `num_tasks`. Used by ensembles whose schedule is ROUND_ROBIN.
std::unique_ptr<TaskQueue> round_robin_queue(int rank, int size, int num_tasks);

}  // namespace sinew
