#pragma once
/// @file
/// The thread count of the BLAS that CHOLMOD's supernodal factorization runs on, when that BLAS
/// offers one (OpenBLAS: openblas_get_num_threads / openblas_set_num_threads). Debian picks
/// libblas.so.3 through its alternatives at run time, so the functions are looked up in the
/// running process (dlsym) rather than linked: with another BLAS they report that they can't.

namespace sinew {

/// openblas_get_num_threads(), or −1 when the loaded BLAS is not OpenBLAS.
int blas_threads();

/// Sets OpenBLAS's thread count when OpenBLAS is loaded. Returns false when the loaded BLAS
/// offers no such control.
bool set_blas_threads(int threads);

}  // namespace sinew
