#pragma once
/// @file
/// Resource guards: work that would not fit in memory fails early, with an estimate, instead of
/// dying in an allocation (or being killed by the kernel) minutes into a run.
///
/// Example:
///     check_memory(8.0 * nonzeros, "the Cholesky factor of the Hessian",
///                  "use solver.linear_solver = \"pcg\", which needs no factor");

#include <optional>
#include <string_view>

namespace sinew {

/// Bytes this process can still expect to allocate: MemAvailable of /proc/meminfo, lowered to
/// what the cgroup's memory.max leaves, and capped by the environment variable
/// SINEW_MAX_MEMORY (bytes, or with a K, M or G suffix: "8G"). std::nullopt where none of
/// these can be read (the guards then stay silent).
std::optional<double> available_memory_bytes();

/// The most memory this process has held resident so far (its peak resident set size), bytes.
double peak_resident_bytes();

/// Throws Error "<what> needs about X GiB, more than the Y GiB available; <hint>" when `bytes`
/// exceeds available_memory_bytes().
void check_memory(double bytes, std::string_view what, std::string_view hint);

}  // namespace sinew
