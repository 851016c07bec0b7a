#pragma once
/// @file
/// Small helpers the distributed component's sources share (internal: not installed as API).

#include <chrono>

#include <petscsys.h>

#include <sinew/common/error.hpp>

namespace sinew::distributed::detail {

/// Throws Error naming PETSc's call when `code` is an error.
inline void check(PetscErrorCode code, const char* what)
{
    if (code != 0) fail("PETSc: {} failed (error {})", what, static_cast<int>(code));
}

/// Seconds of the steady clock since `start`, for the per-rank timing report.
inline double seconds_since(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace sinew::distributed::detail
