// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/plane_bounds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plane_frame.h"
#include "wsm/core/format.h"

namespace wsm::planes {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Akl–Toussaint culling: the points extreme along x, y, x+y and x−y span a convex octagon
// inside the hull; points strictly inside it cannot be hull vertices.
std::vector<Eigen::Vector2d> cull_interior(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 64) return pts;
  const std::array<Eigen::Vector2d, 8> dirs{Eigen::Vector2d(1, 0), {1, 1}, {0, 1}, {-1, 1},
                                            {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  std::array<std::size_t, 8> arg{};
  std::array<double, 8> best;
  best.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t k = 0; k < 8; ++k) {
      const double s = dirs[k].dot(pts[i]);
      if (s > best[k]) best[k] = s, arg[k] = i;
    }
  }
  // The extremes in angular order of their directions form a convex polygon (possibly with
  // repeated vertices, whose zero-length edges are skipped).
  std::vector<Eigen::Vector2d> poly;
  for (std::size_t k = 0; k < 8; ++k) {
    if (poly.empty() || (pts[arg[k]] - poly.back()).squaredNorm() > 0) poly.push_back(pts[arg[k]]);
  }
  while (poly.size() > 1 && (poly.front() - poly.back()).squaredNorm() == 0) poly.pop_back();
  if (poly.size() < 3) return pts;
  std::vector<Eigen::Vector2d> kept;
  for (const Eigen::Vector2d& q : pts) {
    bool inside = true;
    for (std::size_t k = 0; k < poly.size() && inside; ++k) {
      inside = cross(poly[k], poly[(k + 1) % poly.size()], q) > 0;
    }
    if (!inside) kept.push_back(q);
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

core::PlaneBounds bounds_of(const detail::PlaneFrame& frame, const std::vector<Eigen::Vector2d>& pts) {
  core::PlaneBounds b;
  if (pts.empty()) return b;
  // Box axes from the covariance of the projected points (seed 001 §III).
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : pts) mean += q;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : pts) cov += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d major = eig.eigenvectors().col(1);
  if (!major.allFinite() || major.squaredNorm() == 0) major = Eigen::Vector2d::UnitX();
  major.normalize();
  if (major.x() < 0 || (major.x() == 0 && major.y() < 0)) major = -major;  // a sign that does not depend on the solver
  const Eigen::Vector2d minor(-major.y(), major.x());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& q : pts) {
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
  const std::vector<Eigen::Vector2d> hull = convex_hull(cull_interior(pts));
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
core::PlaneBounds bounds_from(const core::Plane& plane, std::size_t n, Get get) {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = get(i);
    if (p.allFinite()) anchor += p, ++valid;
  }
  if (valid == 0) return {};
  const detail::PlaneFrame frame(plane, anchor / static_cast<double>(valid));
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(valid);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = get(i);
    if (p.allFinite()) pts.push_back(frame.to_2d(p));
  }
  return bounds_of(frame, pts);
}

}  // namespace

core::PlaneBounds plane_bounds(const core::Plane& plane, std::span<const Eigen::Vector3d> points) {
  return bounds_from(plane, points.size(), [&](std::size_t i) { return points[i]; });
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
