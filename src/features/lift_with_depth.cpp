// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/organized_normals.h"
#include "wsm/features/keypoints.h"

namespace wsm::features {

KeypointSet lift_with_depth(const KeypointSet& keypoints, const core::Cloud& cloud, const DepthLiftParams& p) {
  constexpr const char* where = "wsm::features::lift_with_depth";
  keypoints.check_consistent(where);
  cloud.check_consistent(where);
  if (!cloud.is_organized()) throw std::invalid_argument(core::format_message(where, "needs an organized cloud"));
  if (!(p.focal_px >= 0) || !std::isfinite(p.focal_px)) {
    throw std::invalid_argument(core::format_message(where, "focal_px must be finite and >= 0 (got ", p.focal_px, ")"));
  }
  if (p.search_radius_px < 0 || p.search_radius_px > 8 || !(p.max_range_spread_m > 0) || p.normal_step_px < 1) {
    throw std::invalid_argument(core::format_message(where, "search_radius_px must be in [0, 8] (got ",
                                                     p.search_radius_px, "), max_range_spread_m > 0, normal_step_px >= 1"));
  }
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const Eigen::Vector3f sensor = cloud.T_cloud_sensor.translation().cast<float>();
  KeypointSet out;
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const Keypoint3D& k = keypoints.keypoints[i];
    if (!k.pixel.allFinite()) continue;
    const int u0 = static_cast<int>(std::lround(k.pixel.x())), v0 = static_cast<int>(std::lround(k.pixel.y()));
    if (u0 < 0 || v0 < 0 || u0 >= w || v0 >= h) continue;
    int best_u = -1, best_v = -1;
    if (cloud.positions[cloud.index(u0, v0)].allFinite()) {
      best_u = u0;
      best_v = v0;
    } else if (p.search_radius_px > 0) {
      // Nearest valid neighbour, but only where the neighbourhood is one surface: a keypoint on a
      // silhouette with a hole under it would otherwise take the background's depth.
      float near = std::numeric_limits<float>::infinity(), far = -near;
      int best_d2 = std::numeric_limits<int>::max();
      for (int dv = -p.search_radius_px; dv <= p.search_radius_px; ++dv) {
        for (int du = -p.search_radius_px; du <= p.search_radius_px; ++du) {
          const int u = u0 + du, v = v0 + dv;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const Eigen::Vector3f& x = cloud.positions[cloud.index(u, v)];
          if (!x.allFinite()) continue;
          const float r = (x - sensor).norm();
          near = std::min(near, r);
          far = std::max(far, r);
          if (du * du + dv * dv < best_d2) {
            best_d2 = du * du + dv * dv;
            best_u = u;
            best_v = v;
          }
        }
      }
      if (best_u >= 0 && far - near > p.max_range_spread_m) best_u = -1;
    }
    if (best_u < 0) continue;
    out.push_back(keypoints, i);
    Keypoint3D& o = out.keypoints.back();
    o.position = cloud.positions[cloud.index(best_u, best_v)];
    o.normal = core::organized_normal(cloud, best_u, best_v, {.step_px = p.normal_step_px});
    if (p.focal_px > 0) o.metric_scale = static_cast<float>(k.scale * (o.position - sensor).norm() / p.focal_px);
  }
  return out;
}

}  // namespace wsm::features
