// SPDX-License-Identifier: BSD-3-Clause
// Euclidean clustering against a brute-force single-linkage oracle and analytic layouts.
#include <algorithm>
#include <limits>
#include <numeric>

#include "support/test_support.h"
#include "wsm/segment/euclidean_clusters.h"
#include "wsm/sim/random.h"

namespace wsm::segment {
namespace {

std::vector<std::uint32_t> all_of(const core::Cloud& c) {
  std::vector<std::uint32_t> idx(c.size());
  std::iota(idx.begin(), idx.end(), 0u);
  return idx;
}

// Single linkage by definition: connected components of the graph "closer than tol", O(n²).
std::vector<std::vector<std::uint32_t>> brute_force(const core::Cloud& c, double tol) {
  const std::size_t n = c.size();
  std::vector<int> comp(n, -1);
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (comp[s] >= 0 || !c.positions[s].allFinite()) continue;
    std::vector<std::size_t> stack{s};
    comp[s] = next;
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      for (std::size_t b = 0; b < n; ++b) {
        if (comp[b] < 0 && c.positions[b].allFinite() && (c.positions[a] - c.positions[b]).norm() < tol) {
          comp[b] = next;
          stack.push_back(b);
        }
      }
    }
    ++next;
  }
  std::vector<std::vector<std::uint32_t>> out(static_cast<std::size_t>(next));
  for (std::uint32_t i = 0; i < n; ++i) {
    if (comp[i] >= 0) out[static_cast<std::size_t>(comp[i])].push_back(i);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

TEST(EuclideanClusters, MatchTheBruteForcePartitionOfRandomBlobs) {
  sim::Random rng(3);
  core::Cloud c = core::Cloud::unorganized(0);
  for (int blob = 0; blob < 6; ++blob) {
    const Eigen::Vector3d centre(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.5, 1.0));
    for (int k = 0; k < 250; ++k) {
      c.positions.emplace_back((centre + Eigen::Vector3d(rng.normal(0, 0.02), rng.normal(0, 0.02), rng.normal(0, 0.02)))
                                   .cast<float>());
    }
  }
  c.positions.push_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  c.width = c.size();
  for (double tol : {0.005, 0.01, 0.02}) {
    const auto got = euclidean_clusters(c, all_of(c), {.tolerance_m = tol, .min_points = 1});
    EXPECT_EQ(got, brute_force(c, tol)) << "tolerance " << tol;
  }
}

TEST(EuclideanClusters, ChainsJustInsideAndJustOutsideTheTolerance) {
  core::Cloud c = core::Cloud::unorganized(0);
  for (int i = 0; i < 50; ++i) c.positions.emplace_back(0.0199f * static_cast<float>(i), 0.f, 1.f);  // linked
  for (int i = 0; i < 50; ++i) c.positions.emplace_back(0.0201f * static_cast<float>(i), 1.f, 1.f);  // apart
  c.width = c.size();
  const auto got = euclidean_clusters(c, all_of(c), {.tolerance_m = 0.02, .min_points = 1});
  ASSERT_EQ(got.size(), 51u);
  EXPECT_EQ(got[0].size(), 50u);
  EXPECT_LT(c.positions[got[0][0]].y(), 0.5f);
  // min/max points filter.
  EXPECT_EQ(euclidean_clusters(c, all_of(c), {.tolerance_m = 0.02, .min_points = 2}).size(), 1u);
  EXPECT_TRUE(euclidean_clusters(c, all_of(c), {.tolerance_m = 0.02, .min_points = 1, .max_points = 10}).size() == 50u);
}

TEST(EuclideanClusters, BadInputs) {
  core::Cloud c = core::Cloud::unorganized(3);
  EXPECT_TRUE(euclidean_clusters(c, {}).empty());
  EXPECT_THROW(static_cast<void>(euclidean_clusters(c, all_of(c), {.tolerance_m = 0})), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(euclidean_clusters(c, all_of(c), {.min_points = 5, .max_points = 4})),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(euclidean_clusters(c, std::vector<std::uint32_t>{7})), std::invalid_argument);
  c.positions = {{0, 0, 0}, {1e5f, 0, 0}, {std::numeric_limits<float>::infinity(), 0, 0}};
  EXPECT_THROW_WITH(static_cast<void>(euclidean_clusters(c, all_of(c), {.tolerance_m = 0.01, .min_points = 1})),
                    std::invalid_argument, "2^20 cells");
}

}  // namespace
}  // namespace wsm::segment
