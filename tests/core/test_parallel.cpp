// SPDX-License-Identifier: BSD-3-Clause
#include <atomic>
#include <stdexcept>
#include <vector>

#include "support/test_support.h"
#include "wsm/core/parallel.h"

namespace wsm::core {
namespace {

TEST(ParallelChunks, EveryChunkRunsOnceAtAnyThreadCount) {
  for (int threads : {1, 2, 8, 0}) {
    std::vector<std::atomic<int>> runs(1000);
    parallel_chunks(runs.size(), threads, [&](std::size_t c) { ++runs[c]; });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << threads << " threads";
  }
  parallel_chunks(0, 2, [](std::size_t) { FAIL() << "no chunk to run"; });
}

TEST(ParallelChunks, NestedCallsRunAndExceptionsReachTheCaller) {
  std::atomic<int> inner{0};
  parallel_chunks(4, 2, [&](std::size_t) { parallel_chunks(10, 2, [&](std::size_t) { ++inner; }); });
  EXPECT_EQ(inner.load(), 40);
  EXPECT_THROW_WITH(parallel_chunks(100, 2,
                                    [](std::size_t c) {
                                      if (c == 57) throw std::runtime_error("chunk 57 failed");
                                    }),
                    std::runtime_error, "chunk 57 failed");
  // The pool still works after a failed job.
  std::atomic<int> after{0};
  parallel_chunks(50, 2, [&](std::size_t) { ++after; });
  EXPECT_EQ(after.load(), 50);
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_GE(resolve_threads(0), 1);
}

}  // namespace
}  // namespace wsm::core
