#include "planner/mppi/worker_pool.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cosmik::mppi {
namespace {

TEST(WorkerPool, RunsEveryIndexExactlyOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 3, 4, 8}) {
    WorkerPool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    for (int n : {0, 1, 2, 7, 63, 1000}) {
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(n));
      std::atomic<bool> slot_in_range{true};
      pool.run(n, [&](int i, int slot) {
        runs[static_cast<std::size_t>(i)].fetch_add(1);
        if (slot < 0 || slot >= threads) slot_in_range = false;
      });
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(runs[static_cast<std::size_t>(i)].load(), 1)
            << "threads " << threads << ", n " << n << ", index " << i;
      EXPECT_TRUE(slot_in_range) << "threads " << threads;
    }
  }
}

TEST(WorkerPool, EachSlotIsOneThreadAndSlotZeroIsTheCaller) {
  WorkerPool pool(3);
  std::mutex m;
  std::vector<std::set<std::thread::id>> ids(3);
  pool.run(3000, [&](int, int slot) {
    std::lock_guard lock(m);
    ids[static_cast<std::size_t>(slot)].insert(std::this_thread::get_id());
  });
  for (const auto& s : ids) EXPECT_LE(s.size(), 1u) << "a slot's scratch space is used by one thread only";
  if (!ids[0].empty()) {
    EXPECT_EQ(*ids[0].begin(), std::this_thread::get_id());
  }
}

TEST(WorkerPool, TheCallerTakesWorkItself) {
  // Two tasks that each wait for the other to start: they finish only if both of the pool's two
  // threads, the caller and its one worker, run one at the same time.
  WorkerPool pool(2);
  std::mutex m;
  std::condition_variable cv;
  int started = 0;
  bool both_ran = true;
  std::vector<int> slots;
  pool.run(2, [&](int, int slot) {
    std::unique_lock lock(m);
    slots.push_back(slot);
    ++started;
    cv.notify_all();
    if (!cv.wait_for(lock, std::chrono::seconds(10), [&] { return started == 2; })) both_ran = false;
  });
  EXPECT_TRUE(both_ran);
  ASSERT_EQ(slots.size(), 2u);
  EXPECT_NE(slots[0], slots[1]);
  EXPECT_TRUE(slots[0] == 0 || slots[1] == 0) << "slot 0 is the calling thread";
}

TEST(WorkerPool, SingleThreadRunsInOrderOnTheCaller) {
  WorkerPool pool(1);
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> order;
  pool.run(5, [&](int i, int slot) {
    EXPECT_EQ(slot, 0);
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(WorkerPool, RepeatedStepsEachRunTheirOwnTaskCompletely) {
  WorkerPool pool(4);
  std::vector<std::atomic<long>> sum(64);
  for (int step = 0; step < 2000; ++step) {
    const int n = 1 + step % 64;
    std::atomic<int> count{0};
    pool.run(n, [&, step](int i, int) {
      sum[static_cast<std::size_t>(i)].fetch_add(step + 1);
      count.fetch_add(1);
    });
    // run() returns only once every index of this step is done.
    ASSERT_EQ(count.load(), n) << "step " << step;
  }
  for (int i = 0; i < 64; ++i) {
    long want = 0;
    for (int step = 0; step < 2000; ++step)
      if (i < 1 + step % 64) want += step + 1;
    EXPECT_EQ(sum[static_cast<std::size_t>(i)].load(), want) << "index " << i;
  }
}

}  // namespace
}  // namespace cosmik::mppi
