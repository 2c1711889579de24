// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/features/descriptor_forest.h"

#include <algorithm>
#include <array>
#include <functional>

#include "wsm/core/split_mix.h"


namespace wsm::features {

namespace {

constexpr std::size_t kLeafSize = 8;
constexpr int kTopDims = 5;            // split on one of the 5 most varying dimensions (FLANN's choice)
constexpr std::size_t kVarianceSample = 128;

// Squared distance of two byte descriptors: a loop GCC turns into widening multiply-adds.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
std::uint32_t distance2(const std::uint8_t* a, const std::uint8_t* b) {
  std::int32_t sum = 0;
  for (int i = 0; i < DescriptorForest::kDim; ++i) {
    const std::int32_t d = static_cast<std::int32_t>(a[i]) - static_cast<std::int32_t>(b[i]);
    sum += d * d;
  }
  return static_cast<std::uint32_t>(sum);
}

struct Branch {
  float bound;
  std::int32_t node;
  bool operator>(const Branch& o) const { return bound > o.bound || (bound == o.bound && node > o.node); }
};

struct QueryScratch {
  std::vector<Branch> heap;
  std::vector<std::uint32_t> stamp;  ///< per descriptor: the query that last scored it
  std::uint32_t query = 0;
};

}  // namespace

DescriptorForest::DescriptorForest(std::span<const std::uint8_t> descriptors, std::size_t count, int trees,
                                   std::uint64_t seed)
    : data_(descriptors.begin(), descriptors.begin() + static_cast<std::ptrdiff_t>(count * kDim)), count_(count) {
  if (count == 0) return;
  core::SplitMix rng{seed};
  for (int t = 0; t < std::max(1, trees); ++t) {
    std::vector<std::uint32_t> ids(count);
    for (std::uint32_t i = 0; i < count; ++i) ids[i] = i;
    roots_.push_back(build(ids, 0, count, rng));
  }
  leaf_data_.resize(order_.size() * kDim);
  for (std::size_t j = 0; j < order_.size(); ++j) {
    std::copy_n(&data_[static_cast<std::size_t>(order_[j]) * kDim], kDim, &leaf_data_[j * kDim]);
  }
}

std::int32_t DescriptorForest::build(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end,
                                     core::SplitMix& rng) {
  const auto id = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    nodes_[static_cast<std::size_t>(id)].begin = static_cast<std::uint32_t>(order_.size());
    order_.insert(order_.end(), ids.begin() + static_cast<std::ptrdiff_t>(begin), ids.begin() + static_cast<std::ptrdiff_t>(end));
    nodes_[static_cast<std::size_t>(id)].end = static_cast<std::uint32_t>(order_.size());
    return id;
  }
  // Mean and variance per dimension over an even sample of the node's descriptors.
  std::array<double, kDim> mean{}, var{};
  const std::size_t n = end - begin, step = std::max<std::size_t>(1, n / kVarianceSample);
  std::size_t used = 0;
  for (std::size_t i = begin; i < end; i += step, ++used) {
    const std::uint8_t* d = &data_[static_cast<std::size_t>(ids[i]) * kDim];
    for (int c = 0; c < kDim; ++c) mean[static_cast<std::size_t>(c)] += d[c];
  }
  for (double& m : mean) m /= static_cast<double>(used);
  for (std::size_t i = begin; i < end; i += step) {
    const std::uint8_t* d = &data_[static_cast<std::size_t>(ids[i]) * kDim];
    for (int c = 0; c < kDim; ++c) {
      const double e = d[c] - mean[static_cast<std::size_t>(c)];
      var[static_cast<std::size_t>(c)] += e * e;
    }
  }
  std::array<int, kDim> dims{};
  for (int c = 0; c < kDim; ++c) dims[static_cast<std::size_t>(c)] = c;
  std::partial_sort(dims.begin(), dims.begin() + kTopDims, dims.end(), [&](int a, int b) {
    return var[static_cast<std::size_t>(a)] > var[static_cast<std::size_t>(b)] ||
           (var[static_cast<std::size_t>(a)] == var[static_cast<std::size_t>(b)] && a < b);
  });
  const int dim = dims[rng.next() % kTopDims];
  double split = mean[static_cast<std::size_t>(dim)];
  auto mid_it = std::partition(ids.begin() + static_cast<std::ptrdiff_t>(begin), ids.begin() + static_cast<std::ptrdiff_t>(end),
                               [&](std::uint32_t i) { return data_[static_cast<std::size_t>(i) * kDim + static_cast<std::size_t>(dim)] < split; });
  std::size_t mid = static_cast<std::size_t>(mid_it - ids.begin());
  if (mid < begin + n / 8 || mid > end - n / 8) {
    // A lopsided (or empty) side: split at the median instead, so the depth stays logarithmic
    // whatever the data (equal values, crafted descriptors).
    mid = begin + n / 2;
    std::nth_element(ids.begin() + static_cast<std::ptrdiff_t>(begin), ids.begin() + static_cast<std::ptrdiff_t>(mid),
                     ids.begin() + static_cast<std::ptrdiff_t>(end), [&](std::uint32_t a, std::uint32_t b) {
                       const std::uint8_t va = data_[static_cast<std::size_t>(a) * kDim + static_cast<std::size_t>(dim)];
                       const std::uint8_t vb = data_[static_cast<std::size_t>(b) * kDim + static_cast<std::size_t>(dim)];
                       return va < vb || (va == vb && a < b);
                     });
    split = data_[static_cast<std::size_t>(ids[mid]) * kDim + static_cast<std::size_t>(dim)];
  }
  const std::int32_t left = build(ids, begin, mid, rng);
  const std::int32_t right = build(ids, mid, end, rng);
  Node& node = nodes_[static_cast<std::size_t>(id)];
  node.child[0] = left;
  node.child[1] = right;
  node.dim = static_cast<std::uint16_t>(dim);
  node.split = static_cast<float>(split);
  return id;
}

void DescriptorForest::knn(const std::uint8_t* q, int k, int checks, std::vector<Neighbour>& out) const {
  out.clear();
  if (count_ == 0 || k < 1) return;
  static thread_local QueryScratch s;
  if (s.stamp.size() < count_) s.stamp.assign(count_, 0);
  if (++s.query == 0) {  // the stamp counter wrapped: reset the marks
    std::fill(s.stamp.begin(), s.stamp.end(), 0);
    s.query = 1;
  }
  s.heap.clear();
  const std::size_t kk = static_cast<std::size_t>(k);
  auto consider = [&](std::uint32_t j) {
    const std::uint32_t i = order_[j];
    if (s.stamp[i] == s.query) return;
    s.stamp[i] = s.query;
    const std::uint32_t d = distance2(q, &leaf_data_[static_cast<std::size_t>(j) * kDim]);
    if (out.size() == kk && d >= out.back().distance2) return;
    Neighbour nb{i, d};
    auto pos = std::upper_bound(out.begin(), out.end(), nb, [](const Neighbour& a, const Neighbour& b) {
      return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
    });
    out.insert(pos, nb);
    if (out.size() > kk) out.pop_back();
  };
  int checked = 0;
  // Descend from a node to its leaf, queueing the far side of every split with its bound
  // (the squared distances to the splits crossed, accumulated as FLANN does).
  auto descend = [&](std::int32_t node, float bound) {
    while (nodes_[static_cast<std::size_t>(node)].child[0] >= 0) {
      const Node& nd = nodes_[static_cast<std::size_t>(node)];
      const float diff = static_cast<float>(q[nd.dim]) - nd.split;
      const int near = diff < 0 ? 0 : 1;
      s.heap.push_back({bound + diff * diff, nd.child[1 - near]});
      std::push_heap(s.heap.begin(), s.heap.end(), std::greater<>());
      node = nd.child[near];
    }
    const Node& leaf = nodes_[static_cast<std::size_t>(node)];
    for (std::uint32_t j = leaf.begin; j < leaf.end; ++j) consider(j);
    checked += static_cast<int>(leaf.end - leaf.begin);
  };
  for (const std::int32_t r : roots_) descend(r, 0);
  while (!s.heap.empty() && checked < checks) {
    std::pop_heap(s.heap.begin(), s.heap.end(), std::greater<>());
    const Branch b = s.heap.back();
    s.heap.pop_back();
    if (out.size() == kk && b.bound >= static_cast<float>(out.back().distance2)) break;  // nothing nearer remains
    descend(b.node, b.bound);
  }
}

}  // namespace wsm::features
