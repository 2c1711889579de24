// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/features/triangle_verification.h"

#include <algorithm>
#include <cmath>

#include "wsm/core/pose_fit.h"

namespace wsm::features {

namespace {

double noise(const VerifyParams& p, double range) { return p.noise_per_m2 * range * range; }

}  // namespace

std::optional<core::Pose> fit_matches(const std::vector<MatchPoint>& m, const std::vector<std::uint32_t>& idx) {
  std::vector<Eigen::Vector3d> a, b;
  a.reserve(idx.size());
  b.reserve(idx.size());
  for (const std::uint32_t i : idx) {
    a.push_back(m[i].model);
    b.push_back(m[i].scene);
  }
  return core::horn_pose(a, b);
}

double matches_rmse(const std::vector<MatchPoint>& m, const std::vector<std::uint32_t>& idx, const core::Pose& T) {
  double s = 0;
  for (const std::uint32_t i : idx) s += (T * m[i].model - m[i].scene).squaredNorm();
  return idx.empty() ? 0 : std::sqrt(s / static_cast<double>(idx.size()));
}

double triangle_min_height(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double area2 = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return longest > 0 ? area2 / longest : 0;
}

bool lengths_agree(const MatchPoint& a, const MatchPoint& b, const VerifyParams& p) {
  const double lm = (a.model - b.model).norm();
  const double ls = (a.scene - b.scene).norm();
  const double tol = p.length_tolerance_m + p.length_tolerance_rel * lm + noise(p, a.range) + noise(p, b.range);
  return std::fabs(lm - ls) <= tol;
}

std::vector<std::uint32_t> inliers_of(const std::vector<MatchPoint>& m, const core::Pose& T, const VerifyParams& p,
                                      const std::vector<bool>* alive) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < m.size(); ++i) {
    if (alive != nullptr && !(*alive)[i]) continue;
    const double tol = p.inlier_distance_m + noise(p, m[i].range);
    if ((T * m[i].model - m[i].scene).squaredNorm() <= tol * tol) out.push_back(i);
  }
  return out;
}

std::vector<Hypothesis> verify_by_triangles(const std::vector<MatchPoint>& m, const std::vector<std::uint32_t>& order,
                                            const VerifyParams& p, std::size_t* tried) {
  const std::size_t n = m.size();
  std::vector<Hypothesis> out;
  if (n < 3) return out;
  // Pairwise compatibility: the triangle constraint's sides, each checked once.
  std::vector<std::uint8_t> compat(n * n, 0);
  std::vector<std::vector<std::uint32_t>> partners(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double lm = (m[i].model - m[j].model).norm();
      if (lm < p.min_triangle_height_m) continue;  // the same model point twice: no constraint
      if (lengths_agree(m[i], m[j], p)) {
        compat[i * n + j] = compat[j * n + i] = 1;
        partners[i].push_back(static_cast<std::uint32_t>(j));
        partners[j].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  std::vector<bool> alive(n, true);
  std::size_t poses = 0;
  for (const std::uint32_t a : order) {
    if (!alive[a]) continue;
    Hypothesis best;
    int triangles = 0;
    const std::vector<std::uint32_t>& pa = partners[a];
    for (std::size_t x = 0; x < pa.size() && triangles < p.max_triangles_per_seed; ++x) {
      const std::uint32_t b = pa[x];
      if (!alive[b]) continue;
      for (std::size_t y = x + 1; y < pa.size() && triangles < p.max_triangles_per_seed; ++y) {
        const std::uint32_t c = pa[y];
        if (!alive[c] || !compat[b * n + c]) continue;
        if (triangle_min_height(m[a].model, m[b].model, m[c].model) < p.min_triangle_height_m) continue;
        ++triangles;
        const auto T = fit_matches(m, {a, b, c});
        ++poses;
        if (!T) continue;
        std::vector<std::uint32_t> in = inliers_of(m, *T, p, &alive);
        if (in.size() > best.inliers.size()) {
          best.inliers = std::move(in);
          best.T_scene_object = *T;
        }
      }
    }
    if (static_cast<int>(best.inliers.size()) < p.min_matches) {
      alive[a] = false;  // tested and found no congruent triangle: leaves the pool
      continue;
    }
    // Refit on all inliers, and collect again at the refined pose (twice settles it).
    for (int round = 0; round < 2; ++round) {
      const auto T = fit_matches(m, best.inliers);
      if (!T) break;
      std::vector<std::uint32_t> in = inliers_of(m, *T, p, &alive);
      if (static_cast<int>(in.size()) < p.min_matches) break;
      best.T_scene_object = *T;
      best.inliers = std::move(in);
    }
    best.rmse_m = matches_rmse(m, best.inliers, best.T_scene_object);
    for (const std::uint32_t i : best.inliers) alive[i] = false;
    alive[a] = false;
    out.push_back(std::move(best));
  }
  if (tried != nullptr) *tried += poses;
  return out;
}

std::vector<Hypothesis> fit_all_matches(const std::vector<MatchPoint>& m, const VerifyParams& p) {
  std::vector<Hypothesis> out;
  std::vector<std::uint32_t> idx(m.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  while (static_cast<int>(idx.size()) >= std::max(3, p.min_matches)) {
    const auto T = fit_matches(m, idx);
    if (!T) return out;
    double mean = 0;
    for (const std::uint32_t i : idx) mean += (*T * m[i].model - m[i].scene).norm();
    mean /= static_cast<double>(idx.size());
    std::vector<std::uint32_t> kept;
    for (const std::uint32_t i : idx) {
      if ((*T * m[i].model - m[i].scene).norm() <= 2 * mean) kept.push_back(i);
    }
    if (kept.size() == idx.size() || static_cast<int>(kept.size()) < std::max(3, p.min_matches)) {
      out.push_back({*T, idx, matches_rmse(m, idx, *T)});
      return out;
    }
    idx = std::move(kept);
  }
  return out;
}

}  // namespace wsm::features
