#pragma once
/// @file
/// Independent tasks spread over the processes of an ensemble run (docs/distributed.md,
/// "Ensemble mode"): task k runs on rank k mod size (round robin), then every rank receives
/// every task's result, a buffer of doubles whose length all ranks know beforehand. Results
/// are copied bit for bit, so ranks that combine them in task order hold identical numbers and
/// take identical decisions. This class is the serial ensemble (one rank runs every task);
/// the distributed module derives the MPI one, so modules that use it need not know MPI.
///
/// Example:
///     const std::vector<int> sizes(num_probes, 2);
///     const std::vector<double> all = run_tasks(ensemble, sizes, [&](int task, std::span<double> out) {
///         out[0] = solve(task).energy;  // only this rank's tasks
///         out[1] = 1;
///     });
///     // all: every task's 2 doubles, in task order, on every rank

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace sinew {

class Ensemble {
public:
    virtual ~Ensemble() = default;

    /// This process's index among the ensemble's, 0 … size() − 1.
    virtual int rank() const { return 0; }
    /// Processes in the ensemble.
    virtual int size() const { return 1; }
    /// The rank that runs task `task` (≥ 0).
    int owner(int task) const { return task % size(); }
    /// True when this rank runs task `task`.
    bool runs(int task) const { return owner(task) == rank(); }

    /// Gives every rank every task's buffer. `buffers` holds the tasks' buffers back to back in
    /// task order, task k's being sizes[k] doubles; on entry those of this rank's tasks are
    /// filled, on return every task's is, copied from its owner. Collective: every rank calls it
    /// with the same sizes. The serial ensemble has nothing to do.
    virtual void share(std::span<double> buffers, std::span<const int> sizes) const;

    /// `text` as given on rank `root`, returned on every rank. Collective.
    virtual std::string broadcast(const std::string& text, int root) const;
};

/// Runs work(task, buffer) for each of this rank's tasks in task order (buffer: its sizes[task]
/// doubles, zero on entry), then shares: returns every task's buffer, back to back in task
/// order, on every rank. Collective. An exception from `work` leaves this rank without sharing
/// (the other ranks would wait): work should catch what it expects and report it in its buffer.
std::vector<double> run_tasks(const Ensemble& ensemble, std::span<const int> sizes,
                              const std::function<void(int task, std::span<double> buffer)>& work);

/// Offset of task `task`'s buffer in the concatenation of buffers of `sizes`.
std::size_t task_offset(std::span<const int> sizes, int task);

}  // namespace sinew
