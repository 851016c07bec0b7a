#include "support/run_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace sinew::testing {
namespace {

using Clock = std::chrono::steady_clock;

/// Closes its file descriptors on scope exit, however the scope is left.
struct Pipe {
    int fd[2] = {-1, -1};
    Pipe()
    {
        // O_CLOEXEC: a process another thread spawns meanwhile must not inherit our ends
        // (it would keep the pipe open and make us wait for its end-of-file).
        if (::pipe2(fd, O_CLOEXEC) != 0)
            throw std::runtime_error(fmt::format("pipe2 failed: {}", std::strerror(errno)));
    }
    ~Pipe() { close_both(); }
    Pipe(const Pipe&) = delete;
    Pipe& operator=(const Pipe&) = delete;
    void close_end(int i)
    {
        if (fd[i] >= 0) ::close(fd[i]);
        fd[i] = -1;
    }
    void close_both()
    {
        close_end(0);
        close_end(1);
    }
};

/// posix_spawn's attribute and file-action objects, destroyed on scope exit.
struct SpawnSetup {
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attributes;
    SpawnSetup()
    {
        posix_spawn_file_actions_init(&actions);
        posix_spawnattr_init(&attributes);
    }
    ~SpawnSetup()
    {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attributes);
    }
    SpawnSetup(const SpawnSetup&) = delete;
    SpawnSetup& operator=(const SpawnSetup&) = delete;
};

std::string quote(const std::string& argument)
{
    if (!argument.empty() && argument.find_first_of(" \t\n'\"\\$*?;&|<>()") == std::string::npos)
        return argument;
    std::string out = "'";
    for (char c : argument) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace

std::string ProcessResult::describe() const
{
    std::string text = "command:";
    for (const std::string& argument : command) text += " " + quote(argument);
    if (timed_out)
        text += fmt::format("\nended: killed after the {:.1f} s timeout", seconds);
    else if (signal != 0)
        text += fmt::format("\nended: by signal {} ({}) after {:.2f} s", signal,
                            ::strsignal(signal), seconds);
    else
        text += fmt::format("\nended: exit status {} after {:.2f} s", exit_code, seconds);
    auto tail = [](const std::string& s) {
        constexpr std::size_t limit = 4000;
        return s.size() <= limit ? s : "[…]" + s.substr(s.size() - limit);
    };
    text +=
        "\n--- stdout ---\n" + tail(out) + "\n--- stderr ---\n" + tail(err) + "\n--------------";
    return text;
}

ProcessResult run_process(const std::vector<std::string>& command,
                          std::chrono::milliseconds timeout,
                          const std::optional<std::filesystem::path>& working_directory)
{
    if (command.empty()) throw std::invalid_argument("run_process: empty command");
    ProcessResult result;
    result.command = command;

    std::vector<char*> argv;
    for (const std::string& argument : command) argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);

    Pipe out_pipe;
    Pipe err_pipe;
    SpawnSetup setup;
    posix_spawn_file_actions_addopen(&setup.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    // dup2 clears O_CLOEXEC on the copy, so the child keeps exactly fds 0, 1 and 2.
    posix_spawn_file_actions_adddup2(&setup.actions, out_pipe.fd[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&setup.actions, err_pipe.fd[1], STDERR_FILENO);
    std::string directory;
    if (working_directory) {
        directory = working_directory->string();
        posix_spawn_file_actions_addchdir_np(&setup.actions, directory.c_str());
    }
    // Its own process group, so the timeout kills whatever it started too; default signal
    // handling and an empty mask, whatever the test runner set.
    sigset_t no_signals;
    sigset_t all_signals;
    sigemptyset(&no_signals);
    sigfillset(&all_signals);
    posix_spawnattr_setpgroup(&setup.attributes, 0);
    posix_spawnattr_setsigmask(&setup.attributes, &no_signals);
    posix_spawnattr_setsigdefault(&setup.attributes, &all_signals);
    posix_spawnattr_setflags(
        &setup.attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

    const auto start = Clock::now();
    pid_t pid = -1;
    const int spawned =
        ::posix_spawnp(&pid, argv[0], &setup.actions, &setup.attributes, argv.data(), environ);
    if (spawned != 0)
        throw std::runtime_error(
            fmt::format("cannot start {}: {}", command[0], std::strerror(spawned)));
    out_pipe.close_end(1);
    err_pipe.close_end(1);

    // Drain both pipes until both reach end-of-file, or the deadline passes.
    const auto deadline = start + timeout;
    std::optional<Clock::time_point> give_up;  // after a kill: stop waiting for stragglers
    pollfd fds[2] = {{out_pipe.fd[0], POLLIN, 0}, {err_pipe.fd[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    char buffer[65536];
    while (fds[0].fd >= 0 || fds[1].fd >= 0) {
        const auto now = Clock::now();
        if (!result.timed_out && now >= deadline) {
            result.timed_out = true;
            ::kill(-pid, SIGKILL);
            give_up = now + std::chrono::seconds(2);
        }
        if (give_up && now >= *give_up) break;
        const auto until = give_up ? *give_up : deadline;
        const auto wait_ms =
            std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count();
        const int ready = ::poll(fds, 2, static_cast<int>(std::clamp<long long>(wait_ms, 1, 1000)));
        if (ready < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || fds[i].revents == 0) continue;
            const ssize_t n = ::read(fds[i].fd, buffer, sizeof(buffer));
            if (n > 0) {
                sinks[i]->append(buffer, static_cast<std::size_t>(n));
            } else if (n == 0 || errno != EINTR) {
                fds[i].fd = -1;  // end of file (or a read error): this stream is done
            }
        }
    }

    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (WIFEXITED(status)) {
        result.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        result.signal = WTERMSIG(status);
    }
    if (result.timed_out) result.exit_code = -1;
    return result;
}

std::filesystem::path sinew_cli()
{
    return SINEW_CLI_PATH;
}

ProcessResult run_sinew(const std::vector<std::string>& arguments,
                        std::chrono::milliseconds timeout,
                        const std::optional<std::filesystem::path>& working_directory)
{
    std::vector<std::string> command = {sinew_cli().string()};
    command.insert(command.end(), arguments.begin(), arguments.end());
    return run_process(command, timeout, working_directory);
}

bool have_meshio()
{
    if (!std::filesystem::exists("/usr/bin/python3")) return false;
    try {
        return run_process({"/usr/bin/python3", "-c", "import meshio"}, std::chrono::seconds(30)).exit_code == 0;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace sinew::testing
