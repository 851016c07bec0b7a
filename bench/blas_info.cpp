#include "blas_info.hpp"

#include <cholmod.h>
#include <dlfcn.h>
#include <fmt/format.h>

#include <climits>
#include <cstdlib>

#include <sinew/common/blas_threads.hpp>

namespace sinew::bench {
namespace {

void* find_symbol(const char* name)
{
    return dlsym(RTLD_DEFAULT, name);
}

/// Real path of the shared object that holds `address`, or "" when none does.
std::string library_of(void* address)
{
    Dl_info info{};
    if (address == nullptr || dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "";
    char resolved[PATH_MAX];
    if (realpath(info.dli_fname, resolved) != nullptr) return resolved;
    return info.dli_fname;
}

}  // namespace

BlasInfo blas_info()
{
    BlasInfo info;
    info.dgemm_library = library_of(find_symbol("dgemm_"));
    info.dpotrf_library = library_of(find_symbol("dpotrf_"));
    void* get_config = find_symbol("openblas_get_config");
    if (get_config != nullptr) {
        info.openblas_core = library_of(get_config);
        info.openblas_config = reinterpret_cast<char* (*)()>(get_config)();
    }
    info.blas_threads = sinew::blas_threads();
    if (void* omp = find_symbol("omp_get_max_threads"))
        info.openmp_threads = reinterpret_cast<int (*)()>(omp)();
    info.cholmod_version =
        fmt::format("{}.{}.{}", CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION);
    return info;
}

std::string describe(const BlasInfo& info)
{
    std::string line =
        fmt::format("CHOLMOD {}; dgemm_ from {}", info.cholmod_version,
                    info.dgemm_library.empty() ? "(not loaded)" : info.dgemm_library);
    if (info.dpotrf_library != info.dgemm_library)
        line += fmt::format(", dpotrf_ from {}",
                            info.dpotrf_library.empty() ? "(not loaded)" : info.dpotrf_library);
    if (!info.openblas_config.empty())
        line += fmt::format("; OpenBLAS core {} ({}), {} threads", info.openblas_core,
                            info.openblas_config, info.blas_threads);
    else
        line += "; not OpenBLAS (thread count unknown)";
    if (info.openmp_threads > 0)
        line += fmt::format("; OpenMP max threads {}", info.openmp_threads);
    return line;
}

}  // namespace sinew::bench
