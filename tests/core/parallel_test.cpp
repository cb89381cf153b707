#include "soilbin/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace soilbin {
namespace {

TEST(ParallelForTest, EveryIndexOnceWhateverTheNumberOfJobs) {
  for (int jobs : {0, 1, 2, 3, 16}) {
    std::vector<int> hits(37, 0);
    std::mutex m;
    std::set<std::thread::id> threads;
    ParallelFor(hits.size(), jobs, [&](std::size_t i) {
      ++hits[i];
      std::lock_guard<std::mutex> lock(m);
      threads.insert(std::this_thread::get_id());
    });
    for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i], 1) << i << " jobs " << jobs;
    EXPECT_LE(threads.size(), static_cast<std::size_t>(std::max(jobs, 1)));
    if (jobs <= 1) {
      EXPECT_EQ(*threads.begin(), std::this_thread::get_id());  // The caller's own thread.
    }
  }
}

TEST(ParallelForTest, OneJobRunsInOrderAndNothingRunsForNoItems) {
  std::vector<std::size_t> order;
  ParallelFor(5, 1, [&](std::size_t i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  std::atomic<int> calls{0};
  ParallelFor(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls.load(), 0);
}

}  // namespace
}  // namespace soilbin
