#include <sinew/common/atomic_file.hpp>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include "support/paths.hpp"

namespace sinew {
namespace {

std::string read_all(const std::filesystem::path& path)
{
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporaries)
{
    const auto dir = testing::temp_dir("atomic");
    const auto path = dir / "sub" / "out.txt";
    write_file_atomically(path, "first");
    EXPECT_EQ(read_all(path), "first");
    write_file_atomically(path, "second, longer");
    EXPECT_EQ(read_all(path), "second, longer");
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "sub")) {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 1) << "a temporary file was left behind";
}

TEST(AtomicFile, UnwritableFolderIsAClearError)
{
    try {
        write_file_atomically("/proc/sinew_cannot_write_here/out.txt", "x");
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/proc/sinew_cannot_write_here"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace sinew
