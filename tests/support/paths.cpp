#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <functional>
#include <iterator>

namespace sinew::testing {

std::filesystem::path test_data(const std::string& name)
{
    return std::filesystem::path(SINEW_TEST_DATA_DIR) / name;
}

std::optional<std::filesystem::path> shared_mesh(const std::string& name)
{
    const std::filesystem::path path = std::filesystem::path(SINEW_SHARED_MESHES_DIR) / name;
    if (!std::filesystem::exists(path)) return std::nullopt;
    return path;
}

std::filesystem::path source_dir() { return SINEW_SOURCE_DIR; }

std::string read_text(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path temp_dir(const std::string& name)
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
    // One folder per build tree (the test binary's path, hashed): two suites running at once
    // from different builds (the normal one and the sanitizer one) must not remove each
    // other's files, while reruns from one build reuse and replace theirs.
    std::error_code ec;
    const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string build = fmt::format("{:016x}", std::hash<std::string>{}(ec ? "" : binary.string()));
    const auto dir = std::filesystem::temp_directory_path() / "sinew_tests" / build / (test + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace sinew::testing
