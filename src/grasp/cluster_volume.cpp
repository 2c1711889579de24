// SPDX-License-Identifier: BSD-3-Clause
// Upright bounding volumes of a table cluster (seed 002 §IV-B). Everything is done in a table
// frame (z along the normal), where an upright volume is a 2D footprint times a height range:
// the box is the footprint's minimum-area rectangle, the cylinder a circle through the side's
// visible arc. Only the side is used for the circle because a one-sided view sees the front of
// a can's wall and its top: the arc fixes the centre and radius that the unseen back shares,
// while the top's interior points would pull a fit inward.
#include "wsm/grasp/cluster_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "footprint.h"
#include "median.h"
#include "wsm/core/checks.h"
#include "wsm/core/convex_hull_2d.h"
#include "wsm/core/format.h"

namespace wsm::grasp {

namespace {

constexpr const char* kWhere = "wsm::grasp::fit_cluster_volume";

void check_params(const ClusterVolumeParams& p) {
  if (p.min_points < 4)
    throw std::invalid_argument(
        core::format_message(kWhere, "min_points=", p.min_points, " must be >= 4"));
  core::require_finite_nonnegative(kWhere, "top_band_m", p.top_band_m);
  if (p.max_fit_points < p.min_points) {
    throw std::invalid_argument(core::format_message(kWhere, "max_fit_points=", p.max_fit_points,
                                                     " must be >= min_points=", p.min_points));
  }
  if (p.circle_iterations < 0 || p.circle_iterations > 1000) {
    throw std::invalid_argument(core::format_message(
        kWhere, "circle_iterations=", p.circle_iterations, " must be in [0, 1000]"));
  }
  if (!(p.box_preference > 0 && p.box_preference <= 1)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "box_preference=", p.box_preference, " must be in (0, 1]"));
  }
}

// A right-handed frame whose z is `z` (unit).
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& z) {
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// An even stride of at most `limit` of `v` (all of it when shorter): deterministic, and every
// part of an organized scan's cluster or a sampled surface keeps its share.
template <typename T>
std::vector<T> strided(const std::vector<T>& v, std::size_t limit) {
  if (v.size() <= limit) return v;
  std::vector<T> out;
  out.reserve(limit);
  for (std::size_t k = 0; k < limit; ++k) out.push_back(v[k * v.size() / limit]);
  return out;
}

// The surface counterpart of an upright volume `v` (table frame axes, z up): moved in by
// `inset` on top (its bottom stays at `floor`, the table) and, for a cylinder or sphere,
// radially to `radius`; a box's footprint is set by the caller.
Primitive upright_surface(const Primitive& v, double inset, double floor, double radius) {
  Primitive s = v;
  const Eigen::Vector3d z = v.T_frame_primitive.linear().col(2);
  if (v.type == PrimitiveType::sphere) {
    s.size = Eigen::Vector3d::Constant(2 * radius);
    return s;
  }
  // Heights in the volume's frame: its bottom at -size.z/2, the table at `floor`.
  const double bottom = std::max(-0.5 * v.size.z(), floor);
  const double top = std::max(bottom + 1e-6, 0.5 * v.size.z() - inset);
  s.size.z() = top - bottom;
  s.T_frame_primitive.translation() += z * (0.5 * (top + bottom));
  if (v.type == PrimitiveType::cylinder) s.size.head<2>().setConstant(2 * radius);
  return s;
}

double rms_to_surface(const Primitive& volume, const std::vector<Eigen::Vector3d>& points) {
  double sum = 0;
  for (const auto& p : points) {
    const double d = surface_distance(volume, p);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(points.size()));
}

}  // namespace

ClusterVolume fit_cluster_volume(const std::vector<Eigen::Vector3d>& input,
                                 const core::Plane& table, const ClusterVolumeParams& params) {
  check_params(params);
  const double normal_norm = table.normal.norm();
  if (!table.normal.allFinite() || !(normal_norm > 1e-9)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "table normal (", table.normal.transpose(), ") must be finite and non-zero"));
  }
  if (!std::isfinite(table.offset)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "table offset=", table.offset, " must be finite"));
  }
  ClusterVolume out;
  std::vector<Eigen::Vector3d> points;
  points.reserve(input.size());
  for (const auto& p : input) {
    if (p.allFinite()) {
      points.push_back(p);
    } else {
      ++out.non_finite;
    }
  }
  if (points.size() < params.min_points) {
    throw std::invalid_argument(core::format_message(
        kWhere, points.size(), " finite points, fewer than min_points=", params.min_points));
  }
  // The table frame: z up along the normal, origin on the plane below the points' mean (keeps
  // the 2D coordinates small, for the hull's and the circle's conditioning).
  const Eigen::Vector3d n = table.normal / normal_norm;
  const double offset = table.offset / normal_norm;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  const Eigen::Vector3d origin = mean - (n.dot(mean) + offset) * n;
  const Eigen::Matrix3d R = frame_with_z(n);
  std::vector<Eigen::Vector2d> footprint(points.size());
  std::vector<double> heights(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = R.transpose() * (points[i] - origin);
    footprint[i] = q.head<2>();
    heights[i] = q.z();
  }
  const double median = detail::median_of(heights);
  const double top = *std::max_element(heights.begin(), heights.end());
  if (median < 0 || !(top > 1e-6)) {  // a micrometre: rounding of points on the plane
    throw std::invalid_argument(core::format_message(
        kWhere, "the points lie below the table or on it (median height ", median, " m, top ", top,
        " m): the table normal must point up, towards the objects"));
  }
  // Down to the table: the unseen underside of an object standing on it (or to the lowest
  // point, when noise puts some below the plane).
  const double bottom = std::min(0.0, *std::min_element(heights.begin(), heights.end()));
  out.height_m = top;
  const auto pose_at = [&](const Eigen::Matrix3d& axes_local, const Eigen::Vector3d& centre_local) {
    core::Pose T = core::Pose::Identity();
    T.linear() = R * axes_local;
    T.translation() = origin + R * centre_local;
    return T;
  };
  const double mid = 0.5 * (top + bottom);

  // The side points (below the top face): the walls seen, which the box's sides and the
  // cylinder's circle should follow. Seen from straight above there is no side: the top's rim
  // (the footprint's hull) stands in for it.
  const std::vector<Eigen::Vector2d> hull = core::convex_hull_2d(footprint);
  std::vector<Eigen::Vector2d> side;
  side.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (heights[i] < top - params.top_band_m) side.push_back(footprint[i]);
  }
  if (side.size() < 8) side = hull;
  // The height of a surface's top: the median of the top band's points that lie inside the
  // footprint by more than half the band, which are on a top face that was seen (a view from
  // the side puts only the walls' upper ends in the band, all on the footprint's rim, spread
  // over the band's depth); without 8 such points, the highest point moved in by σ (at most
  // 45 % of the height).
  const auto seen_top = [&](const auto& inside_by, double sigma) {
    std::vector<double> face;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (heights[i] >= top - params.top_band_m &&
          inside_by(footprint[i], 0.5 * params.top_band_m)) {
        face.push_back(heights[i]);
      }
    }
    // σ is capped at 45 % of the height, as the sides' insets are of the extents: a fit that
    // is poor (a cylinder round a mug's handle, rms 28 mm on stereo) keeps a body.
    return face.size() >= 8 ? std::min(top, detail::median_of(face)) : top - std::min(sigma, 0.45 * top);
  };

  // Box: the footprint's minimum-area rectangle (or one within 10 % of its area that the walls
  // follow more closely) × [bottom, top].
  const detail::Rectangle2 rect = detail::bounding_rectangle(hull, side, 0.1);
  Primitive box;
  box.type = PrimitiveType::box;
  Eigen::Matrix3d box_axes = Eigen::Matrix3d::Identity();
  box_axes.col(0) << rect.axis_x, 0;
  box_axes.col(1) << -rect.axis_x.y(), rect.axis_x.x(), 0;
  box.T_frame_primitive = pose_at(box_axes, Eigen::Vector3d(rect.centre.x(), rect.centre.y(), mid));
  box.size = Eigen::Vector3d(rect.size.x(), rect.size.y(), top - bottom);
  box.points = points.size();
  box.rms_m = rms_to_surface(box, points);
  out.volumes.push_back(box);
  // Where the box's sides were seen: the median of the wall points within top_band_m of a
  // side and away from its ends (the perpendicular wall's points near a corner would pull it
  // in); the noise σ from their spread (1.4826 × MAD). A side no wall shows is bounded by the
  // few points at a seen wall's end, which reach past the true edge by about σ (1.1-1.4 mm at
  // σ = 1 mm in the tests' one-sided views, against 3-5 mm for a seen side): it moves in by σ.
  const Eigen::Vector2d axis_y(-rect.axis_x.y(), rect.axis_x.x());
  std::array<double, 4> inset{};  // +x, -x, +y, -y
  std::array<bool, 4> seen{};
  std::vector<double> seen_sigmas;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d u = (k < 2 ? rect.axis_x : axis_y) * (k % 2 == 0 ? 1.0 : -1.0);
    const Eigen::Vector2d along = k < 2 ? axis_y : rect.axis_x;
    const double half = 0.5 * rect.size[k < 2 ? 0 : 1];
    const double half_along = 0.5 * rect.size[k < 2 ? 1 : 0];
    const double band = std::min(params.top_band_m, half);
    std::vector<double> depth;
    for (const auto& f : side) {
      const Eigen::Vector2d q = f - rect.centre;
      const double d = half - u.dot(q);
      if (d <= band && std::abs(along.dot(q)) <= 0.8 * half_along) depth.push_back(d);
    }
    if (depth.size() >= 8) {
      const auto i = static_cast<std::size_t>(k);
      seen[i] = true;
      inset[i] = std::max(0.0, detail::median_of(depth));
      for (double& d : depth) d = std::abs(d - inset[i]);
      seen_sigmas.push_back(1.4826 * detail::median_of(depth));
    }
  }
  const double box_sigma = seen_sigmas.empty() ? 0.0 : detail::median_of(seen_sigmas);
  for (std::size_t k = 0; k < 4; ++k) {
    if (!seen[k]) inset[k] = box_sigma;
  }
  // A side moves in by at most 45 % of the box's extent across it: a footprint stays.
  const double ix0 = std::min(inset[0], 0.45 * rect.size.x()),
               ix1 = std::min(inset[1], 0.45 * rect.size.x());
  const double iy0 = std::min(inset[2], 0.45 * rect.size.y()),
               iy1 = std::min(inset[3], 0.45 * rect.size.y());
  const Eigen::Vector2d surface_size(rect.size.x() - ix0 - ix1, rect.size.y() - iy0 - iy1);
  const Eigen::Vector2d shift = rect.axis_x * (0.5 * (ix1 - ix0)) + axis_y * (0.5 * (iy1 - iy0));
  const auto box_interior = [&](const Eigen::Vector2d& f, double margin) {
    const Eigen::Vector2d q = f - rect.centre - shift;
    return std::abs(rect.axis_x.dot(q)) <= 0.5 * surface_size.x() - margin &&
           std::abs(axis_y.dot(q)) <= 0.5 * surface_size.y() - margin;
  };
  Primitive box_surface = upright_surface(box, top - seen_top(box_interior, box_sigma), -mid, 0);
  box_surface.size.head<2>() = surface_size;
  box_surface.T_frame_primitive.translation() += R * Eigen::Vector3d(shift.x(), shift.y(), 0);
  box_surface.rms_m = rms_to_surface(box_surface, points);
  out.surfaces.push_back(box_surface);

  // Cylinder and sphere only for a footprint with area: a segment has no circle.
  const double diagonal = rect.size.norm();
  if (hull.size() >= 3 && rect.size.minCoeff() > 1e-9) {
    const detail::Circle2 circle =
        detail::fit_circle(strided(side, params.max_fit_points), params.circle_iterations);
    // A nearly straight wall fits a huge circle: no cylinder wider than 10× the footprint.
    if (circle.valid && circle.radius < 10 * diagonal) {
      double radius = 0;
      for (const auto& f : footprint) radius = std::max(radius, (f - circle.centre).norm());
      Primitive cyl;
      cyl.type = PrimitiveType::cylinder;
      cyl.T_frame_primitive = pose_at(Eigen::Matrix3d::Identity(),
                                      Eigen::Vector3d(circle.centre.x(), circle.centre.y(), mid));
      cyl.size = Eigen::Vector3d(2 * radius, 2 * radius, top - bottom);
      cyl.points = points.size();
      cyl.rms_m = rms_to_surface(cyl, points);
      out.volumes.push_back(cyl);
      const double fitted = std::min(circle.radius, radius);
      const auto disc_interior = [&](const Eigen::Vector2d& f, double margin) {
        return (f - circle.centre).norm() <= fitted - margin;
      };
      Primitive cyl_surface =
          upright_surface(cyl, top - seen_top(disc_interior, circle.rms), -mid, fitted);
      cyl_surface.rms_m = rms_to_surface(cyl_surface, points);
      out.surfaces.push_back(cyl_surface);
    }
    // The sphere's centre from grasp's sphere fit (algebraic, then geometric), its radius grown
    // to the farthest point. Its fit rejects points without volume; then there is no sphere.
    Primitive sphere;
    bool have_sphere = false;
    try {
      sphere = fit_sphere(
          strided(points, params.max_fit_points),
          {.min_points = params.min_points, .refine_iterations = params.circle_iterations});
      have_sphere = sphere.size.allFinite() && sphere.size.x() < 10 * diagonal;
    } catch (const std::invalid_argument&) {
      have_sphere = false;
    }
    if (have_sphere) {
      const double fitted = 0.5 * sphere.size.x();
      double radius = 0;
      const Eigen::Vector3d c = sphere.T_frame_primitive.translation();
      for (const auto& p : points) radius = std::max(radius, (p - c).norm());
      sphere.size = Eigen::Vector3d::Constant(2 * radius);
      sphere.points = points.size();
      sphere.rms_m = rms_to_surface(sphere, points);
      out.volumes.push_back(sphere);
      Primitive sphere_surface = upright_surface(sphere, 0, -mid, std::min(fitted, radius));
      sphere_surface.rms_m = rms_to_surface(sphere_surface, points);
      out.surfaces.push_back(sphere_surface);
    }
  }
  const auto score = [&](const Primitive& p) {
    return p.type == PrimitiveType::box ? p.rms_m : p.rms_m / params.box_preference;
  };
  std::vector<std::size_t> order(out.volumes.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return score(out.volumes[a]) < score(out.volumes[b]);
  });
  ClusterVolume ranked = out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    ranked.volumes[k] = out.volumes[order[k]];
    ranked.surfaces[k] = out.surfaces[order[k]];
  }
  return ranked;
}

}  // namespace wsm::grasp
