// SPDX-License-Identifier: BSD-3-Clause
#include "footprint.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace wsm::grasp::detail {

Rectangle2 bounding_rectangle(const std::vector<Eigen::Vector2d>& hull,
                              const std::vector<Eigen::Vector2d>& wall, double area_slack) {
  if (hull.empty()) return {};
  const auto box_along = [&](const Eigen::Vector2d& x) {
    const Eigen::Vector2d y(-x.y(), x.x());
    double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    for (const auto& p : hull) {
      lo_x = std::min(lo_x, x.dot(p));
      hi_x = std::max(hi_x, x.dot(p));
      lo_y = std::min(lo_y, y.dot(p));
      hi_y = std::max(hi_y, y.dot(p));
    }
    Rectangle2 r;
    r.axis_x = x;
    r.size = Eigen::Vector2d(hi_x - lo_x, hi_y - lo_y);
    r.centre = x * (0.5 * (lo_x + hi_x)) + y * (0.5 * (lo_y + hi_y));
    return r;
  };
  std::vector<Rectangle2> candidates{box_along(Eigen::Vector2d::UnitX())};
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() > 0) candidates.push_back(box_along(edge.normalized()));
  }
  if (hull.size() < 3) {
    // A segment: area 0 every way; the box along it (no width) holds it most tightly.
    return *std::min_element(
        candidates.begin(), candidates.end(),
        [](const Rectangle2& a, const Rectangle2& b) { return a.size.y() < b.size.y(); });
  }
  double min_area = std::numeric_limits<double>::infinity();
  for (const auto& r : candidates) min_area = std::min(min_area, r.size.prod());
  const auto wall_error = [&](const Rectangle2& r) {
    const Eigen::Vector2d y(-r.axis_x.y(), r.axis_x.x()), half = r.size / 2;
    double sum = 0;
    for (const auto& p : wall) {
      const Eigen::Vector2d q(r.axis_x.dot(p - r.centre), y.dot(p - r.centre));
      const double d = std::min(half.x() - std::abs(q.x()), half.y() - std::abs(q.y()));
      sum += d * d;
    }
    return sum;
  };
  const Rectangle2* best = nullptr;
  double best_error = std::numeric_limits<double>::infinity();
  for (const auto& r : candidates) {
    if (r.size.prod() > (1 + area_slack) * min_area) continue;
    const double e = wall_error(r);
    if (e < best_error) {
      best = &r;
      best_error = e;
    }
  }
  return *best;
}

Circle2 fit_circle(const std::vector<Eigen::Vector2d>& points, int iterations) {
  Circle2 c;
  if (points.size() < 3) return c;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  // Kåsa: u² + v² + D u + E v + F = 0 in coordinates about the mean (conditioning).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& p0 : points) {
    const Eigen::Vector2d p = p0 - mean;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    A += row * row.transpose();
    b -= row * p.squaredNorm();
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success ||
      !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * ldlt.vectorD().cwiseAbs().maxCoeff())) {
    return c;  // collinear points: no circle
  }
  const Eigen::Vector3d def = ldlt.solve(b);
  Eigen::Vector2d centre(-def[0] / 2, -def[1] / 2);
  double r2 = centre.squaredNorm() - def[2];
  if (!(r2 > 0) || !std::isfinite(r2)) return c;
  double r = std::sqrt(r2);
  // Geometric Gauss-Newton over (centre, r): residual ‖p − c‖ − r, Jacobian (−(p − c)/‖p − c‖, −1).
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& p0 : points) {
      const Eigen::Vector2d d = p0 - mean - centre;
      const double n = d.norm();
      if (!(n > 0)) continue;
      const Eigen::Vector3d j(-d.x() / n, -d.y() / n, -1.0);
      H += j * j.transpose();
      g += j * (n - r);
    }
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    if (!step.allFinite()) break;
    centre += step.head<2>();
    r += step[2];
    if (step.norm() < 1e-10 * std::max(1.0, r)) break;
  }
  if (!(r > 0) || !std::isfinite(r) || !centre.allFinite()) return c;
  double sum = 0;
  for (const auto& p : points) {
    const double e = (p - mean - centre).norm() - r;
    sum += e * e;
  }
  c.centre = centre + mean;
  c.radius = r;
  c.rms = std::sqrt(sum / static_cast<double>(points.size()));
  c.valid = true;
  return c;
}

}  // namespace wsm::grasp::detail
