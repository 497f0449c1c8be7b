// ParallelFor: every index once, worker ids within range, progress serialised up to the total,
// the first exception stops the loop and is rethrown, and the thread count clamped.

#include "nsprc/prc/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace nsprc {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceAndReportsProgressUpToTheTotal) {
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    constexpr int kCount = 500;
    std::vector<std::atomic<int>> runs(kCount);
    std::atomic<bool> worker_in_range{true};
    std::vector<int> done;  // the callback is serialised: no lock needed
    const int used = ParallelFor(
        kCount, threads,
        [&](int worker, int index) {
          if (worker < 0 || worker >= threads) worker_in_range = false;
          ++runs[index];
        },
        [&](int d, int total) {
          EXPECT_EQ(total, kCount);
          done.push_back(d);
        });
    EXPECT_EQ(used, threads);
    EXPECT_TRUE(worker_in_range);
    for (int i = 0; i < kCount; ++i) EXPECT_EQ(runs[i], 1) << "index " << i;
    ASSERT_EQ(done.size(), static_cast<size_t>(kCount));
    for (int i = 0; i < kCount; ++i) EXPECT_EQ(done[i], i + 1);
  }
}

// On one worker the indices run in order, so the stop is exact: nothing after the throw runs.
TEST(ParallelFor, ExceptionFromTheBodyStopsTheLoopAndIsRethrown) {
  std::vector<int> ran;
  try {
    ParallelFor(100, 1, [&](int, int index) {
      ran.push_back(index);
      if (index == 10) throw std::logic_error("bug at 10");
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "bug at 10");
  }
  EXPECT_EQ(ran.size(), 11u);
  // Several workers: the same exception comes out once every worker is done.
  std::atomic<int> count{0};
  EXPECT_THROW(ParallelFor(1000, 2,
                           [&](int, int index) {
                             ++count;
                             if (index == 10) throw std::out_of_range("bug");
                           }),
               std::out_of_range);
  EXPECT_GE(count, 11);
}

// A caller cancels by throwing from the progress callback.
TEST(ParallelFor, ExceptionFromTheProgressCallbackCancels) {
  int ran = 0;
  struct Cancelled {};
  EXPECT_THROW(ParallelFor(
                   100, 1, [&](int, int) { ++ran; },
                   [](int done, int) {
                     if (done == 5) throw Cancelled{};
                   }),
               Cancelled);
  EXPECT_EQ(ran, 5);
  EXPECT_THROW(ParallelFor(
                   100, 2, [](int, int) {},
                   [](int done, int) {
                     if (done == 5) throw Cancelled{};
                   }),
               Cancelled);
}

TEST(ParallelFor, ThreadsAreClampedToTheCount) {
  EXPECT_EQ(ParallelThreads(3, 8), 3);
  EXPECT_EQ(ParallelThreads(100, 2), 2);
  EXPECT_GE(ParallelThreads(100, 0), 1);  // every hardware thread, at least one
  EXPECT_LE(ParallelThreads(2, 0), 2);
  EXPECT_EQ(ParallelThreads(0, 4), 0);
  std::atomic<int> ran{0};
  EXPECT_EQ(ParallelFor(3, 8, [&](int, int) { ++ran; }), 3);
  EXPECT_EQ(ran, 3);
  EXPECT_EQ(ParallelFor(0, 2, [&](int, int) { ++ran; }), 0);
  EXPECT_EQ(ran, 3);
}

}  // namespace
}  // namespace nsprc
