#include <sinew/common/parallel.hpp>

#include <dlfcn.h>

#include <tbb/global_control.h>

#include <sinew/common/blas_threads.hpp>

namespace sinew {

namespace {

void* find_symbol(const char* name) { return dlsym(RTLD_DEFAULT, name); }

}  // namespace

int blas_threads()
{
    void* get = find_symbol("openblas_get_num_threads");
    return get != nullptr ? reinterpret_cast<int (*)()>(get)() : -1;
}

bool set_blas_threads(int threads)
{
    void* set = find_symbol("openblas_set_num_threads");
    if (set == nullptr) return false;
    reinterpret_cast<void (*)(int)>(set)(threads);
    return true;
}

struct ThreadLimit::Control {
    // Constructed in place: a global_control limits TBB from its construction to its
    // destruction, so a copy or move would leave the limit with the destroyed temporary.
    explicit Control(std::size_t threads)
        : control(tbb::global_control::max_allowed_parallelism, threads), previous_blas_threads(blas_threads())
    {
        // CHOLMOD's supernodes run on the BLAS's own threads: without this a one-thread run
        // (each rank of an ensemble, say) would still factorize on every core, and two such
        // processes on two cores would each slow to half speed.
        if (previous_blas_threads > static_cast<int>(threads)) set_blas_threads(static_cast<int>(threads));
    }
    ~Control()
    {
        if (previous_blas_threads > 0) set_blas_threads(previous_blas_threads);
    }
    Control(const Control&) = delete;
    Control& operator=(const Control&) = delete;

    tbb::global_control control;
    int previous_blas_threads;  // −1 without OpenBLAS
};

ThreadLimit::ThreadLimit(std::size_t threads)
{
    if (threads > 0) m_control = std::make_unique<Control>(threads);
}

ThreadLimit::~ThreadLimit() = default;

std::size_t max_threads()
{
    return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
}

}  // namespace sinew
