#pragma once
/// @file
/// PETSc and MPI for the lifetime of one distributed run, and the few collectives the
/// distributed objective needs. Sums are taken in rank order on every rank from gathered
/// values, so every rank holds bit-identical results and takes the same decisions (a rank that
/// accepted another line-search step than its peers would deadlock the run).
///
/// Example:
///     distributed::Session session("-ksp_type cg", "-ksp_monitor");  // PetscInitialize
///     double E = session.sum(local_energy);                          // same bits on all ranks
///     // ~Session: PetscFinalize (and MPI_Finalize)

#include <functional>
#include <span>
#include <string>
#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::distributed {

class Session {
public:
    /// Initializes PETSc (and MPI, when nothing did), then adds the options: first
    /// `scene_options`, then `command_line_options`, so the latter win. PETSC_OPTIONS in the
    /// environment is read too. Throws Error when PETSc fails to start or an option string is
    /// malformed. At most one Session per process.
    Session(const std::string& scene_options, const std::string& command_line_options);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    int rank() const { return m_rank; }
    int size() const { return m_size; }

    /// Σ over ranks of `value`, summed in rank order (identical on every rank).
    double sum(double value) const;
    /// The smallest of the ranks' `value` (exact: the same on every rank). Collective.
    double min(double value) const;
    /// Each rank's `value`, in rank order.
    std::vector<double> gather_all(double value) const;
    /// Concatenation over ranks (in rank order) of each rank's `values`; counts[r] entries from
    /// rank r (the same counts on every rank).
    std::vector<double> gather_all(std::span<const double> values, const std::vector<int>& counts) const;
    /// The same concatenation on rank 0 alone (elsewhere empty): what one rank writes. Collective.
    std::vector<double> gather_to_first(std::span<const double> values, const std::vector<int>& counts) const;
    /// Copies the `bytes` bytes at `data` from rank 0 to every other rank (in pieces, whatever
    /// the size). Collective.
    void broadcast(void* data, std::size_t bytes) const;
    /// Runs `work` on rank 0 alone (what one process does for all: reading a file) and tells
    /// the others how it ended. An exception there ends every rank alike: rank 0 throws its
    /// own, the others a SceneError with the same JSON path and problem, or an Error with the
    /// same message. Collective.
    void on_first_rank(const std::function<void()>& work) const;
    /// True on every rank when `local` is true on any (a stop one rank decided). Collective.
    bool any_rank(bool local) const;
    /// Blocks until every rank arrives.
    void barrier() const;
    /// Ends every rank of the job after an error on this one, which the others, waiting in a
    /// collective for it, would never learn of: prints "error: `message`" naming this rank,
    /// then MPI_Abort, so the job's exit status is `exit_status`.
    [[noreturn]] void end_job(const std::string& message, int exit_status) const;

private:
    int m_rank = 0;
    int m_size = 1;
};

}  // namespace sinew::distributed
