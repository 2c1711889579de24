// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The median of a set of values, private to grasp (robust bands and insets of the fits).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace wsm::grasp::detail {

/// The upper median of `v` (its element at size/2 in sorted order); `v` must not be empty.
/// O(n): std::nth_element on the copy.
[[nodiscard]] inline double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace wsm::grasp::detail
