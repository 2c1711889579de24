// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/update_planes.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "wsm/planes/plane_frame.h"
#include "wsm/core/format.h"
#include "wsm/planes/plane_bounds.h"
#include "wsm/planes/polygon.h"

namespace wsm::planes {

TrackedPlane track_plane(const core::Cloud& cloud, const ExtractedPlane& plane, int view) {
  TrackedPlane t;
  t.plane = plane.plane;
  t.statistics = PlaneStatistics::of(cloud, plane.inliers);
  t.rmse_m = plane.rmse_m;
  t.views = 1;
  t.last_view = view;
  t.first_view = view;
  if (!t.plane.has_bounds) {
    t.plane.bounds = plane_bounds(t.plane, cloud, plane.inliers);
    t.plane.has_bounds = true;
  }
  return t;
}

PlaneUpdate update_planes(std::span<const TrackedPlane> planes, const core::Cloud& view,
                          std::span<const Eigen::Vector3f> normals, const PlaneUpdateParams& p) {
  constexpr const char* where = "wsm::planes::update_planes";
  view.check_consistent(where);
  if (!normals.empty() && normals.size() != view.size()) {
    throw std::invalid_argument(core::format_message(where, "normals has ", normals.size(), " entries for ",
                                                     view.size(), " points"));
  }
  if (!(p.attach_distance_m >= 0) || !std::isfinite(p.attach_distance_m)) {
    throw std::invalid_argument(core::format_message(where, "attach_distance_m must be >= 0, got ", p.attach_distance_m));
  }
  const PlaneExtractionParams& ep = p.extraction;
  PlaneUpdate out;
  out.planes.assign(planes.begin(), planes.end());
  out.inliers.resize(planes.size());
  if (view.count_finite() < 3) {
    out.status = core::StatusCode::too_few_points;
    return out;
  }
  std::vector<std::uint8_t> claimed(view.size(), 0);
  const auto tau = ep.inlier_threshold_m;
  const auto sigma = static_cast<float>(ep.normal_cos_threshold);
  const bool use_normals = ep.use_normals && !normals.empty();
  const Eigen::Vector3d viewpoint = view.T_cloud_sensor.translation();
  for (std::size_t k = 0; k < out.planes.size(); ++k) {
    TrackedPlane& tp = out.planes[k];
    std::vector<std::uint32_t> near;
    for (std::uint32_t i = 0; i < view.size(); ++i) {
      const Eigen::Vector3f& x = view.positions[i];
      if (claimed[i] || !x.allFinite()) continue;
      if (!(std::abs(tp.plane.signed_distance(x.cast<double>())) < tau)) continue;  // eq. (1)
      if (use_normals && !(std::abs(normals[i].cast<double>().dot(tp.plane.normal)) > sigma)) continue;  // eq. (2)
      near.push_back(i);
    }
    if (near.size() < ep.min_component_inliers) continue;
    const PlaneFrame frame(tp.plane, tp.statistics.count > 0 ? tp.statistics.mean : tp.plane.project(viewpoint));
    std::vector<Eigen::Vector2d> old_hull;
    for (const Eigen::Vector3d& v : tp.plane.bounds.hull) old_hull.push_back(frame.to_2d(v));
    if (old_hull.empty()) old_hull.push_back(frame.to_2d(tp.plane.bounds.T_frame_box.translation()));
    std::vector<Eigen::Vector3d> hull_points(tp.plane.bounds.hull.begin(), tp.plane.bounds.hull.end());
    PlaneComponents pieces = split_plane_components(tp.plane, view, near, ep.component_cell_m);
    std::vector<std::uint32_t>& taken = out.inliers[k];
    for (auto& piece : pieces.components) {
      if (piece.size() < ep.min_component_inliers) continue;
      const core::PlaneBounds pb = plane_bounds(tp.plane, view, piece);
      std::vector<Eigen::Vector2d> piece_hull;
      for (const Eigen::Vector3d& v : pb.hull) piece_hull.push_back(frame.to_2d(v));
      if (!polygons_within(old_hull, piece_hull, p.attach_distance_m)) continue;
      tp.statistics.merge(PlaneStatistics::of(view, piece));
      hull_points.insert(hull_points.end(), pb.hull.begin(), pb.hull.end());
      taken.insert(taken.end(), piece.begin(), piece.end());
    }
    if (taken.empty()) continue;
    std::sort(taken.begin(), taken.end());
    for (std::uint32_t i : taken) claimed[i] = 1;
    core::Plane refit;
    double rmse = 0;
    if (tp.statistics.fit(viewpoint, refit, rmse)) {
      tp.plane.normal = refit.normal;
      tp.plane.offset = refit.offset;
      tp.rmse_m = rmse;
    }
    tp.plane.bounds = plane_bounds(tp.plane, hull_points, tp.statistics.major_axis());
    tp.plane.has_bounds = true;
    tp.views += 1;
    tp.last_view = p.view;
    ++out.refined;
  }
  // The unclaimed rest may hold planes not seen before.
  core::Cloud rest = view;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (claimed[i]) rest.positions[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  }
  const PlaneExtraction fresh = extract_planes(rest, normals, ep);
  for (const ExtractedPlane& e : fresh.planes) {
    out.planes.push_back(track_plane(view, e, p.view));
    out.inliers.push_back(e.inliers);
    ++out.added;
  }
  return out;
}

}  // namespace wsm::planes
