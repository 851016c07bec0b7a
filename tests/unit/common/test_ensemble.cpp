#include <sinew/common/ensemble.hpp>

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

namespace sinew {
namespace {

using ::testing::HasSubstr;

// The queue of a rank that takes a given list of tasks, as a dynamic schedule might hand them
// out; it stops handing them out once stopped.
class ScriptedQueue : public TaskQueue {
public:
    ScriptedQueue(std::vector<int> takes, bool* stopped) : m_takes(std::move(takes)), m_stopped(stopped) {}
    int next() override { return *m_stopped || m_next == m_takes.size() ? -1 : m_takes[m_next++]; }
    void stop() override { *m_stopped = true; }

private:
    std::vector<int> m_takes;
    std::size_t m_next = 0;
    bool* m_stopped;
};

// Rank 1 of 3 without communication: it takes the tasks of `takes`, and the other two ranks'
// contributions to the bookkeeping sum are `others` (3 × tasks + 1 counts: ran, rank, failed,
// then queue faults). Records what run_tasks hands the collectives.
class ScriptedRank : public Ensemble {
public:
    ScriptedRank(std::vector<int> takes, std::vector<int> others) : m_takes(std::move(takes)), m_others(std::move(others)) {}

    int rank() const override { return 1; }
    int size() const override { return 3; }
    std::unique_ptr<TaskQueue> queue(int /*num_tasks*/) const override
    {
        return std::make_unique<ScriptedQueue>(m_takes, &stopped);
    }
    std::vector<int> sum(std::span<const int> values) const override
    {
        EXPECT_EQ(values.size(), m_others.size());
        std::vector<int> total(values.begin(), values.end());
        for (std::size_t k = 0; k < total.size() && k < m_others.size(); ++k) total[k] += m_others[k];
        return total;
    }
    void share(std::span<double> /*buffers*/, std::span<const int> /*sizes*/, std::span<const int> ranks) const override
    {
        shared_ranks.assign(ranks.begin(), ranks.end());
        ++shares;
    }
    std::string broadcast(const std::string& text, int root) const override
    {
        roots.push_back(root);
        return root == rank() ? text : "the message of rank " + std::to_string(root);
    }

    mutable bool stopped = false;
    mutable std::vector<int> shared_ranks;
    mutable int shares = 0;
    mutable std::vector<int> roots;

private:
    std::vector<int> m_takes;
    std::vector<int> m_others;
};

// The other ranks' bookkeeping: ran[r] lists the tasks rank r ran (this rank's list ignored),
// failed the tasks among them that failed.
std::vector<int> others_marks(int num_tasks, const std::vector<std::vector<int>>& ran, const std::vector<int>& failed = {})
{
    const std::size_t n = static_cast<std::size_t>(num_tasks);
    std::vector<int> marks(3 * n + 1, 0);
    for (std::size_t r = 0; r < ran.size(); ++r) {
        if (r == 1) continue;
        for (int task : ran[r]) {
            ++marks[static_cast<std::size_t>(task)];
            marks[n + static_cast<std::size_t>(task)] += static_cast<int>(r);
        }
    }
    for (int task : failed) marks[2 * n + static_cast<std::size_t>(task)] = 1;
    return marks;
}

TEST(Ensemble, SerialRunsEveryTaskInOrderWithItsOwnBuffer)
{
    const Ensemble serial;
    EXPECT_EQ(serial.rank(), 0);
    EXPECT_EQ(serial.size(), 1);
    const std::vector<int> sizes = {2, 0, 3, 1};
    std::vector<int> order;
    const TaskResults all = run_tasks(serial, sizes, [&](int task, std::span<double> buffer) {
        order.push_back(task);
        ASSERT_EQ(static_cast<int>(buffer.size()), sizes[static_cast<std::size_t>(task)]);
        for (std::size_t j = 0; j < buffer.size(); ++j) {
            EXPECT_EQ(buffer[j], 0.0) << "buffers start zeroed";
            buffer[j] = 10.0 * task + static_cast<double>(j);
        }
    });
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(all.buffers, (std::vector<double>{0, 1, 20, 21, 22, 30}));
    EXPECT_EQ(all.ranks, (std::vector<int>{0, 0, 0, 0}));
    EXPECT_EQ(task_offset(sizes, 0), 0u);
    EXPECT_EQ(task_offset(sizes, 2), 2u);
    EXPECT_EQ(task_offset(sizes, 3), 5u);
    EXPECT_EQ(serial.broadcast("why", 0), "why");
    EXPECT_THROW((run_tasks(serial, std::vector<int>{1, -1}, [](int, std::span<double>) {})), Error);
}

TEST(Ensemble, SerialStopsAtTheFailingTaskAndRethrowsItsException)
{
    const Ensemble serial;
    std::vector<int> order;
    try {
        (void)run_tasks(serial, std::vector<int>(5, 1), [&](int task, std::span<double>) {
            order.push_back(task);
            if (task == 2) throw std::out_of_range("task 2 went wrong");
        });
        ADD_FAILURE() << "no exception";
    } catch (const std::out_of_range& e) {
        EXPECT_STREQ(e.what(), "task 2 went wrong") << "its own exception, not a copy of its message";
    }
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
}

TEST(Ensemble, RoundRobinQueueGivesARankEverySizeThTask)
{
    const std::unique_ptr<TaskQueue> queue = round_robin_queue(1, 3, 8);
    std::vector<int> taken;
    for (int task = queue->next(); task >= 0; task = queue->next()) taken.push_back(task);
    EXPECT_EQ(taken, (std::vector<int>{1, 4, 7}));
    const std::unique_ptr<TaskQueue> stopped = round_robin_queue(0, 2, 8);
    EXPECT_EQ(stopped->next(), 0);
    stopped->stop();
    EXPECT_EQ(stopped->next(), -1);
    EXPECT_THROW((void)round_robin_queue(3, 3, 8), Error);
}

TEST(Ensemble, RunTasksReportsTheRankThatRanEachTask)
{
    // Rank 1 took 1, 4 and 5 (say, the short ones); rank 0 took 0 and 2, rank 2 took 3.
    const std::vector<int> sizes = {1, 2, 1, 1, 1, 1};
    const ScriptedRank rank({1, 4, 5}, others_marks(6, {{0, 2}, {}, {3}}));
    std::vector<int> ran;
    const TaskResults all = run_tasks(rank, sizes, [&](int task, std::span<double> buffer) {
        ran.push_back(task);
        buffer[0] = task;
    });
    EXPECT_EQ(ran, (std::vector<int>{1, 4, 5}));
    EXPECT_EQ(all.ranks, (std::vector<int>{0, 1, 0, 2, 1, 1}));
    EXPECT_EQ(rank.shared_ranks, all.ranks) << "share copies each buffer from the rank that ran it";
    EXPECT_EQ(rank.shares, 1);
    EXPECT_FALSE(rank.stopped);
    // Only this rank's buffers (the scripted share copies nothing).
    EXPECT_EQ(all.buffers, (std::vector<double>{0, 1, 0, 0, 0, 4, 5}));
}

TEST(Ensemble, RunTasksRefusesATaskRunTwiceOrNever)
{
    const std::vector<int> sizes(4, 1);
    auto work = [](int, std::span<double>) {};
    const ScriptedRank twice({1, 2}, others_marks(4, {{0, 2}, {}, {3}}));
    try {
        (void)run_tasks(twice, sizes, work);
        ADD_FAILURE() << "task 2 ran on two ranks";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("task 2 of 4 ran on 2 ranks"));
    }
    const ScriptedRank never({1}, others_marks(4, {{0}, {}, {3}}));
    try {
        (void)run_tasks(never, sizes, work);
        ADD_FAILURE() << "nobody ran task 2";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("no rank ran task 2 of 4"));
    }
    const ScriptedRank beyond({1, 7}, others_marks(4, {{0, 2}, {}, {3}}));
    EXPECT_THROW((void)run_tasks(beyond, sizes, work), Error) << "a queue that hands out task 7 of 4";
}

TEST(Ensemble, AFailedTaskStopsTheQueueAndIsThrownAfterTheExchange)
{
    const std::vector<int> sizes(6, 1);
    // This rank's task 4 throws: it takes no more (5 is left), still meets the others in the
    // exchange, then rethrows its own exception (no other rank failed earlier).
    {
        const ScriptedRank rank({1, 4, 5}, others_marks(6, {{0, 2}, {}, {3}}));
        std::vector<int> ran;
        try {
            (void)run_tasks(rank, sizes, [&](int task, std::span<double>) {
                ran.push_back(task);
                if (task == 4) throw std::out_of_range("task 4 went wrong");
            });
            ADD_FAILURE() << "no exception";
        } catch (const std::out_of_range& e) {
            EXPECT_STREQ(e.what(), "task 4 went wrong");
        }
        EXPECT_EQ(ran, (std::vector<int>{1, 4}));
        EXPECT_TRUE(rank.stopped);
        EXPECT_EQ(rank.shares, 1) << "the exchange happens, so the other ranks do not wait";
        EXPECT_EQ(rank.roots, (std::vector<int>{1}));
        EXPECT_EQ(rank.shared_ranks, (std::vector<int>{0, 1, 0, 2, 1, -1}));
    }
    // Rank 0's task 2 failed and this rank's task 4 too: the lowest failed task is thrown, on
    // this rank as an Error with rank 0's message.
    {
        const ScriptedRank rank({1, 4}, others_marks(6, {{0, 2}, {}, {3}}, {2}));
        try {
            (void)run_tasks(rank, sizes, [&](int task, std::span<double>) {
                if (task == 4) throw std::out_of_range("task 4 went wrong");
            });
            ADD_FAILURE() << "no exception";
        } catch (const Error& e) {
            EXPECT_THAT(e.what(), HasSubstr("the message of rank 0 (task 2, on rank 0)"));
        }
        EXPECT_EQ(rank.roots, (std::vector<int>{0}));
    }
}

}  // namespace
}  // namespace sinew
