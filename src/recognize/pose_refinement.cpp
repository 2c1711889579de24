// SPDX-License-Identifier: BSD-3-Clause
#include "pose_refinement.h"

#include <cmath>

#include "wsm/core/pose_fit.h"

namespace wsm::recognize {

using core::horn_pose;

// Scene points (scene frame) within the model's bounding sphere at T, subsampled evenly.
std::vector<Eigen::Vector3f> points_near(const core::Cloud& cloud, const ModelSamples& ms, const core::Pose& T,
                                         double margin, int max_points) {
  const Eigen::Vector3f c = (T * ms.centre).cast<float>();
  const float r = static_cast<float>(ms.radius + margin), r2 = r * r;
  std::vector<Eigen::Vector3f> near;
  for (const Eigen::Vector3f& x : cloud.positions) {
    if ((x - c).squaredNorm() <= r2) near.push_back(x);  // false for NaN
  }
  if (near.size() > static_cast<std::size_t>(max_points)) {
    std::vector<Eigen::Vector3f> sub;
    const double step = static_cast<double>(near.size()) / max_points;
    for (int i = 0; i < max_points; ++i) sub.push_back(near[static_cast<std::size_t>(i * step)]);
    near = std::move(sub);
  }
  return near;
}


// Point-to-point ICP of the scene points near the model onto the model's surface samples
// (model-side kd-tree, built once), using only samples facing the sensor; pairs beyond twice the
// mean distance are dropped and the pose re-estimated (seed 002 §IV-A).
IcpResult icp(const std::vector<Eigen::Vector3f>& scene, const ModelSamples& ms, core::Pose T,
              const Eigen::Vector3d& sensor, const IcpParams& p) {
  IcpResult r;
  r.T = T;
  const float max2 = static_cast<float>(p.max_distance_m * p.max_distance_m);
  for (int it = 0; it < p.iterations; ++it) {
    const core::Pose Tinv = r.T.inverse();
    const Eigen::Vector3f view_obj = (Tinv * sensor).cast<float>();
    std::vector<std::pair<std::uint32_t, float>> nn(scene.size());
    double sum = 0;
    int used = 0;
    for (std::size_t i = 0; i < scene.size(); ++i) {
      const Eigen::Vector3f x = (Tinv * scene[i].cast<double>()).cast<float>();
      nn[i] = ms.nearest(x);
      if (!(nn[i].second <= max2) ||
          !(ms.normals[nn[i].first].dot(view_obj - ms.samples->points[nn[i].first]) > 0)) {  // far, or a back face
        nn[i].second = -1;
        continue;
      }
      sum += std::sqrt(nn[i].second);
      ++used;
    }
    if (used < 10) return r;
    const double limit = 2 * sum / used;
    std::vector<Eigen::Vector3d> a, b;
    double s2 = 0;
    for (std::size_t i = 0; i < scene.size(); ++i) {
      if (nn[i].second < 0 || std::sqrt(nn[i].second) > limit) continue;
      a.push_back(ms.samples->points[nn[i].first].cast<double>());
      b.push_back(scene[i].cast<double>());
      s2 += nn[i].second;
    }
    const auto next = horn_pose(a, b);
    if (!next) return r;
    s2 = 0;  // the residual at the updated pose
    for (std::size_t k = 0; k < a.size(); ++k) s2 += (*next * a[k] - b[k]).squaredNorm();
    const double dt = (next->translation() - r.T.translation()).norm();
    const double dr = Eigen::AngleAxisd(next->linear() * r.T.linear().transpose()).angle();
    r.T = *next;
    r.iterations = it + 1;
    r.points = static_cast<int>(a.size());
    r.rmse = std::sqrt(s2 / static_cast<double>(a.size()));
    r.model = std::move(a);
    r.scene = std::move(b);
    if (dt < 1e-4 && dr < 1e-4) {  // 0.1 mm, 0.006°: below the depth noise
      r.converged = true;
      break;
    }
  }
  return r;
}


DepthCheck check_depth(const core::Cloud& cloud, const core::PinholeCamera& cam, const ModelSamples& ms,
                       const core::Pose& T_scene_object, double base_tol, double noise_per_m2) {
  DepthCheck d;
  const core::Pose T_sensor_cloud = cloud.T_cloud_sensor.inverse();  // once, not per sample
  const core::Pose T_sensor_object = T_sensor_cloud * T_scene_object;
  const Eigen::Matrix3d R = T_sensor_object.linear();
  for (std::size_t i = 0; i < ms.samples->points.size(); ++i) {
    const Eigen::Vector3d x = T_sensor_object * ms.samples->points[i].cast<double>();
    // Behind the camera, back-facing, or seen at grazing incidence (beyond ~73°): a face seen
    // edge-on projects its many samples onto a pixel or two, where the smallest pose error puts
    // them on the background; they would outvote the rest.
    if (!(x.z() > 0) || (R * ms.normals[i].cast<double>()).dot(x) > -0.3 * x.norm()) continue;
    const double u = cam.fx * x.x() / x.z() + cam.cx, v = cam.fy * x.y() / x.z() + cam.cy;
    const auto iu = static_cast<long>(std::lround(u)), iv = static_cast<long>(std::lround(v));
    if (iu < 0 || iv < 0 || iu >= static_cast<long>(cloud.width) || iv >= static_cast<long>(cloud.height)) continue;
    const Eigen::Vector3f& s = cloud.positions[cloud.index(static_cast<std::size_t>(iu), static_cast<std::size_t>(iv))];
    if (!s.allFinite()) continue;
    const double zs = (T_sensor_cloud * s.cast<double>()).z();
    const double tol = base_tol + noise_per_m2 * x.z() * x.z();
    if (std::fabs(zs - x.z()) <= tol) {
      ++d.consistent;
    } else if (zs > x.z() + tol) {
      ++d.violated;
    }
  }
  return d;
}


}  // namespace wsm::recognize
