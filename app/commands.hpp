#pragma once
/// @file
/// The sinew command-line program's subcommands. Each returns the process exit status:
/// 0 success, 1 bad input (the message names the file, line or JSON path), 3 a run diverged.

#include <filesystem>
#include <optional>
#include <string>

namespace sinew::app {

inline constexpr int EXIT_BAD_INPUT = 1;
inline constexpr int EXIT_DIVERGED = 3;

struct RunArguments {
    std::filesystem::path scene;
    std::optional<std::filesystem::path> output;
    std::optional<int> max_steps;
    std::optional<int> threads;
    bool quiet = false;
};

int run_command(const RunArguments& arguments);
int validate_command(const std::filesystem::path& scene, bool print);
int info_command(const std::filesystem::path& mesh);
int list_command();
int docs_command(const std::string& topic, const std::optional<std::filesystem::path>& output);

}  // namespace sinew::app
