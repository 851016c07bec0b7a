#pragma once
/// @file
/// Shared pieces of the libFuzzer targets (fuzz/README.md): a silent log, a per-process
/// scratch file in tmpfs for readers that take a path, and the rule that sinew::Error
/// (InputError, SceneError, …) is the expected outcome of bad input while anything else
/// (another exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>

namespace sinew::fuzz {

/// Routes warnings (reoriented tets, …) nowhere; called once per process.
inline void silence_log()
{
    static const bool done = [] {
        set_log_sink([](LogLevel, const std::string&) {});
        return true;
    }();
    (void)done;
}

/// A folder of this process in $SINEW_FUZZ_SCRATCH (fuzz/run.sh makes one in /dev/shm and
/// removes it), else in /dev/shm, else in the temp folder.
inline const std::filesystem::path& scratch_dir()
{
    static const std::filesystem::path dir = [] {
        std::error_code ec;
        if (const char* scratch = std::getenv("SINEW_FUZZ_SCRATCH"); scratch != nullptr && *scratch != 0) {
            std::filesystem::path d = std::filesystem::path(scratch) / std::to_string(::getpid());
            std::filesystem::create_directories(d);
            return d;
        }
        std::filesystem::path base = "/dev/shm";
        if (!std::filesystem::is_directory(base, ec)) base = std::filesystem::temp_directory_path();
        auto d = base / ("sinew-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes `bytes` to scratch_dir()/name and returns its path.
inline std::filesystem::path write_scratch(const std::string& name, std::string_view bytes)
{
    auto path = scratch_dir() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size)
{
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `body`, accepting sinew::Error as the answer to bad input; every other exception
/// escapes, so libFuzzer reports it (std::terminate → abort → a crash with its input saved).
template <typename Body>
int expect_sinew_errors_only(Body&& body)
{
    silence_log();
    try {
        body();
    } catch (const sinew::Error&) {
        // The expected outcome of bad input.
    }
    return 0;
}

}  // namespace sinew::fuzz
