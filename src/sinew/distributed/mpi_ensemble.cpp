#include <sinew/distributed/mpi_ensemble.hpp>

#include <algorithm>

#include <petscsys.h>

#include <sinew/common/error.hpp>

namespace sinew::distributed {
namespace {

/// The dynamic schedule's queue: one counter, the next task not yet taken, in a window on rank
/// 0; a rank takes a task by MPI_Fetch_and_op(+1) under a shared passive-target lock.
///
/// Why this mechanism: a dispatcher rank would idle (a core lost of two) or, sharing rank 0
/// with its tasks, answer only between them; a dispatcher thread needs MPI_THREAD_MULTIPLE.
/// A one-sided atomic needs nothing of the target: rank 0 runs tasks like the others. That
/// holds only where the window's component does the atomic without the target, so the window
/// is made with MPI_Win_allocate, not MPI_Win_create. Measured with Debian 12's Open MPI 4.1.4
/// and `--mca btl self,vader` (rank 0 computing 2 s without calling MPI, rank 1 fetching 20
/// times): on an allocated window rank 1's fetches returned at once, through osc/sm and also
/// through osc/rdma when sm was excluded; on a window over user memory
/// (MPI_Win_create: osc/rdma or osc/pt2pt) they waited until rank 0 entered MPI, so a free
/// rank would wait for rank 0's task to end.
/// Where a component lacks such progress the schedule stays correct, only less balanced.
class SharedCounterQueue : public TaskQueue {
public:
    SharedCounterQueue(int rank, int num_tasks) : m_num_tasks(num_tasks)
    {
        const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
        MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, PETSC_COMM_WORLD, &m_counter, &m_window);
        if (rank == 0) {
            MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, m_window);
            *m_counter = 0;  // task 0 first
            MPI_Win_unlock(0, m_window);
        }
        MPI_Barrier(PETSC_COMM_WORLD);  // nobody fetches before the counter is set
    }

    ~SharedCounterQueue() override { MPI_Win_free(&m_window); }  // collective: every rank is done taking
    SharedCounterQueue(const SharedCounterQueue&) = delete;
    SharedCounterQueue& operator=(const SharedCounterQueue&) = delete;

    int next() override
    {
        if (m_done) return -1;
        const long taken = fetch_and_add(1);
        if (taken >= m_num_tasks) {
            m_done = true;  // the counter only grows: nothing more for this rank
            return -1;
        }
        return static_cast<int>(taken);
    }

    void stop() override
    {
        if (m_done) return;
        // Past the last task for every rank: each fetch from now on gets ≥ num_tasks.
        (void)fetch_and_add(m_num_tasks);
        m_done = true;
    }

private:
    long fetch_and_add(long increment)
    {
        long before = 0;
        MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, m_window);
        MPI_Fetch_and_op(&increment, &before, MPI_LONG, 0, 0, MPI_SUM, m_window);
        MPI_Win_unlock(0, m_window);  // completes the fetch
        return before;
    }

    long m_num_tasks;
    long* m_counter = nullptr;  // rank 0's window memory (no memory on the others)
    MPI_Win m_window = MPI_WIN_NULL;
    bool m_done = false;
};

}  // namespace

std::unique_ptr<TaskQueue> MpiEnsemble::queue(int num_tasks) const
{
    if (m_schedule == Schedule::ROUND_ROBIN || size() == 1) return round_robin_queue(rank(), size(), num_tasks);
    return std::make_unique<SharedCounterQueue>(rank(), num_tasks);
}

std::vector<int> MpiEnsemble::sum(std::span<const int> values) const
{
    std::vector<int> total(values.begin(), values.end());
    MPI_Allreduce(MPI_IN_PLACE, total.data(), static_cast<int>(total.size()), MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
    return total;
}

void MpiEnsemble::share(std::span<double> buffers, std::span<const int> sizes, std::span<const int> ranks) const
{
    const int num_ranks = size();
    const std::size_t num_tasks = sizes.size();
    if (ranks.size() != num_tasks) fail("MpiEnsemble::share: {} ranks given for {} tasks", ranks.size(), num_tasks);
    std::vector<std::size_t> offsets(num_tasks + 1, 0);
    for (std::size_t k = 0; k < num_tasks; ++k) offsets[k + 1] = offsets[k] + static_cast<std::size_t>(sizes[k]);
    if (offsets[num_tasks] != buffers.size())
        fail("MpiEnsemble::share: {} doubles given for tasks of {} in all", buffers.size(), offsets[num_tasks]);
    for (int r : ranks)
        if (r < -1 || r >= num_ranks) fail("MpiEnsemble::share: a task ran on rank {} of {}", r, num_ranks);
    // Each rank's tasks, packed in task order, then concatenated in rank order; tasks nobody
    // ran travel from nowhere.
    std::vector<int> counts(static_cast<std::size_t>(num_ranks), 0);
    for (std::size_t k = 0; k < num_tasks; ++k)
        if (ranks[k] >= 0) counts[static_cast<std::size_t>(ranks[k])] += sizes[k];
    std::vector<double> mine;
    mine.reserve(static_cast<std::size_t>(counts[static_cast<std::size_t>(rank())]));
    for (std::size_t k = 0; k < num_tasks; ++k)
        if (ranks[k] == rank())
            mine.insert(mine.end(), buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k]),
                        buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k + 1]));
    const std::vector<double> all = m_session.gather_all(mine, counts);
    std::size_t position = 0;
    for (int r = 0; r < num_ranks; ++r)
        for (std::size_t k = 0; k < num_tasks; ++k) {
            if (ranks[k] != r) continue;
            std::copy(all.begin() + static_cast<std::ptrdiff_t>(position),
                      all.begin() + static_cast<std::ptrdiff_t>(position + static_cast<std::size_t>(sizes[k])),
                      buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k]));
            position += static_cast<std::size_t>(sizes[k]);
        }
}

std::string MpiEnsemble::broadcast(const std::string& text, int root) const
{
    if (root < 0 || root >= size()) fail("MpiEnsemble::broadcast: no rank {} among {}", root, size());
    int length = rank() == root ? static_cast<int>(text.size()) : 0;
    MPI_Bcast(&length, 1, MPI_INT, root, PETSC_COMM_WORLD);
    std::string result = rank() == root ? text : std::string(static_cast<std::size_t>(length), '\0');
    MPI_Bcast(result.data(), length, MPI_CHAR, root, PETSC_COMM_WORLD);
    return result;
}

}  // namespace sinew::distributed
