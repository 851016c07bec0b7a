#pragma once
/// @file
/// Which BLAS the process actually runs CHOLMOD's supernodes on, and with how many threads.
/// Debian picks libblas.so.3 through its alternatives system at run time, so what the build
/// linked says nothing: the loaded library is found from the address of `dgemm_` (dladdr), and
/// OpenBLAS, when it is the one, is asked for its configuration and thread count.

#include <string>

namespace sinew::bench {

struct BlasInfo {
    std::string dgemm_library;    ///< real path of the shared object that defines dgemm_
    std::string dpotrf_library;   ///< the same for LAPACK's dpotrf_ (CHOLMOD's dense kernels)
    std::string openblas_core;    ///< real path of the object defining openblas_get_config, or ""
    std::string openblas_config;  ///< openblas_get_config(), "" when OpenBLAS is not loaded
    int blas_threads = -1;        ///< openblas_get_num_threads(), −1 when unknown
    int openmp_threads = -1;      ///< omp_get_max_threads() when libgomp is loaded, else −1
    std::string cholmod_version;  ///< the CHOLMOD headers' version, e.g. "3.0.14"
};

/// Looks the symbols up in the running process (dlsym(RTLD_DEFAULT, …)).
BlasInfo blas_info();

/// One line: library, configuration, threads.
std::string describe(const BlasInfo& info);

}  // namespace sinew::bench
