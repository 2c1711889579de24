// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/polygon.h"

#include <algorithm>

namespace wsm::planes {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Inside or on a counter-clockwise convex polygon (of at least 3 vertices).
bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  if (poly.size() < 3) return false;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    if (cross(poly[k], poly[(k + 1) % poly.size()], q) < 0) return false;
  }
  return true;
}

double point_segment(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}

bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  return cross(a, b, c) * cross(a, b, d) < 0 && cross(c, d, a) * cross(c, d, b) < 0;
}

}  // namespace

bool polygons_within(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                     double gap) {
  if (a.empty() || b.empty()) return false;
  if (inside(a, b.front()) || inside(b, a.front())) return true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d &a0 = a[i], &a1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Eigen::Vector2d &b0 = b[j], &b1 = b[(j + 1) % b.size()];
      if (segments_cross(a0, a1, b0, b1)) return true;
      if (std::min({point_segment(a0, b0, b1), point_segment(a1, b0, b1), point_segment(b0, a0, a1),
                    point_segment(b1, a0, a1)}) <= gap) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace wsm::planes
