#pragma once
/// @file
/// The ensemble of an `mpirun -n N` launch (docs/distributed.md, "Ensemble mode"): the ranks of
/// a distributed Session run independent serial tasks and share their results with
/// MPI_Allgatherv (every rank receives every task's doubles bit for bit, and the rank that ran
/// it). By default the tasks are scheduled dynamically: a rank that is free takes the lowest
/// task not yet taken, from a counter on rank 0 that every rank (rank 0 too) increments with
/// MPI_Fetch_and_op, so ranks that drew slow tasks take fewer. Schedule::ROUND_ROBIN gives task
/// k to rank k mod N instead, fixed beforehand.
///
/// Example:
///     distributed::Session session("", "");
///     const distributed::MpiEnsemble ensemble(session);
///     problem.use_ensemble(&ensemble);   // fitting: probes spread over the ranks

#include <sinew/common/ensemble.hpp>
#include <sinew/distributed/session.hpp>

namespace sinew::distributed {

class MpiEnsemble : public Ensemble {
public:
    /// @param session   the running PETSc/MPI session; must outlive this object
    /// @param schedule  how tasks are handed out (the same on every rank)
    explicit MpiEnsemble(const Session& session, Schedule schedule = Schedule::DYNAMIC)
        : m_session(session), m_schedule(schedule)
    {
    }

    int rank() const override { return m_session.rank(); }
    int size() const override { return m_session.size(); }
    Schedule schedule() const { return m_schedule; }
    std::unique_ptr<TaskQueue> queue(int num_tasks) const override;
    std::vector<int> sum(std::span<const int> values) const override;
    void share(std::span<double> buffers, std::span<const int> sizes, std::span<const int> ranks) const override;
    std::string broadcast(const std::string& text, int root) const override;

private:
    const Session& m_session;
    Schedule m_schedule;
};

}  // namespace sinew::distributed
