// SPDX-License-Identifier: BSD-3-Clause
#include "volume_split.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace wsm::grasp::detail {

VolumeSplit min_volume_split(const std::vector<Eigen::Vector3d>& points,
                             const std::vector<std::uint32_t>& group, const Eigen::Matrix3d& axes,
                             std::size_t min_points, double min_extent_m) {
  VolumeSplit out;
  const std::size_t n = group.size();
  if (n < 2 * std::max<std::size_t>(min_points, 1)) return out;
  std::vector<Eigen::Vector3d> q(n);
  for (std::size_t k = 0; k < n; ++k) q[k] = axes.transpose() * points[group[k]];
  const auto volume = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (hi - lo).cwiseMax(min_extent_m).prod();
  };
  Eigen::Vector3d lo = q[0], hi = q[0];
  for (const auto& p : q) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double whole = volume(lo, hi);
  double best = std::numeric_limits<double>::infinity();
  int best_axis = -1;
  double best_cut = 0;
  std::vector<std::size_t> order(n);
  std::vector<Eigen::Vector3d> suffix_lo(n), suffix_hi(n);
  for (int a = 0; a < 3; ++a) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
      return q[i][a] < q[j][a] || (q[i][a] == q[j][a] && i < j);
    });
    suffix_lo[n - 1] = suffix_hi[n - 1] = q[order[n - 1]];
    for (std::size_t k = n - 1; k-- > 0;) {
      suffix_lo[k] = suffix_lo[k + 1].cwiseMin(q[order[k]]);
      suffix_hi[k] = suffix_hi[k + 1].cwiseMax(q[order[k]]);
    }
    Eigen::Vector3d prefix_lo = q[order[0]], prefix_hi = q[order[0]];
    // The cut between the k-th and (k+1)-th points: [0, k] low, [k + 1, n) high.
    for (std::size_t k = 0; k + 1 < n; ++k) {
      prefix_lo = prefix_lo.cwiseMin(q[order[k]]);
      prefix_hi = prefix_hi.cwiseMax(q[order[k]]);
      const std::size_t low_count = k + 1;
      if (low_count < min_points || n - low_count < min_points) continue;
      const double a0 = q[order[k]][a], a1 = q[order[k + 1]][a];
      if (!(a1 > a0)) continue;  // equal coordinates stay on one side
      const double v = volume(prefix_lo, prefix_hi) + volume(suffix_lo[k + 1], suffix_hi[k + 1]);
      if (v < best) {
        best = v;
        best_axis = a;
        best_cut = 0.5 * (a0 + a1);
      }
    }
  }
  if (best_axis < 0) return out;
  for (std::size_t k = 0; k < n; ++k)
    (q[k][best_axis] < best_cut ? out.low : out.high).push_back(group[k]);
  out.volume_ratio = best / whole;
  out.valid = true;
  return out;
}

}  // namespace wsm::grasp::detail
