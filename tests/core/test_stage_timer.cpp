// SPDX-License-Identifier: BSD-3-Clause
#include <thread>

#include "support/test_support.h"
#include "wsm/core/stage_timer.h"

namespace wsm::core {
namespace {

TEST(StageTimer, RecordsInFirstSeenOrderAndAddsRepeats) {
  StageTimer t;
  t.record("planes", 0.010);
  t.record("keypoints", 0.030);
  t.record("planes", 0.005);
  const auto r = t.records();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "planes");
  EXPECT_DOUBLE_EQ(r[0].seconds, 0.015);
  EXPECT_EQ(r[0].calls, 2);
  EXPECT_DOUBLE_EQ(t.total_seconds(), 0.045);
}

TEST(StageTimer, TableShowsMillisecondsAndShares) {
  StageTimer t;
  t.record("keypoints", 0.075);
  t.record("octree", 0.025);
  const std::string table = t.table();
  // 75 ms of 100 ms is 75.0 %; 25 ms is 25.0 %.
  EXPECT_NE(table.find("keypoints      75.00   75.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("octree         25.00   25.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("total         100.00  100.0%"), std::string::npos) << table;
}

TEST(StageTimer, ScopeMeasuresOnce) {
  StageTimer t;
  {
    auto s = t.scope("work");
    s.stop();
    s.stop();
  }
  ASSERT_EQ(t.records().size(), 1u);
  EXPECT_EQ(t.records()[0].calls, 1);
  EXPECT_GE(t.records()[0].seconds, 0.0);
}

TEST(StageTimer, ConcurrentRecordsAllCount) {
  StageTimer t;
  auto work = [&] {
    for (int i = 0; i < 1000; ++i) t.record("s", 0.001);
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  EXPECT_EQ(t.records()[0].calls, 2000);
  EXPECT_NEAR(t.total_seconds(), 2.0, 1e-9);
}

TEST(StageTimer, RejectsNegativeAndNaN) {
  StageTimer t;
  EXPECT_THROW_WITH(t.record("x", -1), std::invalid_argument, "stage 'x'");
  EXPECT_THROW(t.record("x", std::nan("")), std::invalid_argument);
  EXPECT_EQ(t.table().find("x "), std::string::npos);
}

}  // namespace
}  // namespace wsm::core
