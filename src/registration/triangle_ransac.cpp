// SPDX-License-Identifier: BSD-3-Clause
#include "triangle_ransac.h"

#include <algorithm>
#include <cmath>

#include "wsm/core/pose_fit.h"
#include "wsm/core/split_mix.h"

namespace wsm::registration {

namespace {

using features::MatchPoint;

bool sides_agree(const MatchPoint& a, const MatchPoint& b, const features::VerifyParams& p) {
  const double lt = (a.scene - b.scene).norm(), ls = (a.model - b.model).norm();
  const double range = std::max(a.range, b.range);
  const double tol = p.length_tolerance_m + p.length_tolerance_rel * ls + 2 * p.noise_per_m2 * range * range;
  return std::abs(lt - ls) <= tol;
}

double min_height(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double area2 = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return longest > 0 ? area2 / longest : 0;
}

std::optional<core::Pose> fit(const std::vector<MatchPoint>& pairs, const std::vector<std::uint32_t>& idx) {
  std::vector<Eigen::Vector3d> src, dst;
  src.reserve(idx.size());
  dst.reserve(idx.size());
  for (const std::uint32_t i : idx) {
    src.push_back(pairs[i].model);
    dst.push_back(pairs[i].scene);
  }
  return core::horn_pose(src, dst);
}

double rmse(const std::vector<MatchPoint>& pairs, const std::vector<std::uint32_t>& idx, const core::Pose& T) {
  double s = 0;
  for (const std::uint32_t i : idx) s += (T * pairs[i].model - pairs[i].scene).squaredNorm();
  return idx.empty() ? 0 : std::sqrt(s / static_cast<double>(idx.size()));
}

}  // namespace

features::VerifyParams verify_params(const FeatureRegistrationParams& params) {
  features::VerifyParams v;
  v.length_tolerance_m = params.length_tolerance_m;
  v.length_tolerance_rel = params.length_tolerance_rel;
  v.noise_per_m2 = params.noise_per_m2;
  v.min_triangle_height_m = params.min_triangle_height_m;
  v.inlier_distance_m = params.inlier_distance_m;
  v.min_matches = static_cast<int>(params.min_inliers);
  return v;
}

RansacResult triangle_ransac(const std::vector<MatchPoint>& pairs, const FeatureRegistrationParams& params) {
  RansacResult best;
  const std::size_t n = pairs.size();
  if (n < 3) return best;
  const features::VerifyParams vp = verify_params(params);
  core::SplitMix rng{params.seed};
  const auto draw = [&] { return static_cast<std::uint32_t>(rng.uniform() * static_cast<double>(n)); };
  int needed = params.max_iterations;
  for (int it = 0; it < needed && it < params.max_iterations; ++it) {
    best.iterations = it + 1;
    const std::uint32_t i = draw(), j = draw(), k = draw();
    if (i == j || j == k || i == k) continue;
    const MatchPoint &a = pairs[i], &b = pairs[j], &c = pairs[k];
    // The triangle constraint screens the sample before any pose is computed.
    if (!sides_agree(a, b, vp) || !sides_agree(b, c, vp) || !sides_agree(a, c, vp)) continue;
    if (min_height(a.scene, b.scene, c.scene) < params.min_triangle_height_m) continue;
    const std::optional<core::Pose> T = fit(pairs, {i, j, k});
    if (!T) continue;
    std::vector<std::uint32_t> in = features::inliers_of(pairs, *T, vp);
    if (in.size() <= best.inliers.size()) continue;
    best.found = true;
    best.T_target_source = *T;
    best.inliers = std::move(in);
    // Adaptive stop (Fischler & Bolles): draws for `confidence` of one all-inlier sample.
    const double w = static_cast<double>(best.inliers.size()) / static_cast<double>(n);
    const double p_good = w * w * w;
    if (p_good >= 1.0) {
      needed = it + 1;
    } else if (p_good > 0) {
      const double k_needed = std::log(1 - params.confidence) / std::log(1 - p_good);
      needed = static_cast<int>(std::min<double>(params.max_iterations, std::ceil(k_needed)));
    }
  }
  if (!best.found) return best;
  // Least squares on the inliers, re-collected until they no longer change (at most 5 rounds).
  for (int round = 0; round < 5; ++round) {
    const std::optional<core::Pose> T = fit(pairs, best.inliers);
    if (!T) break;
    std::vector<std::uint32_t> in = features::inliers_of(pairs, *T, vp);
    if (in.size() < 3) break;
    const bool same = in == best.inliers;
    best.T_target_source = *T;
    best.inliers = std::move(in);
    if (same) break;
  }
  best.rmse_m = rmse(pairs, best.inliers, best.T_target_source);
  return best;
}

}  // namespace wsm::registration
