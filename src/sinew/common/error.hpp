#pragma once
/// @file
/// Sinew reports every failure as an exception derived from sinew::Error whose message says
/// where (file and line, or JSON path) and what is wrong, so that the CLI can print it and exit
/// non-zero and the Python bindings can raise it unchanged.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace sinew {

/// Base of every error Sinew throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad input read from a file: message is "<file>:<line>: <problem>" (line omitted when 0).
class InputError : public Error {
public:
    /// @param file  the file being read
    /// @param line  1-based line number, or 0 when not meaningful (binary data, whole file)
    /// @param problem  what is wrong, in words a user can act on
    InputError(const std::filesystem::path& file, long line, const std::string& problem);

    const std::filesystem::path& file() const { return m_file; }
    long line() const { return m_line; }
    const std::string& problem() const { return m_problem; }

private:
    std::filesystem::path m_file;
    long m_line;
    std::string m_problem;
};

/// Bad value in a scene: message is "<source>: <json path>: <problem>".
class SceneError : public Error {
public:
    /// @param json_path  JSON pointer of the offending value, e.g. "/materials/0/poisson_ratio"
    /// @param source  the scene file (or "" when unknown)
    SceneError(const std::string& json_path, const std::string& problem, const std::string& source = "");

    const std::string& json_path() const { return m_json_path; }
    const std::string& problem() const { return m_problem; }
    /// The same error, naming the scene file it came from.
    SceneError with_source(const std::string& source) const { return {m_json_path, m_problem, source}; }

private:
    std::string m_json_path;
    std::string m_problem;
};

/// Throws Error with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args)
{
    throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace sinew
