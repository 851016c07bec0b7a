#include <sinew/common/error.hpp>

namespace sinew {
namespace {

std::string input_message(const std::filesystem::path& file, long line, const std::string& problem)
{
    if (line > 0) return fmt::format("{}:{}: {}", file.string(), line, problem);
    return fmt::format("{}: {}", file.string(), problem);
}

}  // namespace

InputError::InputError(const std::filesystem::path& file, long line, const std::string& problem)
    : Error(input_message(file, line, problem)), m_file(file), m_line(line), m_problem(problem)
{
}

SceneError::SceneError(const std::string& json_path, const std::string& problem, const std::string& source)
    : Error(source.empty() ? fmt::format("{}: {}", json_path.empty() ? "/" : json_path, problem)
                           : fmt::format("{}: {}: {}", source, json_path.empty() ? "/" : json_path, problem)),
      m_json_path(json_path), m_problem(problem)
{
}

}  // namespace sinew
