// SPDX-License-Identifier: BSD-3-Clause
#include "triangle_ransac.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

#include "wsm/core/pose_fit.h"
#include "wsm/core/split_mix.h"

namespace wsm::registration {

using features::MatchPoint;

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

namespace {

bool distinct(const core::Pose& a, const core::Pose& b) {
  const core::Pose d = a.inverse() * b;
  return d.translation().norm() > 0.03 || Eigen::AngleAxisd(d.linear()).angle() > 0.052;
}

// One RANSAC over the pairs `active`: the triangle-screened sample whose pose has most inliers
// among them, with the adaptive number of draws (Fischler & Bolles) for `confidence`.
RansacResult ransac_round(const std::vector<MatchPoint>& pairs, const std::vector<std::uint32_t>& active,
                          const FeatureRegistrationParams& params, const features::VerifyParams& vp, core::SplitMix& rng) {
  RansacResult best;
  const std::size_t n = active.size();
  if (n < 3) return best;
  std::vector<MatchPoint> pool;
  pool.reserve(n);
  for (const std::uint32_t i : active) pool.push_back(pairs[i]);
  const auto draw = [&] { return static_cast<std::uint32_t>(rng.uniform() * static_cast<double>(n)); };
  int needed = params.max_iterations;
  for (int it = 0; it < needed && it < params.max_iterations; ++it) {
    best.iterations = it + 1;
    const std::uint32_t i = draw(), j = draw(), k = draw();
    if (i == j || j == k || i == k) continue;
    const MatchPoint &a = pool[i], &b = pool[j], &c = pool[k];
    // The triangle constraint screens the sample before any pose is computed.
    if (!features::lengths_agree(a, b, vp) || !features::lengths_agree(b, c, vp) || !features::lengths_agree(a, c, vp)) continue;
    if (features::triangle_min_height(a.scene, b.scene, c.scene) < params.min_triangle_height_m) continue;
    const std::optional<core::Pose> T = features::fit_matches(pool, {i, j, k});
    if (!T) continue;
    std::vector<std::uint32_t> in = features::inliers_of(pool, *T, vp);
    if (in.size() <= best.inliers.size()) continue;
    best.found = true;
    best.T_target_source = *T;
    best.inliers = std::move(in);
    const double w = static_cast<double>(best.inliers.size()) / static_cast<double>(n);
    const double p_good = w * w * w;
    if (p_good >= 1.0) {
      needed = it + 1;
    } else if (p_good > 0) {
      needed = static_cast<int>(
          std::min<double>(params.max_iterations, std::ceil(std::log(1 - params.confidence) / std::log(1 - p_good))));
    }
  }
  return best;
}

// Least squares on the inliers among all pairs, re-collected until they no longer change.
void refit(const std::vector<MatchPoint>& pairs, RansacResult& h, const features::VerifyParams& vp) {
  h.inliers = features::inliers_of(pairs, h.T_target_source, vp);
  for (int round = 0; round < 5; ++round) {
    const std::optional<core::Pose> T = features::fit_matches(pairs, h.inliers);
    if (!T) break;
    std::vector<std::uint32_t> in = features::inliers_of(pairs, *T, vp);
    if (in.size() < 3) break;
    const bool same = in == h.inliers;
    h.T_target_source = *T;
    h.inliers = std::move(in);
    if (same) break;
  }
  h.rmse_m = features::matches_rmse(pairs, h.inliers, h.T_target_source);
}

}  // namespace

std::vector<RansacResult> triangle_ransac(const std::vector<MatchPoint>& pairs, const FeatureRegistrationParams& params,
                                          std::size_t max_candidates) {
  std::vector<RansacResult> found;
  if (pairs.size() < 3 || max_candidates == 0) return found;
  const features::VerifyParams vp = verify_params(params);
  core::SplitMix rng{params.seed};
  std::vector<std::uint32_t> active(pairs.size());
  for (std::uint32_t i = 0; i < active.size(); ++i) active[i] = i;
  int iterations = 0;
  // Sequential RANSAC: the best hypothesis, then the best among the pairs it does not explain,
  // and so on, so that a transform with fewer matches than a repeated-texture one is still found.
  for (std::size_t round = 0; round < max_candidates; ++round) {
    RansacResult h = ransac_round(pairs, active, params, vp, rng);
    iterations += h.iterations;
    const std::size_t floor = std::max<std::size_t>(3, params.min_inliers);
    if (!h.found || h.inliers.size() < floor) break;
    refit(pairs, h, vp);
    std::vector<std::uint8_t> explained(pairs.size(), 0);
    for (const std::uint32_t i : h.inliers) explained[i] = 1;
    std::erase_if(active, [&](std::uint32_t i) { return explained[i] != 0; });
    if (h.inliers.size() >= floor &&
        std::all_of(found.begin(), found.end(), [&](const RansacResult& f) { return distinct(f.T_target_source, h.T_target_source); })) {
      found.push_back(std::move(h));
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const RansacResult& x, const RansacResult& y) { return x.inliers.size() > y.inliers.size(); });
  for (RansacResult& h : found) h.iterations = iterations;
  return found;
}

}  // namespace wsm::registration
