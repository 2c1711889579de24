// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/table_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wsm/core/parallel.h"
#include "wsm/planes/plane_bounds.h"
#include "wsm/segment/table_region.h"

namespace wsm::segment {

TableChoice select_table(std::span<const planes::ExtractedPlane> planes, const Eigen::Vector3d& viewpoint,
                         const TableParams& p) {
  TableChoice choice;
  const bool given = p.up.has_value();
  choice.up = given ? p.up->normalized() : Eigen::Vector3d(0, -1, 0);
  const double max_tilt = (given ? p.max_tilt_deg : p.max_tilt_deg_assumed_up) * std::numbers::pi / 180;
  if (!choice.up.allFinite()) return choice;
  std::vector<double> score(planes.size(), 0.0);
  double best = 0;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const planes::ExtractedPlane& e = planes[k];
    if (e.inliers.size() < p.min_inliers) continue;
    // The normal faces the sensor: a table the sensor looks down on has it along up.
    if (!(e.plane.normal.dot(choice.up) >= std::cos(max_tilt))) continue;
    const double area = e.plane.has_bounds ? e.plane.bounds.area_m2 : 1.0;
    if (e.plane.has_bounds && area < p.min_area_m2) continue;
    score[k] = static_cast<double>(e.inliers.size()) * area;
    best = std::max(best, score[k]);
  }
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (!(score[k] > 0) || score[k] < p.score_fraction * best) continue;
    const double distance = std::abs(planes[k].plane.signed_distance(viewpoint));
    if (distance < nearest) {
      nearest = distance;
      choice.index = static_cast<int>(k);
      choice.score = score[k];
    }
  }
  if (choice.index >= 0) choice.status = core::StatusCode::ok;
  return choice;
}

ObjectCluster describe_cluster(const core::Cloud& cloud, std::vector<std::uint32_t> indices, const core::Plane& table,
                               const core::PinholeCamera* camera) {
  ObjectCluster c;
  c.indices = std::move(indices);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double top = 0;
  std::size_t n = 0;
  int u0 = std::numeric_limits<int>::max(), v0 = u0, u1 = -1, v1 = -1;
  const Eigen::Isometry3d T_sensor_cloud = cloud.T_cloud_sensor.inverse();
  for (std::uint32_t i : c.indices) {
    const Eigen::Vector3d x = cloud.positions.at(i).cast<double>();
    if (!x.allFinite()) continue;
    lo = lo.cwiseMin(x), hi = hi.cwiseMax(x), sum += x, ++n;
    top = std::max(top, table.signed_distance(x));
    int u = -1, v = -1;
    if (cloud.is_organized()) {
      u = static_cast<int>(i % cloud.width), v = static_cast<int>(i / cloud.width);
    } else if (camera) {
      if (const auto uv = camera->project(T_sensor_cloud * x); uv && camera->contains(*uv)) {
        u = static_cast<int>(std::lround(uv->x())), v = static_cast<int>(std::lround(uv->y()));
      }
    }
    if (u >= 0) u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
  }
  if (n == 0) return c;
  c.centroid = sum / static_cast<double>(n);
  c.aabb_min = lo, c.aabb_max = hi;
  c.height_m = top;
  const core::PlaneBounds foot = planes::plane_bounds(table, cloud, c.indices);
  c.obb.T_cloud_box = foot.T_frame_box;
  c.obb.T_cloud_box.translation() += 0.5 * top * table.normal.normalized();
  c.obb.half_extents_m = Eigen::Vector3d(foot.half_extents_m.x(), foot.half_extents_m.y(), 0.5 * top);
  if (u1 >= 0) c.roi = {u0, v0, u1 - u0 + 1, v1 - v0 + 1};
  return c;
}

TableScene segment_table_scene(const core::Cloud& cloud, std::span<const planes::ExtractedPlane> planes,
                               const TableSceneParams& p, const core::PinholeCamera* camera) {
  cloud.check_consistent("wsm::segment::segment_table_scene");
  TableScene scene;
  scene.table = select_table(planes, cloud.T_cloud_sensor.translation(), p.table);
  if (scene.table.index < 0) return scene;
  scene.status = core::StatusCode::ok;
  const planes::ExtractedPlane& chosen = planes[static_cast<std::size_t>(scene.table.index)];
  core::Plane table = chosen.plane;
  if (!table.has_bounds) {
    table.bounds = planes::plane_bounds(table, cloud, chosen.inliers);
    table.has_bounds = true;
  }
  if (table.bounds.hull.size() < 3) return scene;  // a degenerate table holds nothing
  const TableRegion region(table, p.objects.min_height_m, p.objects.max_height_m, p.objects.margin_m);
  // The points in the table's region, gathered in fixed chunks (the same at any thread count).
  constexpr std::size_t chunk = 65536;
  const std::size_t chunks = (cloud.size() + chunk - 1) / chunk;
  std::vector<std::vector<std::uint32_t>> found(chunks);
  // A cheap float prefilter by height, about a point of the table (precise far from the
  // origin too), with a millimetre of slack; the exact test then decides.
  const Eigen::Vector3f anchor = table.bounds.T_frame_box.translation().cast<float>();
  const Eigen::Vector3f normal = table.normal.normalized().cast<float>();
  const auto lo_h = static_cast<float>(p.objects.min_height_m - 1e-3);
  const auto hi_h = static_cast<float>(p.objects.max_height_m + 1e-3);
  core::parallel_chunks(chunks, p.threads, [&](std::size_t c) {
    for (std::size_t i = c * chunk; i < std::min(cloud.size(), (c + 1) * chunk); ++i) {
      const Eigen::Vector3f& x = cloud.positions[i];
      const float h = normal.dot(x - anchor);  // NaN for invalid points: fails both tests
      if (h >= lo_h && h <= hi_h && region.contains(x.cast<double>())) found[c].push_back(static_cast<std::uint32_t>(i));
    }
  });
  std::vector<std::uint32_t> candidates;
  for (const auto& f : found) candidates.insert(candidates.end(), f.begin(), f.end());
  scene.candidate_points = candidates.size();
  for (auto& members : euclidean_clusters(cloud, candidates, p.objects.clustering)) {
    scene.clusters.push_back(describe_cluster(cloud, std::move(members), table, camera));
  }
  return scene;
}

}  // namespace wsm::segment
