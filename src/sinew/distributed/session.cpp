#include <sinew/distributed/session.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include <petsclog.h>
#include <petscsys.h>

#include <sinew/common/error.hpp>
#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::check;

namespace {

/// Where each rank's entries start in a concatenation of counts[r] entries per rank.
std::vector<int> displacements_of(const std::vector<int>& counts)
{
    std::vector<int> displacements(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r) displacements[r] = displacements[r - 1] + counts[r - 1];
    return displacements;
}

/// Options PETSc acts on only while it initializes (PetscInitialize's own checks): diagnostics,
/// debugging and error handling.
const std::vector<std::string>& initialization_options()
{
    static const std::vector<std::string> options{"-info", "-malloc_debug", "-malloc_view", "-malloc_test",
                                                  "-log_trace", "-on_error_attach_debugger", "-start_in_debugger",
                                                  "-on_error_abort", "-fp_trap"};
    return options;
}

/// Those of `options` PETSc's option database holds.
std::vector<std::string> present(const std::vector<std::string>& options)
{
    std::vector<std::string> found;
    for (const std::string& option : options) {
        PetscBool has = PETSC_FALSE;
        check(PetscOptionsHasName(nullptr, nullptr, option.c_str(), &has), "PetscOptionsHasName");
        if (has) found.push_back(option);
    }
    return found;
}

/// Adds `options` (from `source`) to PETSc's database; throws, naming the source, when PETSc
/// cannot read them or they hold an option PETSc reads only while it starts (`already`: those
/// present before, from PETSC_OPTIONS, which did take effect).
void insert_options(const std::string& options, const std::string& source, const std::vector<std::string>& already)
{
    check(PetscOptionsInsertString(nullptr, options.c_str()), ("reading " + source).c_str());
    for (const std::string& option : present(initialization_options()))
        if (std::find(already.begin(), already.end(), option) == already.end())
            fail("{}: PETSc reads {} only while it starts, before the scene's and the command line's options; "
                 "give it in the environment instead: PETSC_OPTIONS='{}' mpirun …",
                 source, option, option);
}

}  // namespace

Session::Session(const std::string& scene_options, const std::string& command_line_options)
{
    PetscBool initialized = PETSC_FALSE;
    check(PetscInitialized(&initialized), "PetscInitialized");
    if (initialized) fail("PETSc is already initialized: one distributed session per process");
    check(PetscInitializeNoArguments(), "PetscInitialize");
    // PETSc prints its own error traces; keep them, but turn no error into an abort.
    // PETSc reads some options only while it initializes, from PETSC_OPTIONS and its rc files,
    // before the scene's and the command line's are in. -log_view is started here, or
    // PetscFinalize would fail ("Must use -log_view or PetscLogDefaultBegin()") and take the
    // job down after the run instead of printing its performance summary; the others would
    // silently do nothing, so they are refused, saying where they work.
    const std::vector<std::string> only_at_start = present(initialization_options());
    insert_options(scene_options, "solver.petsc_options", only_at_start);
    insert_options(command_line_options, "--petsc-options", only_at_start);
    PetscBool log_view = PETSC_FALSE;
    PetscBool logging = PETSC_FALSE;
    check(PetscOptionsHasName(nullptr, nullptr, "-log_view", &log_view), "PetscOptionsHasName");
    check(PetscLogIsActive(&logging), "PetscLogIsActive");
    if (log_view && !logging) check(PetscLogDefaultBegin(), "PetscLogDefaultBegin");
    check(MPI_Comm_rank(PETSC_COMM_WORLD, &m_rank), "MPI_Comm_rank");
    check(MPI_Comm_size(PETSC_COMM_WORLD, &m_size), "MPI_Comm_size");
}

Session::~Session() { PetscFinalize(); }

std::vector<double> Session::gather_all(double value) const
{
    std::vector<double> all(static_cast<std::size_t>(m_size));
    MPI_Allgather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, PETSC_COMM_WORLD);
    return all;
}

double Session::sum(double value) const
{
    double total = 0;
    for (double v : gather_all(value)) total += v;
    return total;
}

double Session::min(double value) const
{
    double smallest = value;
    MPI_Allreduce(&value, &smallest, 1, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD);
    return smallest;
}

std::vector<double> Session::gather_all(std::span<const double> values, const std::vector<int>& counts) const
{
    const std::vector<int> displacements = displacements_of(counts);
    std::vector<double> all(static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)));
    MPI_Allgatherv(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, all.data(), counts.data(),
                   displacements.data(), MPI_DOUBLE, PETSC_COMM_WORLD);
    return all;
}

std::vector<double> Session::gather_to_first(std::span<const double> values, const std::vector<int>& counts) const
{
    const std::vector<int> displacements = displacements_of(counts);
    std::vector<double> all;
    if (m_rank == 0) all.resize(static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)));
    MPI_Gatherv(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, all.data(), counts.data(),
                displacements.data(), MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    return all;
}

void Session::broadcast(void* data, std::size_t bytes) const
{
    // MPI counts are ints: send large buffers in pieces of 1 GiB.
    constexpr std::size_t piece = std::size_t{1} << 30;
    auto* at = static_cast<char*>(data);
    for (std::size_t sent = 0; sent < bytes; sent += piece)
        MPI_Bcast(at + sent, static_cast<int>(std::min(piece, bytes - sent)), MPI_BYTE, 0, PETSC_COMM_WORLD);
}

void Session::on_first_rank(const std::function<void()>& work) const
{
    // How rank 0's work ended: 0 done, 1 a SceneError (path and problem), 2 another error.
    int outcome = 0;
    std::string json_path, problem;
    std::exception_ptr error;
    if (m_rank == 0) {
        try {
            work();
        } catch (const SceneError& e) {
            outcome = 1;
            json_path = e.json_path();
            problem = e.problem();
            error = std::current_exception();
        } catch (const std::exception& e) {
            outcome = 2;
            problem = e.what();
            error = std::current_exception();
        }
    }
    broadcast(&outcome, sizeof outcome);
    if (outcome == 0) return;
    for (std::string* text : {&json_path, &problem}) {
        std::uint64_t size = text->size();
        broadcast(&size, sizeof size);
        text->resize(size);
        broadcast(text->data(), size);
    }
    if (error) std::rethrow_exception(error);
    if (outcome == 1) throw SceneError(json_path, problem);
    throw Error(problem);
}

bool Session::any_rank(bool local) const
{
    int mine = local ? 1 : 0;
    int any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, PETSC_COMM_WORLD);
    return any != 0;
}

void Session::barrier() const { MPI_Barrier(PETSC_COMM_WORLD); }

void Session::end_job(const std::string& message, int exit_status) const
{
    std::fprintf(stderr, "error: %s\n(on rank %d of %d: ending every rank of the job)\n", message.c_str(), m_rank,
                 m_size);
    std::fflush(stderr);
    MPI_Abort(PETSC_COMM_WORLD, exit_status);
    std::abort();  // MPI_Abort does not return; should it, this process must still end
}

}  // namespace sinew::distributed
