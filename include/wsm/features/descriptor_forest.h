// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A randomized kd-forest over byte SIFT descriptors (Silpa-Anan & Hartley 2008, the structure of
// FLANN's KDTreeIndex), written for this job: descriptors stay bytes, leaves hold a few
// descriptors scored by a vectorized integer kernel, and each query's priority queue and visited
// marks are reused scratch. FLANN spends most of a query allocating and popping its heap (about
// 16 µs per SIFT query here at 32 checks); this does the same search in a fraction of that.

#include <cstdint>
#include <span>
#include <vector>

#include "wsm/features/export.h"

namespace wsm::core {
struct SplitMix;
}

namespace wsm::features {

class WSM_FEATURES_EXPORT DescriptorForest {
 public:
  static constexpr int kDim = 128;

  /// Indexes `count` descriptors of kDim bytes each (copied). `seed` fixes the random split
  /// choices: the same forest, and the same answers, on every run.
  DescriptorForest(std::span<const std::uint8_t> descriptors, std::size_t count, int trees, std::uint64_t seed);

  struct Neighbour {
    std::uint32_t index = 0;
    std::uint32_t distance2 = 0;
  };

  /// The `k` nearest indexed descriptors of `query` (fewer when the forest is smaller), nearest
  /// first, examining at most `checks` descriptors (approximate search: more checks, more exact).
  /// Thread-safe: many queries may run at once.
  void knn(const std::uint8_t* query, int k, int checks, std::vector<Neighbour>& out) const;

  [[nodiscard]] std::size_t size() const { return count_; }

 private:
  struct Node {
    std::int32_t child[2] = {-1, -1};  ///< inner: child node ids; leaf: child[0] = -1
    std::uint32_t begin = 0, end = 0;  ///< leaf: range in order_
    std::uint16_t dim = 0;
    float split = 0;
  };
  std::int32_t build(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end, core::SplitMix& rng);

  std::vector<std::uint8_t> data_;
  std::size_t count_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> roots_;
  std::vector<std::uint32_t> order_;  ///< leaf contents, tree after tree
  /// The descriptors again in `order_`'s order: a leaf's descriptors are contiguous, so scoring
  /// a leaf streams memory instead of jumping around the database.
  std::vector<std::uint8_t> leaf_data_;
};

}  // namespace wsm::features
