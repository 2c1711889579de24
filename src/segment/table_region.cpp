// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/table_region.h"

#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::segment {

namespace {

Eigen::Vector3d anchor_of(const core::Plane& table) {
  if (!table.has_bounds || table.bounds.hull.size() < 3) {
    throw std::invalid_argument(
        "wsm::segment::TableRegion: the table plane needs bounds with a hull of at least 3 vertices (extract it with "
        "compute_bounds on)");
  }
  return table.bounds.T_frame_box.translation();
}

}  // namespace

TableRegion::TableRegion(const core::Plane& table, double min_height_m, double max_height_m, double margin_m)
    : table_(table), frame_(table, anchor_of(table)), min_height_(min_height_m), max_height_(max_height_m) {
  if (!(min_height_m <= max_height_m) || !(margin_m >= 0) || !std::isfinite(min_height_m) ||
      !std::isfinite(max_height_m) || !std::isfinite(margin_m)) {
    throw std::invalid_argument(core::format_message("wsm::segment::TableRegion", "needs min_height_m <= max_height_m (got ",
                                                     min_height_m, ", ", max_height_m, ") and margin_m >= 0 (got ",
                                                     margin_m, ")"));
  }
  for (const Eigen::Vector3d& v : table.bounds.hull) hull_.push_back(frame_.to_2d(v));
  lo_ = hi_ = hull_.front();
  for (const auto& q : hull_) lo_ = lo_.cwiseMin(q), hi_ = hi_.cwiseMax(q);
  lo_.array() -= margin_m, hi_.array() += margin_m;
  // Half-planes of the counter-clockwise hull: inside when n·q + c ≥ 0, each moved out by the margin.
  for (std::size_t k = 0; k < hull_.size(); ++k) {
    const Eigen::Vector2d a = hull_[k], b = hull_[(k + 1) % hull_.size()];
    const Eigen::Vector2d e = b - a;
    if (e.squaredNorm() == 0) continue;
    const Eigen::Vector2d n = Eigen::Vector2d(-e.y(), e.x()).normalized();
    edges_.emplace_back(n.x(), n.y(), -n.dot(a) + margin_m);
  }
}

bool TableRegion::contains(const Eigen::Vector3d& p) const {
  const double h = height(p);
  if (!(h >= min_height_ && h <= max_height_)) return false;
  const Eigen::Vector2d q = frame_.to_2d(p);
  if ((q.array() < lo_.array()).any() || (q.array() > hi_.array()).any()) return false;
  for (const Eigen::Vector3d& e : edges_) {
    if (e.x() * q.x() + e.y() * q.y() + e.z() < 0) return false;
  }
  return true;
}

}  // namespace wsm::segment
