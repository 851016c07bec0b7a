// Resource guards: SINEW_MAX_MEMORY caps the memory Sinew plans for, with K/M/G suffixes; a
// request above what is available fails with both figures; bad caps are named.

#include <sinew/common/resources.hpp>

#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

namespace sinew {
namespace {

using ::testing::HasSubstr;

// Each test is its own process under ctest; the variable is restored for direct runs.
class MaxMemory : public ::testing::Test {
protected:
    void TearDown() override { ::unsetenv("SINEW_MAX_MEMORY"); }
};

TEST_F(MaxMemory, SuffixesAreBinaryMultiples)
{
    ::setenv("SINEW_MAX_MEMORY", "3K", 1);
    EXPECT_EQ(available_memory_bytes().value(), 3 * 1024.0);
    ::setenv("SINEW_MAX_MEMORY", "1.5m", 1);
    EXPECT_EQ(available_memory_bytes().value(), 1.5 * 1024 * 1024);
    ::setenv("SINEW_MAX_MEMORY", "2G", 1);
    EXPECT_LE(available_memory_bytes().value(), 2.0 * 1024 * 1024 * 1024);
}

TEST_F(MaxMemory, WithoutACapTheMachinesAvailableMemoryIsUsed)
{
    const std::optional<double> available = available_memory_bytes();
    ASSERT_TRUE(available.has_value()) << "/proc/meminfo should be readable on Linux";
    EXPECT_GT(*available, 1e6);
    EXPECT_NO_THROW(check_memory(1e3, "a kilobyte", ""));
}

TEST_F(MaxMemory, ARequestAboveTheCapFailsWithBothFiguresAndTheHint)
{
    ::setenv("SINEW_MAX_MEMORY", "1G", 1);
    EXPECT_NO_THROW(check_memory(0.5 * 1024 * 1024 * 1024, "half", "no hint"));
    try {
        check_memory(3.0 * 1024 * 1024 * 1024, "the thing", "make it smaller");
        FAIL() << "expected an Error";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("the thing needs about 3 GiB, more than the 1 GiB available; make it smaller"));
    }
}

TEST_F(MaxMemory, AMalformedCapIsNamed)
{
    for (const char* bad : {"lots", "-5G", "3X", "0"}) {
        ::setenv("SINEW_MAX_MEMORY", bad, 1);
        try {
            (void)available_memory_bytes();
            ADD_FAILURE() << bad << " was accepted";
        } catch (const Error& e) {
            EXPECT_THAT(e.what(), HasSubstr(std::string("SINEW_MAX_MEMORY='") + bad + "'"));
        }
    }
}

}  // namespace
}  // namespace sinew
