// SPDX-License-Identifier: BSD-3-Clause
#include "plane_grid.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "wsm/core/convex_hull_2d.h"
#include "wsm/core/format.h"
#include "wsm/core/scratch.h"

namespace wsm::planes::detail {

namespace {

thread_local PlaneGridStorage shared_storage;

PlaneGridStorage& claim(std::unique_ptr<PlaneGridStorage>& own) {
  if (!shared_storage.busy) {
    shared_storage.busy = true;
    return shared_storage;
  }
  own = std::make_unique<PlaneGridStorage>();
  return *own;
}

}  // namespace

PlaneGrid::~PlaneGrid() {
  if (own_) return;
  store_.busy = false;
  if (store_.u.capacity() * sizeof(float) > core::kMaxKeptScratchBytes) store_ = PlaneGridStorage{};
}

PlaneGrid::PlaneGrid(const PlaneFrame& frame)
    : store_(claim(own_)),
      frame_(frame),
      index_(store_.index),
      u_(store_.u),
      v_(store_.v),
      cell_of_(store_.cell),
      label_of_(store_.label) {
  index_.clear(), u_.clear(), v_.clear();
}

PlaneGrid::PlaneGrid(const PlaneFrame& frame, const core::Cloud& cloud, std::span<const std::uint32_t> indices,
                     double cell_m)
    : PlaneGrid(frame) {
  index_.resize(indices.size()), u_.resize(indices.size()), v_.resize(indices.size());
  const double ox = frame_.origin.x(), oy = frame_.origin.y(), oz = frame_.origin.z();
  const double ux = frame_.u.x(), uy = frame_.u.y(), uz = frame_.u.z();
  const double vx = frame_.v.x(), vy = frame_.v.y(), vz = frame_.v.z();
  float ulo = INFINITY, uhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
  std::size_t n = 0;
  for (std::uint32_t i : indices) {
    if (i >= cloud.size()) {
      throw std::out_of_range(core::format_message("wsm::planes", "index ", i, " of a cloud of ", cloud.size(), " points"));
    }
    const Eigen::Vector3f& p = cloud.positions[i];
    if (!p.allFinite()) continue;
    const double dx = p.x() - ox, dy = p.y() - oy, dz = p.z() - oz;
    const auto u = static_cast<float>(dx * ux + dy * uy + dz * uz), v = static_cast<float>(dx * vx + dy * vy + dz * vz);
    index_[n] = i, u_[n] = u, v_[n] = v;
    ulo = std::min(ulo, u), uhi = std::max(uhi, u), vlo = std::min(vlo, v), vhi = std::max(vhi, v);
    ++n;
  }
  index_.resize(n), u_.resize(n), v_.resize(n);
  bin(cell_m, ulo, uhi, vlo, vhi);
}

PlaneGrid::PlaneGrid(const PlaneFrame& frame, std::span<const Eigen::Vector3d> points, double cell_m)
    : PlaneGrid(frame) {
  float ulo = INFINITY, uhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Vector2d q = frame_.to_2d(points[i]);
    const auto u = static_cast<float>(q.x()), v = static_cast<float>(q.y());
    index_.push_back(static_cast<std::uint32_t>(i)), u_.push_back(u), v_.push_back(v);
    ulo = std::min(ulo, u), uhi = std::max(uhi, u), vlo = std::min(vlo, v), vhi = std::max(vhi, v);
  }
  bin(cell_m, ulo, uhi, vlo, vhi);
}

void PlaneGrid::bin(double cell_m, float ulo, float uhi, float vlo, float vhi) {
  if (index_.empty()) return;
  const std::size_t n = index_.size();
  lo_ = Eigen::Vector2d(ulo, vlo);
  const Eigen::Vector2d extent(static_cast<double>(uhi) - ulo, static_cast<double>(vhi) - vlo);
  cell_ = std::max(cell_m > 0 ? cell_m : extent.maxCoeff() / 64, 1e-9);  // ≥ 1 nm: finite 1/cell
  auto cells_along = [&](double e) { return std::floor(e / cell_) + 1; };
  while (cells_along(extent.x()) * cells_along(extent.y()) > 4194304.0) cell_ *= 2;
  w_ = static_cast<std::int32_t>(cells_along(extent.x()));
  h_ = static_cast<std::int32_t>(cells_along(extent.y()));
  cell_of_.resize(n);
  const auto inv = static_cast<float>(1 / cell_);
  const std::int32_t wl = w_ - 1, hl = h_ - 1;
  for (std::size_t s = 0; s < n; ++s) {
    const std::int32_t cx = std::min(wl, static_cast<std::int32_t>((u_[s] - ulo) * inv));
    const std::int32_t cy = std::min(hl, static_cast<std::int32_t>((v_[s] - vlo) * inv));
    cell_of_[s] = cy * w_ + cx;
  }
}

PlaneGrid::Labels PlaneGrid::label_components() {
  Labels out;
  if (index_.empty()) return out;
  constexpr std::int32_t empty = -1, unlabelled = -2;
  const auto w = static_cast<std::size_t>(w_), h = static_cast<std::size_t>(h_);
  thread_local std::vector<std::int32_t> label_pool;
  core::Scratch<std::int32_t> label_scratch(label_pool);
  std::vector<std::int32_t>& label = label_scratch.get();
  label.assign(w * h, empty);
  auto cell_of = [&](std::size_t s) { return static_cast<std::size_t>(cell_of_[s]); };
  for (std::size_t s = 0; s < size(); ++s) label[cell_of(s)] = unlabelled;
  std::int32_t count = 0;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < label.size(); ++start) {
    if (label[start] != unlabelled) continue;
    label[start] = count;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const std::size_t x = c % w, y = c / w;
      for (std::size_t ny = (y > 0 ? y - 1 : y); ny <= std::min(h - 1, y + 1); ++ny) {
        for (std::size_t nx = (x > 0 ? x - 1 : x); nx <= std::min(w - 1, x + 1); ++nx) {
          const std::size_t n = ny * w + nx;
          if (label[n] == unlabelled) label[n] = count, stack.push_back(n);
        }
      }
    }
    ++count;
  }
  label_of_.resize(size());
  out.size.assign(static_cast<std::size_t>(count), 0);
  for (std::size_t s = 0; s < size(); ++s) {
    label_of_[s] = label[cell_of(s)];
    ++out.size[static_cast<std::size_t>(label_of_[s])];
  }
  out.of_slot = label_of_;
  return out;
}

std::vector<std::vector<std::uint32_t>> PlaneGrid::components() {
  const Labels labels = label_components();
  std::vector<std::vector<std::uint32_t>> groups(labels.size.size());
  for (std::size_t l = 0; l < groups.size(); ++l) groups[l].reserve(labels.size[l]);
  for (std::uint32_t s = 0; s < size(); ++s) groups[static_cast<std::size_t>(labels.of_slot[s])].push_back(s);
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return groups;
}

core::PlaneBounds PlaneGrid::bounds(const Labels* labels, std::int32_t label, const Eigen::Vector2d& axis) const {
  core::PlaneBounds b;
  // The set: all slots, or those of one label (visited in ascending order, k counting them).
  const std::size_t count = labels ? labels->size[static_cast<std::size_t>(label)] : size();
  if (count == 0) return b;
  auto in_set = [&](std::size_t s) { return !labels || labels->of_slot[s] == label; };
  // Hull candidates on a fine grid of its own (256 columns across the set's cells, square
  // cells): the fewer points per cell, the fewer candidates near the border.
  std::int32_t cx0 = 0, cx1 = w_ - 1, cy0 = 0, cy1 = h_ - 1;
  if (labels) {
    cx0 = w_, cx1 = -1, cy0 = h_, cy1 = -1;
    for (std::size_t s = 0; s < size(); ++s) {
      if (!in_set(s)) continue;
      const std::int32_t cx = cell_of_[s] % w_, cy = cell_of_[s] / w_;
      cx0 = std::min(cx0, cx), cx1 = std::max(cx1, cx), cy0 = std::min(cy0, cy), cy1 = std::max(cy1, cy);
    }
  }
  const double u0 = lo_.x() + cx0 * cell_, v0 = lo_.y() + cy0 * cell_;
  const double fine = std::max({(cx1 - cx0 + 1) * cell_ / 256, (cy1 - cy0 + 1) * cell_ / 256, 1e-9});
  const double inv_fine = 1 / fine;
  const auto cols = static_cast<std::size_t>((cx1 - cx0 + 1) * cell_ * inv_fine) + 1;
  thread_local std::vector<std::int32_t> fine_pool;  // per point: fine column, fine row
  core::Scratch<std::int32_t> fine_scratch(fine_pool);
  std::vector<std::int32_t>& fine_cell = fine_scratch.get();
  fine_cell.resize(2 * count);
  std::vector<std::int32_t> col_min(cols, std::numeric_limits<std::int32_t>::max()), col_max(cols, -1);
  const auto last_col = static_cast<std::int32_t>(cols - 1);
  for (std::size_t s = 0, k = 0; s < size(); ++s) {
    if (!in_set(s)) continue;
    const std::int32_t c = std::clamp(static_cast<std::int32_t>((u_[s] - u0) * inv_fine), 0, last_col);
    const auto y = static_cast<std::int32_t>((v_[s] - v0) * inv_fine);
    fine_cell[2 * k] = c, fine_cell[2 * k + 1] = y;
    ++k;
    col_min[c] = std::min(col_min[c], y), col_max[c] = std::max(col_max[c], y);
  }
  // Highest / lowest occupied row strictly left and strictly right of each column.
  std::vector<std::int32_t> left_max(cols, -1), right_max(cols, -1);
  std::vector<std::int32_t> left_min(cols, std::numeric_limits<std::int32_t>::max()), right_min = left_min;
  for (std::size_t c = 1; c < cols; ++c) {
    left_max[c] = std::max(left_max[c - 1], col_max[c - 1]), left_min[c] = std::min(left_min[c - 1], col_min[c - 1]);
  }
  for (std::size_t c = cols - 1; c-- > 0;) {
    right_max[c] = std::max(right_max[c + 1], col_max[c + 1]), right_min[c] = std::min(right_min[c + 1], col_min[c + 1]);
  }
  // A point whose cell has occupied cells strictly in all four diagonal quadrants is not a
  // strict hull vertex: for any direction, the quadrant it points into holds a point at least
  // as far along it. The rest are bucketed by column (columns are x-ordered) and sorted within.
  std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> candidates;
  for (std::size_t s = 0, k = 0; s < size(); ++s) {
    if (!in_set(s)) continue;
    const auto c = static_cast<std::size_t>(fine_cell[2 * k]);
    const std::int32_t y = fine_cell[2 * k + 1];
    ++k;
    if (left_max[c] > y && right_max[c] > y && left_min[c] < y && right_min[c] < y) continue;
    candidates.emplace_back(static_cast<std::uint32_t>(c), Eigen::Vector2d(u_[s], v_[s]));
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& p, const auto& q) {
    return p.first < q.first || (p.first == q.first && (p.second.x() < q.second.x() ||
                                                        (p.second.x() == q.second.x() && p.second.y() < q.second.y())));
  });
  std::vector<Eigen::Vector2d> sorted;
  sorted.reserve(candidates.size());
  for (const auto& c : candidates) sorted.push_back(c.second);
  const std::vector<Eigen::Vector2d> hull = core::convex_hull_of_sorted(sorted);
  // Box axes from the covariance of a stride sample of at most ~16k points (seed 001 §III).
  Eigen::Vector2d major = axis;
  if (major.squaredNorm() == 0) {
    // Every stride-th point of the set (slots of other labels skipped: a stride over slots).
    const std::size_t stride = std::max<std::size_t>(1, size() / 16384);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
    std::size_t used = 0;
    for (std::size_t s = 0; s < size(); s += stride) {
      if (!in_set(s)) continue;
      const Eigen::Vector2d q(u_[s], v_[s]);
      sum += q, outer += q * q.transpose(), ++used;
    }
    if (used == 0) {  // a small set between the strides: all of it
      for (std::size_t s = 0; s < size(); ++s) {
        if (!in_set(s)) continue;
        const Eigen::Vector2d q(u_[s], v_[s]);
        sum += q, outer += q * q.transpose(), ++used;
      }
    }
    const Eigen::Vector2d mean = sum / static_cast<double>(used);
    const Eigen::Matrix2d cov = outer / static_cast<double>(used) - mean * mean.transpose();
    major = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
  }
  if (!major.allFinite() || major.squaredNorm() == 0) major = Eigen::Vector2d::UnitX();
  major.normalize();
  if (major.x() < 0 || (major.x() == 0 && major.y() < 0)) major = -major;  // a sign that does not depend on the solver
  const Eigen::Vector2d minor(-major.y(), major.x());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const auto& q : hull) {  // the extents of all points along the axes are the hull's
    const Eigen::Vector2d r(major.dot(q), minor.dot(q));
    lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  b.half_extents_m = 0.5 * (hi - lo);
  const Eigen::Vector3d x3 = major.x() * frame_.u + major.y() * frame_.v;
  Eigen::Matrix3d r;
  r.col(0) = x3, r.col(1) = frame_.n.cross(x3), r.col(2) = frame_.n;
  b.T_frame_box.linear() = r;
  b.T_frame_box.translation() = frame_.to_3d(mid.x() * major + mid.y() * minor);
  double twice_area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d &a = hull[i], &c = hull[(i + 1) % hull.size()];
    twice_area += a.x() * c.y() - a.y() * c.x();
    b.hull.push_back(frame_.to_3d(a));
  }
  b.area_m2 = hull.size() >= 3 ? 0.5 * twice_area : 0.0;
  return b;
}

}  // namespace wsm::planes::detail
