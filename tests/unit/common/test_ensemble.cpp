#include <sinew/common/ensemble.hpp>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

namespace sinew {
namespace {

// Rank 1 of 3, without communication: shows which tasks a rank runs (the shared buffers then
// hold only its own).
class LoneRank : public Ensemble {
public:
    int rank() const override { return 1; }
    int size() const override { return 3; }
};

TEST(Ensemble, SerialRunsEveryTaskInOrderWithItsOwnBuffer)
{
    const Ensemble serial;
    EXPECT_EQ(serial.rank(), 0);
    EXPECT_EQ(serial.size(), 1);
    const std::vector<int> sizes = {2, 0, 3, 1};
    std::vector<int> order;
    const std::vector<double> all = run_tasks(serial, sizes, [&](int task, std::span<double> buffer) {
        order.push_back(task);
        ASSERT_EQ(static_cast<int>(buffer.size()), sizes[static_cast<std::size_t>(task)]);
        for (std::size_t j = 0; j < buffer.size(); ++j) {
            EXPECT_EQ(buffer[j], 0.0) << "buffers start zeroed";
            buffer[j] = 10.0 * task + static_cast<double>(j);
        }
    });
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(all, (std::vector<double>{0, 1, 20, 21, 22, 30}));
    EXPECT_EQ(task_offset(sizes, 0), 0u);
    EXPECT_EQ(task_offset(sizes, 2), 2u);
    EXPECT_EQ(task_offset(sizes, 3), 5u);
    EXPECT_EQ(serial.broadcast("why", 0), "why");
}

TEST(Ensemble, RoundRobinGivesARankEverySizeThTask)
{
    const LoneRank rank;
    EXPECT_EQ(rank.owner(0), 0);
    EXPECT_EQ(rank.owner(4), 1);
    EXPECT_EQ(rank.owner(8), 2);
    std::vector<int> ran;
    const std::vector<double> all =
        run_tasks(rank, std::vector<int>(8, 1), [&](int task, std::span<double> buffer) {
            ran.push_back(task);
            buffer[0] = task;
        });
    EXPECT_EQ(ran, (std::vector<int>{1, 4, 7}));
    EXPECT_EQ(all, (std::vector<double>{0, 1, 0, 0, 4, 0, 0, 7}));
    EXPECT_THROW((run_tasks(rank, std::vector<int>{1, -1}, [](int, std::span<double>) {})), Error);
}

}  // namespace
}  // namespace sinew
