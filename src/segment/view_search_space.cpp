// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/view_search_space.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wsm/core/format.h"

namespace wsm::segment {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kFullArc = kTwoPi - 1e-12;  // an arc this wide is the full circle
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kWhere = "wsm::segment::view_search_space";

// The angle in [−π, π).
double wrap(double a) { return a - kTwoPi * std::floor((a + kPi) / kTwoPi); }

// The angle in [0, 2π).
double positive(double a) { return a - kTwoPi * std::floor(a / kTwoPi); }

struct Arc {
  double lo, hi;
};

constexpr Arc kFullCircle{.lo = -kPi, .hi = kPi};

// An arc [lo, hi] of the circle with lo in [−π, π): the full circle when it is 2π wide.
Arc normalized_arc(double lo, double hi) {
  if (hi - lo >= kFullArc) return kFullCircle;
  const double start = wrap(lo);
  return {.lo = start, .hi = start + (hi - lo)};
}

bool valid_arc(double lo, double hi) {
  return lo >= -kPi && lo <= kPi && hi >= lo && hi - lo <= kTwoPi + 1e-12;
}

// Is the arc [olo, ohi] inside [lo, hi]? Shift olo into [lo − tol, lo − tol + 2π).
bool arc_contains(double lo, double hi, double olo, double ohi, double tol) {
  const double width = hi - lo, other = ohi - olo;
  if (width >= kFullArc - tol) return true;
  if (other > width + tol) return false;
  const double shift = positive(olo - lo + tol) - tol;
  return shift + other <= width + tol;
}

// view_from_camera without the input checks (the poses built here are rigid to rounding).
ViewParams view_of(const core::Pose& T_object_camera) {
  const Eigen::Vector3d p = T_object_camera.translation();
  const double r = p.norm(), horizontal = std::hypot(p.x(), p.y());
  ViewParams v{.lon_rad = horizontal > 0 ? wrap(std::atan2(p.y(), p.x())) : 0.0,
               .lat_rad = std::clamp(std::atan2(p.z(), horizontal), -kPi / 2, kPi / 2),
               .roll_rad = 0.0,
               .r_m = r};
  // The camera turned by the smallest rotation that points its +z at the origin; its roll is
  // then the pure rotation about the axis between it and the roll-free view.
  const Eigen::Matrix3d R = T_object_camera.linear();
  const Eigen::Vector3d to_origin = R.transpose() * (-p / r);
  const Eigen::Matrix3d turned =
      R *
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), to_origin).toRotationMatrix();
  const Eigen::Matrix3d roll =
      camera_from_view(v.lon_rad, v.lat_rad, 0.0, r).linear().transpose() * turned;
  v.roll_rad = wrap(std::atan2(roll(1, 0), roll(0, 0)));
  return v;
}

void require_non_negative(const char* name, double value) {
  if (!(value >= 0) || !std::isfinite(value)) {
    throw std::invalid_argument(core::format_message(kWhere, name, "=", value, " must be >= 0"));
  }
}

// Pixel columns (or rows) [first, last] covering the projected span [lo, hi], clipped to the
// image; nullopt when nothing of it is inside. Pixel k covers [k − 0.5, k + 0.5).
std::optional<std::pair<int, int>> pixel_span(double lo, double hi, int size) {
  const double first = std::max(std::floor(lo + 0.5), 0.0);
  const double last = std::min(std::floor(hi + 0.5), static_cast<double>(size) - 1);
  if (!(first <= last)) return std::nullopt;
  return std::pair{static_cast<int>(first), static_cast<int>(last)};
}

// Step 3: the box grown by `grow` in the camera frame, clipped at z = near: the vertices of the
// clipped box are the corners in front and the crossings of its 12 edges with the near plane.
Roi project_box(const Eigen::Isometry3d& T_camera_box, const Eigen::Vector3d& half,
                const core::PinholeCamera& camera, double margin_px) {
  std::array<Eigen::Vector3d, 8> corner;
  for (std::size_t i = 0; i < 8; ++i) {
    corner[i] = T_camera_box * Eigen::Vector3d((i & 1) ? half.x() : -half.x(),
                                               (i & 2) ? half.y() : -half.y(),
                                               (i & 4) ? half.z() : -half.z());
  }
  const double near = camera.near_m;
  std::vector<Eigen::Vector3d> front;
  for (std::size_t i = 0; i < 8; ++i) {
    if (corner[i].z() >= near) front.push_back(corner[i]);
    for (std::size_t bit = 1; bit < 8; bit <<= 1) {
      if (i & bit) continue;
      const Eigen::Vector3d& a = corner[i];
      const Eigen::Vector3d& b = corner[i | bit];
      const double za = a.z() - near, zb = b.z() - near;
      if ((za < 0) == (zb < 0)) continue;
      Eigen::Vector3d crossing = a + za / (za - zb) * (b - a);
      crossing.z() = near;
      front.push_back(crossing);
    }
  }
  if (front.empty()) return {};  // behind the camera
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  for (const Eigen::Vector3d& p : front) {
    const Eigen::Vector2d uv(camera.fx * p.x() / p.z() + camera.cx,
                             camera.fy * p.y() / p.z() + camera.cy);
    lo = lo.cwiseMin(uv), hi = hi.cwiseMax(uv);
  }
  const auto columns = pixel_span(lo.x() - margin_px, hi.x() + margin_px, camera.width);
  const auto rows = pixel_span(lo.y() - margin_px, hi.y() + margin_px, camera.height);
  if (!columns || !rows) return {};  // entirely outside the image
  return {.x = columns->first,
          .y = rows->first,
          .width = columns->second - columns->first + 1,
          .height = rows->second - rows->first + 1};
}

}  // namespace

bool ViewRange::valid() const {
  const std::array<double, 8> all{lon_min_rad,  lon_max_rad,  lat_min_rad, lat_max_rad,
                                  roll_min_rad, roll_max_rad, r_min_m,     r_max_m};
  if (!std::all_of(all.begin(), all.end(), [](double x) { return std::isfinite(x); })) return false;
  return valid_arc(lon_min_rad, lon_max_rad) && valid_arc(roll_min_rad, roll_max_rad) &&
         lat_min_rad >= -kPi / 2 && lat_min_rad <= lat_max_rad && lat_max_rad <= kPi / 2 &&
         r_min_m >= 0 && r_min_m <= r_max_m && r_max_m > 0;
}

bool ViewRange::contains(const ViewRange& o, double tol) const {
  if (!valid() || !o.valid()) return false;
  return arc_contains(lon_min_rad, lon_max_rad, o.lon_min_rad, o.lon_max_rad, tol) &&
         arc_contains(roll_min_rad, roll_max_rad, o.roll_min_rad, o.roll_max_rad, tol) &&
         o.lat_min_rad >= lat_min_rad - tol && o.lat_max_rad <= lat_max_rad + tol &&
         o.r_min_m >= r_min_m - tol && o.r_max_m <= r_max_m + tol;
}

core::Pose camera_from_view(double lon_rad, double lat_rad, double roll_rad, double r_m) {
  constexpr const char* where = "wsm::segment::camera_from_view";
  if (!std::isfinite(lon_rad) || !std::isfinite(roll_rad)) {
    throw std::invalid_argument(core::format_message(where, "lon_rad=", lon_rad,
                                                     ", roll_rad=", roll_rad, " must be finite"));
  }
  if (!(std::abs(lat_rad) <= kPi / 2)) {
    throw std::invalid_argument(
        core::format_message(where, "lat_rad=", lat_rad, " must be in [-pi/2, pi/2]"));
  }
  if (!(r_m > 0) || !std::isfinite(r_m)) {
    throw std::invalid_argument(
        core::format_message(where, "r_m=", r_m, " must be finite and > 0"));
  }
  const double ca = std::cos(lon_rad), sa = std::sin(lon_rad), cb = std::cos(lat_rad),
               sb = std::sin(lat_rad);
  const Eigen::Vector3d out(cb * ca, cb * sa, sb);  // from the origin to the camera
  const Eigen::Vector3d north(-sb * ca, -sb * sa,
                              cb);  // +z projected across the view, at the poles its limit
  Eigen::Matrix3d R;
  R.col(2) = -out;
  R.col(1) = -north;
  R.col(0) = R.col(1).cross(R.col(2));
  core::Pose T = core::Pose::Identity();
  T.linear() = R * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = r_m * out;
  return T;
}

ViewParams view_from_camera(const core::Pose& T_object_camera) {
  constexpr const char* where = "wsm::segment::view_from_camera";
  if (!core::is_rigid(T_object_camera)) {
    throw std::invalid_argument(
        core::format_message(where, "T_object_camera must be rigid and finite"));
  }
  if (!(T_object_camera.translation().norm() > 0)) {
    throw std::invalid_argument(core::format_message(where, "the camera is at the object origin"));
  }
  return view_of(T_object_camera);
}

ViewSearchSpace view_search_space(const ObjectCluster& cluster, const core::Plane& table,
                                  const core::Pose& T_camera_cloud,
                                  const core::PinholeCamera& camera,
                                  const ViewSearchParams& params) {
  const double tilt = params.tilt_tolerance_rad, margin = params.position_margin_m;
  require_non_negative("tilt_tolerance_rad", tilt);
  require_non_negative("position_margin_m", margin);
  require_non_negative("roi_margin_px", params.roi_margin_px);
  require_non_negative("min_distance_m", params.min_distance_m);
  camera.validate(kWhere);
  if (!table.normal.allFinite() || !(table.normal.norm() > 0) || !std::isfinite(table.offset)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "table normal=(", table.normal.transpose(),
                             ") offset=", table.offset, " must be finite, normal non-zero"));
  }
  const OrientedBox& box = cluster.obb;
  if (!core::is_rigid(box.T_cloud_box) || !box.half_extents_m.allFinite() ||
      !(box.half_extents_m.minCoeff() >= 0)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "cluster.obb must be a finite rigid box, half_extents_m=(",
                             box.half_extents_m.transpose(), ")"));
  }
  if (!core::is_rigid(T_camera_cloud)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "T_camera_cloud must be rigid and finite"));
  }
  ViewSearchSpace out;
  const Eigen::Vector3d n = table.normal.normalized();
  const double offset = table.offset / table.normal.norm();
  const Eigen::Vector3d half = box.half_extents_m;
  const Eigen::Matrix3d R_camera_cloud = T_camera_cloud.linear();

  // Step 1 (seed 003 §IV-B): centre and extents → a covariance diagonal in the box frame,
  // propagated to the camera frame (Σ' = R Σ Rᵀ). The rotation block is symmetric about the
  // normal: tilt² ⊥ n and π² along n is tilt²·I + (π² − tilt²)·n nᵀ.
  const Eigen::Matrix3d R_camera_box = R_camera_cloud * box.T_cloud_box.linear();
  const Eigen::Vector3d variance = (half.array() + margin).square().matrix();
  out.covariance.topLeftCorner<3, 3>() =
      R_camera_box * variance.asDiagonal() * R_camera_box.transpose();
  const Eigen::Vector3d n_camera = R_camera_cloud * n;
  out.covariance.bottomRightCorner<3, 3>() =
      params.upright ? (tilt * tilt * Eigen::Matrix3d::Identity() +
                        (kPi * kPi - tilt * tilt) * n_camera * n_camera.transpose())
                     : Eigen::Matrix3d(kPi * kPi * Eigen::Matrix3d::Identity());
  out.centre_camera = T_camera_cloud * box.T_cloud_box.translation();

  // Step 2: candidate object origins. Upright, the origin is on the table under the box: the
  // footprint's corners, centre and point nearest the camera (r and |β| are monotone in the
  // distance from the camera, so the nearest point bounds r_min and |β|max, a corner r_max).
  const core::Pose T_cloud_camera = T_camera_cloud.inverse();
  const Eigen::Vector3d eye = T_cloud_camera.translation();
  const Eigen::Vector3d eye_box = box.T_cloud_box.inverse() * eye;
  std::vector<Eigen::Vector3d> origins;  // box frame
  if (params.upright) {
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0})
        origins.emplace_back(sx * half.x(), sy * half.y(), -half.z());
    }
    origins.emplace_back(0, 0, -half.z());
    origins.push_back(eye_box.cwiseMax(-half).cwiseMin(half));
    origins.back().z() = -half.z();
  } else {
    for (std::size_t i = 0; i < 8; ++i) {
      origins.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                           (i & 4) ? half.z() : -half.z());
    }
    origins.emplace_back(0, 0, 0);
    origins.push_back(eye_box.cwiseMax(-half).cwiseMin(half));
  }
  // The object frame: +z the table normal, x any horizontal axis (the yaw is free).
  core::Pose T_cloud_object = core::Pose::Identity();
  T_cloud_object.linear().col(0) = n.unitOrthogonal();
  T_cloud_object.linear().col(1) = n.cross(T_cloud_object.linear().col(0));
  T_cloud_object.linear().col(2) = n;
  double r_lo = kInf, r_hi = 0, lat_lo = kInf, lat_hi = -kInf, abs_lat = 0;
  double roll_first = 0, roll_lo = 0, roll_hi = 0;
  for (std::size_t k = 0; k < origins.size(); ++k) {
    Eigen::Vector3d o = box.T_cloud_box * origins[k];
    if (params.upright) o -= (n.dot(o) + offset) * n;  // onto the table
    if (!((eye - o).norm() > 1e-9)) return out;        // the camera on the footprint: no view
    T_cloud_object.translation() = o;
    const ViewParams v = view_of(T_cloud_object.inverse() * T_cloud_camera);
    r_lo = std::min(r_lo, v.r_m), r_hi = std::max(r_hi, v.r_m);
    lat_lo = std::min(lat_lo, v.lat_rad), lat_hi = std::max(lat_hi, v.lat_rad);
    abs_lat = std::max(abs_lat, std::abs(v.lat_rad));
    // Rolls on the circle, unwrapped about the first candidate's.
    if (k == 0) roll_first = roll_lo = roll_hi = v.roll_rad;
    const double roll = roll_first + wrap(v.roll_rad - roll_first);
    roll_lo = std::min(roll_lo, roll), roll_hi = std::max(roll_hi, roll);
  }
  ViewRange& views = out.views;
  views.lon_min_rad = kFullCircle.lo, views.lon_max_rad = kFullCircle.hi;
  views.r_min_m = std::max(params.min_distance_m, r_lo - margin);
  views.r_max_m = std::max(views.r_min_m, r_hi + margin);
  if (params.upright) {
    views.lat_min_rad = std::max(-kPi / 2, lat_lo - tilt);
    views.lat_max_rad = std::min(kPi / 2, lat_hi + tilt);
    // A normal tilted by up to δ turns the projected up by up to asin(sin δ / cos β) (the cone of
    // half-angle δ about n seen from the view axis at π/2 − β), all around once δ ≥ π/2 − |β|.
    Arc roll = kFullCircle;
    if (tilt < kPi / 2 - abs_lat) {
      const double widen = std::asin(std::min(1.0, std::sin(tilt) / std::cos(abs_lat)));
      roll = normalized_arc(roll_lo - widen, roll_hi + widen);
    }
    views.roll_min_rad = roll.lo, views.roll_max_rad = roll.hi;
  } else {
    views.lat_min_rad = -kPi / 2, views.lat_max_rad = kPi / 2;
    views.roll_min_rad = kFullCircle.lo, views.roll_max_rad = kFullCircle.hi;
  }

  // Step 3: the image region of the grown box.
  out.roi = project_box(T_camera_cloud * box.T_cloud_box, (half.array() + margin).matrix(), camera,
                        params.roi_margin_px);
  out.status = out.roi.empty() ? core::StatusCode::not_found : core::StatusCode::ok;
  return out;
}

}  // namespace wsm::segment
