#pragma once
/// @file
/// The ensemble of an `mpirun -n N` launch (docs/distributed.md, "Ensemble mode"): the ranks of
/// a distributed Session, each running its round-robin share of independent serial tasks, their
/// results shared with MPI_Allgatherv (every rank receives every task's doubles bit for bit).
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
    /// @param session  the running PETSc/MPI session; must outlive this object
    explicit MpiEnsemble(const Session& session) : m_session(session) {}

    int rank() const override { return m_session.rank(); }
    int size() const override { return m_session.size(); }
    void share(std::span<double> buffers, std::span<const int> sizes) const override;
    std::string broadcast(const std::string& text, int root) const override;

private:
    const Session& m_session;
};

}  // namespace sinew::distributed
