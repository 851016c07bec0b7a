// The modules' one-way dependencies (docs/architecture.md), checked on the sources: a module
// may include only the modules listed for it. The optimizer in particular knows nothing of
// meshes, materials or physics.

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "support/paths.hpp"

namespace sinew {
namespace {

const std::map<std::string, std::set<std::string>> ALLOWED = {
    {"common", {}},
    {"mesh", {"common"}},
    {"fem", {"common"}},
    {"materials", {"common"}},
    {"energies", {"common", "fem", "materials"}},
    {"contact", {"common", "fem", "materials", "energies"}},
    {"optimization", {"common"}},
    {"time_integration", {"common", "fem", "materials", "energies", "optimization"}},
    {"scene", {"common", "fem", "materials", "optimization", "time_integration"}},
    {"output", {"common"}},
    {"simulation", {"common", "mesh", "fem", "materials", "energies", "contact", "optimization",
                    "time_integration", "scene", "output"}},
    {"render", {"common", "mesh"}},
    {"fitting", {"common", "mesh", "fem", "materials", "energies", "contact", "optimization",
                 "time_integration", "scene", "output", "simulation"}},
    {"distributed", {"common", "mesh", "fem", "materials", "energies", "contact", "optimization",
                     "time_integration", "scene", "output", "simulation"}},
};

TEST(Architecture, ModulesIncludeOnlyTheModulesBeneathThem)
{
    const std::filesystem::path root = testing::source_dir() / "src" / "sinew";
    const std::regex include(R"(#include\s*<sinew/([a-z_]+)/)");
    int files = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        const std::filesystem::path relative = std::filesystem::relative(entry.path(), root);
        const std::string module = relative.begin()->string();
        if (relative.has_parent_path() == false) continue;  // the folder's CMakeLists.txt
        ASSERT_TRUE(ALLOWED.count(module)) << "module '" << module << "' is not in the dependency table";
        std::ifstream in(entry.path());
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            std::smatch match;
            if (!std::regex_search(line, match, include)) continue;
            const std::string used = match[1];
            EXPECT_TRUE(used == module || ALLOWED.at(module).count(used))
                << relative.string() << ":" << number << ": module " << module << " includes " << used;
        }
        ++files;
    }
    EXPECT_GT(files, 50);
}

}  // namespace
}  // namespace sinew
