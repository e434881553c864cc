// ParallelFor (parallel.h): every item once, whatever the thread count, and
// an item's exception reaches the caller.
#include "graspdb/primitives/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace graspdb::primitives {
namespace {

TEST(ParallelForTest, EveryItemRunsOnceWhateverTheThreadCount) {
  for (const int threads : {0, 1, 2, 7}) {
    for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(3), std::size_t(1000)}) {
      std::vector<std::atomic<int>> runs(n);
      ParallelFor(threads, n, [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << "item " << i << ", " << threads << " threads";
    }
  }
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_EQ(ResolveThreads(3), 3);
}

TEST(ParallelForTest, AnItemsExceptionReachesTheCaller) {
  for (const int threads : {1, 3}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(ParallelFor(threads, 100,
                             [&](std::size_t i) {
                               ++ran;
                               if (i == 10) throw std::runtime_error("item 10");
                               // Slow items: the others in flight when item 10 throws are few.
                               std::this_thread::sleep_for(std::chrono::microseconds(200));
                             }),
                 std::runtime_error);
    EXPECT_LT(ran.load(), 20) << threads << " threads: the items after the failure should be skipped";
  }
}

}  // namespace
}  // namespace graspdb::primitives
