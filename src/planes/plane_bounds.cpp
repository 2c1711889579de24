// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/plane_bounds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/planes/plane_frame.h"
#include "wsm/core/format.h"
#include "wsm/core/scratch.h"

namespace wsm::planes {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Discards points that cannot be hull vertices, so only a few are sorted. The points are binned
// in a coarse grid; a point whose cell has all four diagonal neighbours occupied is not a strict
// hull vertex: for any direction d, the neighbour in d's quadrant holds a point at least as far
// along d (its coordinates are ≥ on both axes of that quadrant). Exact, and linear time.
std::vector<Eigen::Vector2d> cull_interior(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 256) return pts;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& q : pts) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  constexpr int cells = 64;
  const Eigen::Vector2d size = (hi - lo) / cells;
  if (!(size.x() > 0) || !(size.y() > 0)) return pts;
  auto cell = [&](const Eigen::Vector2d& q) {
    const int cx = std::min(cells - 1, static_cast<int>((q.x() - lo.x()) / size.x()));
    const int cy = std::min(cells - 1, static_cast<int>((q.y() - lo.y()) / size.y()));
    return std::pair{cx, cy};
  };
  std::array<std::uint8_t, (cells + 2) * (cells + 2)> occupied{};  // with a border of empty cells
  auto at = [&](int cx, int cy) -> std::uint8_t& { return occupied[static_cast<std::size_t>((cy + 1) * (cells + 2) + cx + 1)]; };
  for (const auto& q : pts) {
    const auto [cx, cy] = cell(q);
    at(cx, cy) = 1;
  }
  std::vector<Eigen::Vector2d> kept;
  for (const auto& q : pts) {
    const auto [cx, cy] = cell(q);
    if (!(at(cx - 1, cy - 1) && at(cx + 1, cy - 1) && at(cx - 1, cy + 1) && at(cx + 1, cy + 1))) kept.push_back(q);
  }
  return kept;
}

// Andrew's monotone chain; counter-clockwise, no collinear vertices.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// `axis`: the box's major axis in the frame's 2D coordinates, or zero to take it from the
// points' covariance.
core::PlaneBounds bounds_of(const PlaneFrame& frame, const std::vector<Eigen::Vector2d>& pts,
                            Eigen::Vector2d axis) {
  core::PlaneBounds b;
  if (pts.empty()) return b;
  const std::vector<Eigen::Vector2d> hull = convex_hull(cull_interior(pts));
  // Box axes from the covariance of the projected points (seed 001 §III); a stride sample of
  // at most ~16k points gives the axes to a fraction of a degree at a fraction of the cost.
  Eigen::Vector2d major = axis;
  if (major.squaredNorm() == 0) {
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / 16384);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    std::size_t used = 0;
    for (std::size_t i = 0; i < pts.size(); i += stride) mean += pts[i], ++used;
    mean /= static_cast<double>(used);
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t i = 0; i < pts.size(); i += stride) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    major = eig.eigenvectors().col(1);
  }
  if (!major.allFinite() || major.squaredNorm() == 0) major = Eigen::Vector2d::UnitX();
  major.normalize();
  if (major.x() < 0 || (major.x() == 0 && major.y() < 0)) major = -major;  // a sign that does not depend on the solver
  const Eigen::Vector2d minor(-major.y(), major.x());
  // The extents of all points along the axes are those of the hull's vertices.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& q : hull) {
    const Eigen::Vector2d r(major.dot(q), minor.dot(q));
    lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  b.half_extents_m = 0.5 * (hi - lo);
  const Eigen::Vector3d x3 = major.x() * frame.u + major.y() * frame.v;
  Eigen::Matrix3d r;
  r.col(0) = x3;
  r.col(1) = frame.n.cross(x3);
  r.col(2) = frame.n;
  b.T_frame_box.linear() = r;
  b.T_frame_box.translation() = frame.to_3d(mid.x() * major + mid.y() * minor);
  double twice_area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& c = hull[(i + 1) % hull.size()];
    twice_area += a.x() * c.y() - a.y() * c.x();
    b.hull.push_back(frame.to_3d(a));
  }
  b.area_m2 = hull.size() >= 3 ? 0.5 * twice_area : 0.0;
  return b;
}

template <typename Get>
core::PlaneBounds bounds_from(const core::Plane& plane, std::size_t n, Get get,
                              const Eigen::Vector3d& axis = Eigen::Vector3d::Zero()) {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = get(i);
    if (p.allFinite()) anchor += p, ++valid;
  }
  if (valid == 0) return {};
  const PlaneFrame frame(plane, anchor / static_cast<double>(valid));
  thread_local std::vector<Eigen::Vector2d> pool;  // wsm/core/scratch.h
  core::Scratch<Eigen::Vector2d> scratch(pool);
  std::vector<Eigen::Vector2d>& pts = scratch.get();
  pts.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = get(i);
    if (p.allFinite()) pts.push_back(frame.to_2d(p));
  }
  return bounds_of(frame, pts, {axis.dot(frame.u), axis.dot(frame.v)});
}

}  // namespace

core::PlaneBounds plane_bounds(const core::Plane& plane, std::span<const Eigen::Vector3d> points) {
  return bounds_from(plane, points.size(), [&](std::size_t i) { return points[i]; });
}

core::PlaneBounds plane_bounds(const core::Plane& plane, std::span<const Eigen::Vector3d> points,
                               const Eigen::Vector3d& major_axis) {
  return bounds_from(plane, points.size(), [&](std::size_t i) { return points[i]; }, major_axis);
}

core::PlaneBounds plane_bounds(const core::Plane& plane, const core::Cloud& cloud,
                               std::span<const std::uint32_t> inliers) {
  for (std::uint32_t i : inliers) {
    if (i >= cloud.size()) {
      throw std::out_of_range(core::format_message("wsm::planes::plane_bounds", "index ", i, " of a cloud of ",
                                                   cloud.size(), " points"));
    }
  }
  return bounds_from(plane, inliers.size(),
                     [&](std::size_t i) -> Eigen::Vector3d { return cloud.positions[inliers[i]].cast<double>(); });
}

}  // namespace wsm::planes
