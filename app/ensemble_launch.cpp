#include "ensemble_launch.hpp"

#include <cstdlib>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#ifdef SINEW_HAVE_PETSC
#include <sinew/distributed/mpi_ensemble.hpp>
#include <sinew/distributed/session.hpp>
#endif

namespace sinew::app {

int launched_ranks()
{
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
        if (const char* value = std::getenv(name); value != nullptr && std::atoi(value) >= 1) return std::atoi(value);
    return 1;
}

Schedule ensemble_schedule()
{
    const char* value = std::getenv("SINEW_ENSEMBLE_SCHEDULE");
    const std::string text = value == nullptr ? "" : value;
    if (text.empty() || text == "dynamic") return Schedule::DYNAMIC;
    if (text == "round_robin") return Schedule::ROUND_ROBIN;
    fail("SINEW_ENSEMBLE_SCHEDULE: must be dynamic or round_robin, got '{}'", text);
}

struct EnsembleLaunch::Impl {
    Ensemble serial;
#ifdef SINEW_HAVE_PETSC
    std::unique_ptr<distributed::Session> session;
    std::unique_ptr<distributed::MpiEnsemble> mpi;
#endif
};

EnsembleLaunch::EnsembleLaunch(const std::string& command) : m_impl(std::make_unique<Impl>())
{
    const int ranks = launched_ranks();
    if (ranks <= 1) return;
#ifdef SINEW_HAVE_PETSC
    (void)command;  // named only in the refusal of a build without PETSc
    const Schedule schedule = ensemble_schedule();  // before MPI starts: a bad value stops every rank alike
    // No PETSc solver runs here: the session only brings up MPI (and PETSc's options, unused).
    m_impl->session = std::make_unique<distributed::Session>("", "");
    m_impl->mpi = std::make_unique<distributed::MpiEnsemble>(*m_impl->session, schedule);
#else
    fail("this sinew was built without PETSc and MPI, so `sinew {}` cannot spread its work over {} ranks: "
         "configure with -DSINEW_WITH_PETSC=ON (Debian: petsc-dev openmpi-bin; docs/distributed.md), or run it "
         "without mpirun",
         command, ranks);
#endif
}

EnsembleLaunch::~EnsembleLaunch() = default;

const Ensemble& EnsembleLaunch::ensemble() const
{
#ifdef SINEW_HAVE_PETSC
    if (m_impl->mpi) return *m_impl->mpi;
#endif
    return m_impl->serial;
}

}  // namespace sinew::app
