#pragma once
/// @file
/// Running a helper program (ffmpeg, python3) as a child process, without a shell.

#include <filesystem>
#include <string>
#include <vector>

namespace sinew::render {

/// How a child process ended.
struct ProcessResult {
    bool started = false;  ///< false: the program could not be run (see error)
    int status = -1;       ///< exit status; 128 + signal when killed by one
    std::string error;     ///< why it did not start (strerror), when !started
};

/// Runs `arguments` (arguments[0] looked up on PATH unless it holds a '/'), stdin from
/// /dev/null, stdout and stderr into `log` (truncated), and waits for it.
ProcessResult run_process(const std::vector<std::string>& arguments, const std::filesystem::path& log);

/// The last `count` lines of a text file, each indented by two spaces on its own line.
std::string last_lines(const std::filesystem::path& path, int count);

}  // namespace sinew::render
