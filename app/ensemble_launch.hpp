#pragma once
/// @file
/// The ensemble of a `sinew fit` or `sinew sweep` launch: serial unless the launcher started
/// several ranks (`mpirun -n N`), then MPI through a distributed Session, each rank running its
/// share of the independent solves (docs/distributed.md, "Ensemble mode").

#include <memory>
#include <string>

#include <sinew/common/ensemble.hpp>

namespace sinew::app {

/// Ranks this process was launched among, read from the launcher's environment
/// (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_SIZE) without touching MPI; 1 without a launcher.
int launched_ranks();

/// The schedule of an MPI launch's tasks: SINEW_ENSEMBLE_SCHEDULE=round_robin fixes task k on
/// rank k mod N (reproducible, for comparisons); unset or `dynamic`, a free rank takes the next
/// task. Another value is an error naming the variable.
Schedule ensemble_schedule();

class EnsembleLaunch {
public:
    /// Starts MPI when launched_ranks() > 1; `command` names the subcommand in the error a
    /// build without PETSc gives then (instead of running N copies that each do everything).
    explicit EnsembleLaunch(const std::string& command);
    ~EnsembleLaunch();
    EnsembleLaunch(const EnsembleLaunch&) = delete;
    EnsembleLaunch& operator=(const EnsembleLaunch&) = delete;

    const Ensemble& ensemble() const;
    /// True on the rank that writes shared outputs and prints results (rank 0).
    bool writes() const { return ensemble().rank() == 0; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace sinew::app
