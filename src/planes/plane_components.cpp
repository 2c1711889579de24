// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "wsm/planes/plane_frame.h"
#include "wsm/core/format.h"
#include "wsm/core/scratch.h"
#include "wsm/planes/plane_bounds.h"

namespace wsm::planes {

PlaneComponents split_plane_components(const core::Plane& plane, const core::Cloud& cloud,
                                       std::span<const std::uint32_t> inliers, double cell_m) {
  constexpr const char* where = "wsm::planes::split_plane_components";
  if (!(cell_m > 0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument(core::format_message(where, "cell_m must be a positive length, got ", cell_m));
  }
  PlaneComponents out;
  out.cell_used_m = cell_m;
  // Per-thread buffers (wsm/core/scratch.h).
  thread_local std::vector<std::uint32_t> valid_pool;
  thread_local std::vector<Eigen::Vector2d> q_pool;
  thread_local std::vector<std::size_t> cell_pool;
  thread_local std::vector<std::int32_t> label_pool;
  core::Scratch<std::uint32_t> valid_scratch(valid_pool);
  core::Scratch<Eigen::Vector2d> q_scratch(q_pool);
  core::Scratch<std::size_t> cell_scratch(cell_pool);
  core::Scratch<std::int32_t> label_scratch(label_pool);
  std::vector<std::uint32_t>& valid = valid_scratch.get();
  valid.clear();
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  for (std::uint32_t i : inliers) {
    if (i >= cloud.size()) {
      throw std::out_of_range(core::format_message(where, "index ", i, " of a cloud of ", cloud.size(), " points"));
    }
    if (!cloud.positions[i].allFinite()) continue;
    valid.push_back(i);
    anchor += cloud.positions[i].cast<double>();
  }
  if (valid.empty()) return out;
  const PlaneFrame frame(plane, anchor / static_cast<double>(valid.size()));
  std::vector<Eigen::Vector2d>& q = q_scratch.get();
  q.resize(valid.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (std::size_t k = 0; k < valid.size(); ++k) {
    q[k] = frame.to_2d(cloud.positions[valid[k]].cast<double>());
    lo = lo.cwiseMin(q[k]), hi = hi.cwiseMax(q[k]);
  }
  // A dense grid of at most 2^22 cells (16 MiB of labels): coarser cells for huge planes.
  constexpr double max_cells = 4194304.0;
  double cell = cell_m;
  auto cells_along = [&](double extent) { return std::floor(extent / cell) + 1; };
  while (cells_along(hi.x() - lo.x()) * cells_along(hi.y() - lo.y()) > max_cells) cell *= 2;
  out.cell_used_m = cell;
  const auto w = static_cast<std::size_t>(cells_along(hi.x() - lo.x()));
  const auto h = static_cast<std::size_t>(cells_along(hi.y() - lo.y()));
  std::vector<std::size_t>& cell_of = cell_scratch.get();
  cell_of.resize(valid.size());
  constexpr std::int32_t empty = -1, unlabelled = -2;
  std::vector<std::int32_t>& label = label_scratch.get();
  label.assign(w * h, empty);
  for (std::size_t k = 0; k < valid.size(); ++k) {
    const auto cx = std::min(w - 1, static_cast<std::size_t>((q[k].x() - lo.x()) / cell));
    const auto cy = std::min(h - 1, static_cast<std::size_t>((q[k].y() - lo.y()) / cell));
    cell_of[k] = cy * w + cx;
    label[cell_of[k]] = unlabelled;
  }
  // Flood fill of 8-connected occupied cells, in raster order (deterministic labels).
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
  std::vector<std::vector<std::uint32_t>> groups(static_cast<std::size_t>(count));
  for (std::size_t k = 0; k < valid.size(); ++k) groups[static_cast<std::size_t>(label[cell_of[k]])].push_back(valid[k]);
  for (auto& g : groups) {
    if (!std::is_sorted(g.begin(), g.end())) std::sort(g.begin(), g.end());
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  out.components = std::move(groups);
  return out;
}

}  // namespace wsm::planes
