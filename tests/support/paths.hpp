#pragma once
/// @file
/// Where tests find their data. Real meshes come from the shared mesh folder beside the
/// checkout, which a user's clone does not have: tests that need one skip with the reason.

#include <filesystem>
#include <optional>
#include <string>

namespace sinew::testing {

/// tests/data/<name>
std::filesystem::path test_data(const std::string& name);

/// The shared real mesh `name`, or nullopt when the shared mesh folder is absent.
std::optional<std::filesystem::path> shared_mesh(const std::string& name);

/// The repository root (examples/, docs/).
std::filesystem::path source_dir();

/// The whole file as bytes ("" when it cannot be read).
std::string read_text(const std::filesystem::path& path);

/// A fresh, empty temporary folder for this test and this build tree (removed at the next run
/// of the same test from the same build).
std::filesystem::path temp_dir(const std::string& name);

}  // namespace sinew::testing

/// Skips the current test when the shared mesh `name` is absent; else binds its path to `var`.
#define SINEW_REQUIRE_SHARED_MESH(var, name)                                                    \
    const auto var##_optional = ::sinew::testing::shared_mesh(name);                            \
    if (!var##_optional)                                                                        \
        GTEST_SKIP() << "shared mesh folder absent (real meshes are not part of a clone): "     \
                     << (name);                                                                 \
    const std::filesystem::path var = *var##_optional
