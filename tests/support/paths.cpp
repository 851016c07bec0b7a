#include "support/paths.hpp"

#include <gtest/gtest.h>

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

std::filesystem::path temp_dir(const std::string& name)
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
    const auto dir = std::filesystem::temp_directory_path() / "sinew_tests" / (test + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace sinew::testing
