// The machine-wide budget of the engine's parallel loops (engine/common/thread_budget.hpp): a
// loop's extra threads come from the pool's tokens, never more, and go back when it ends.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "engine/common/parallel_for.hpp"
#include "engine/common/thread_budget.hpp"

namespace scole {
namespace {

// A pipe holding `tokens` tokens, the process's budget for the test's duration.
struct Pool {
  int fds[2];
  explicit Pool(int tokens) {
    if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe");
    for (int i = 0; i < tokens; ++i) EXPECT_EQ(::write(fds[1], "+", 1), 1);
    thread_budget::use_pipe(fds[0], fds[1]);
  }
  ~Pool() {
    thread_budget::use_pipe(-1, -1);
    ::close(fds[0]);
    ::close(fds[1]);
  }
  int free_tokens() const {
    int n = 0;
    ::ioctl(fds[0], FIONREAD, &n);
    return n;
  }
};

// Runs a loop of `n` items that each wait until `in_flight` items run at once or 50 ms pass,
// and returns the most items seen running at once and the threads that ran them.
struct Observed {
  int most_at_once = 0;
  std::set<std::thread::id> threads;
};
void observe(int n, int threads, std::atomic<int>& now, std::atomic<int>& most, std::mutex& m, std::set<std::thread::id>& ids) {
  parallel_for(n, threads, [&](int) {
    const int at_once = ++now;
    for (int seen = most.load(); at_once > seen && !most.compare_exchange_weak(seen, at_once);) {
    }
    {
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    }
    // Long enough for every started thread to take an item (the loop hands items out in order).
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    while (std::chrono::steady_clock::now() < until) std::this_thread::yield();
    --now;
  }, [](int) {});
}

TEST(ThreadBudget, WithoutAPoolALoopTakesWhatItAsks) {
  ASSERT_EQ(thread_budget::pipe_in_use(), -1);
  EXPECT_EQ(thread_budget::take(3), 3);
  thread_budget::give_back(3);  // nowhere to go: no effect
  std::atomic<int> now{0}, most{0};
  std::mutex m;
  std::set<std::thread::id> ids;
  observe(8, 4, now, most, m, ids);
  EXPECT_GT(ids.size(), 1u) << "four threads asked, no pool: the loop starts them";
}

TEST(ThreadBudget, AnEmptyPoolKeepsALoopOnItsCallingThread) {
  Pool pool(0);
  std::atomic<int> now{0}, most{0};
  std::mutex m;
  std::set<std::thread::id> ids;
  observe(8, 4, now, most, m, ids);
  EXPECT_EQ(most.load(), 1);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
  EXPECT_EQ(pool.free_tokens(), 0);
}

TEST(ThreadBudget, ConcurrentLoopsShareTheTokensAndGiveThemBack) {
  // Two jobs' loops at once, each asking for 4 threads, with one token between them: at most
  // their two calling threads and one extra run items at once (without the budget: 8).
  Pool pool(1);
  std::atomic<int> now{0}, most{0};
  std::mutex m;
  std::set<std::thread::id> ids_a, ids_b;
  std::thread a([&] { observe(12, 4, now, most, m, ids_a); });
  std::thread b([&] { observe(12, 4, now, most, m, ids_b); });
  a.join();
  b.join();
  EXPECT_LE(most.load(), 3);  // (one loop may take the token over when the other gives it back)
  EXPECT_EQ(pool.free_tokens(), 1) << "the token went back";
}

TEST(ThreadBudget, ALoopThatThrowsGivesItsTokensBack) {
  Pool pool(2);
  EXPECT_THROW(parallel_for(6, 3, [](int i) { if (i == 2) throw std::runtime_error("item"); }, [](int) {}), std::runtime_error);
  EXPECT_EQ(pool.free_tokens(), 2);
  EXPECT_EQ(thread_budget::take(5), 2) << "a loop gets the tokens that are free, not more";
  thread_budget::give_back(2);
}

TEST(ThreadBudget, ALoopTakesUpATokenFreedWhileItRuns) {
  // The loop starts with no token free (another job's loop holds the only one); when that one
  // comes back mid-run, the loop starts its second thread instead of running alone to its end.
  Pool pool(0);
  std::atomic<int> items_done{0};
  std::mutex m;
  std::set<std::thread::id> ids;
  std::thread other_job([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (items_done.load() < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    thread_budget::give_back(1);
  });
  parallel_for(60, 2, [&](int) {
    {
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(3);
    while (std::chrono::steady_clock::now() < until) std::this_thread::yield();
    ++items_done;
  }, [](int) {});
  other_job.join();
  EXPECT_EQ(ids.size(), 2u) << "the freed token was not taken up";
  EXPECT_EQ(pool.free_tokens(), 1) << "and it went back at the end";
}

}  // namespace
}  // namespace scole
