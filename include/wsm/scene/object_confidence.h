// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How sure the model is of an element (scene::Provenance::confidence), in [0, 1]. Neither the
// seeds nor the peers give one; these are wsm's own, from what each stage measures, and their
// constants are where the measured quantities stop mattering:
//  - an object: 1 − exp(−matches / 10) for its verified feature matches over all views (seed
//    000 §3.2 accepts a pose from 5 matches: 0.39; 20 matches give 0.86, 50 give 0.99), times
//    exp(−½ (rmse / 5 mm)²) for the fit of its best detection (ICP residuals of correct poses
//    are 1-3 mm on wsm's RGB-D model: 0.98-0.84; 8 mm: 0.28), times 1 − ½^views (a second view
//    that agrees raises it from 0.5 to 0.75).
//  - a plane: 1 − exp(−inliers / 2000) (a table seen at 1 m has 10⁴-10⁵ inliers: about 1; a box
//    face of 1000 points 0.39), times exp(−½ (rmse / 5 mm)²), times 1 − ½^(views + 1).
//  - an unknown cluster: 1 − exp(−voxels / 100) for its points merged on 4 mm voxels (the
//    40-voxel minimum, a small face, 0.33; a can's visible side, about 400, 0.98), times
//    1 − ½^views. Its volume's residual says how it is shaped, not whether it is there.

#include <cmath>
#include <cstddef>

namespace wsm::scene {

[[nodiscard]] inline double object_confidence(int matches, double rmse_m, int views) {
  if (matches <= 0 || views <= 0 || !std::isfinite(rmse_m)) return 0.0;
  const double r = rmse_m / 0.005;
  return (1.0 - std::exp(-matches / 10.0)) * std::exp(-0.5 * r * r) * (1.0 - std::pow(0.5, views));
}

[[nodiscard]] inline double plane_confidence(std::size_t inliers, double rmse_m, int views) {
  if (inliers == 0 || views <= 0 || !std::isfinite(rmse_m)) return 0.0;
  const double r = rmse_m / 0.005;
  return (1.0 - std::exp(-static_cast<double>(inliers) / 2000.0)) * std::exp(-0.5 * r * r) *
         (1.0 - std::pow(0.5, views + 1));
}

[[nodiscard]] inline double cluster_confidence(std::size_t voxels, int views) {
  if (voxels == 0 || views <= 0) return 0.0;
  return (1.0 - std::exp(-static_cast<double>(voxels) / 100.0)) * (1.0 - std::pow(0.5, views));
}

}  // namespace wsm::scene
