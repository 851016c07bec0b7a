#pragma once
/// @file
/// Runs a program the way a user would, for tests of the `sinew` command line: no shell (the
/// arguments reach the program exactly as given), stdout and stderr captured separately, and
/// a timeout after which the program and everything it started are killed, so that a hang
/// fails one test instead of stalling the suite.
///
/// Example:
///     using namespace std::chrono_literals;
///     const ProcessResult r = run_sinew({"validate", "scene.json"});
///     ASSERT_TRUE(r.exited_normally()) << r.describe();
///     EXPECT_EQ(r.exit_code, 0) << r.describe();
///     EXPECT_THAT(r.out, HasSubstr("valid"));

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sinew::testing {

/// What a finished (or killed) process left behind.
struct ProcessResult {
    std::vector<std::string> command;  ///< program and arguments, as run
    int exit_code = -1;      ///< the exit status when the program exited by itself, else −1
    int signal = 0;          ///< the signal that ended it (0 when it exited by itself)
    bool timed_out = false;  ///< killed by run_process because it ran past the timeout
    std::string out;         ///< everything written to stdout
    std::string err;         ///< everything written to stderr
    double seconds = 0;      ///< wall-clock time it ran

    /// True when the program ended by itself with exit(), not by a signal or the timeout.
    bool exited_normally() const { return !timed_out && signal == 0 && exit_code >= 0; }
    /// The command, how it ended, and its output: for failure messages.
    std::string describe() const;
};

/// Runs `command[0]` (a path, or a name looked up on PATH) with `command[1..]` as its
/// arguments, stdin from /dev/null, in `working_directory` when given (else the current one),
/// with the current environment. Kills the program's whole process group with SIGKILL once
/// `timeout` has passed (result.timed_out is then true).
/// Throws std::runtime_error when the program cannot be started at all.
ProcessResult run_process(
    const std::vector<std::string>& command,
    std::chrono::milliseconds timeout = std::chrono::seconds(30),
    const std::optional<std::filesystem::path>& working_directory = std::nullopt);

/// The built `sinew` program (SINEW_CLI_PATH), or an empty path when the build has no CLI.
std::filesystem::path sinew_cli();

/// run_process({sinew_cli(), arguments...}, timeout, working_directory).
ProcessResult run_sinew(
    const std::vector<std::string>& arguments,
    std::chrono::milliseconds timeout = std::chrono::seconds(30),
    const std::optional<std::filesystem::path>& working_directory = std::nullopt);

/// True when Debian's python3 (/usr/bin/python3, not whichever python3 is first on PATH)
/// imports meshio, the reader the output tests check files against.
bool have_meshio();

}  // namespace sinew::testing

/// Skips the current test when the build has no `sinew` program (SINEW_BUILD_APP=OFF).
#define SINEW_REQUIRE_CLI()                                                             \
    do {                                                                                \
        if (::sinew::testing::sinew_cli().empty()) {                                    \
            GTEST_SKIP() << "the sinew command-line program is not part of this build " \
                            "(SINEW_BUILD_APP=OFF)";                                    \
        }                                                                               \
    } while (false)
