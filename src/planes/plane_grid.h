// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Points of a plane binned in a 2D grid on it: the one structure behind connected components
// and bounds (OBB, hull), so a plane's inliers are projected once. This runs over every inlier
// of every plane, so it keeps few passes and little memory per point: float offsets from an
// origin near the data (micrometres over tens of metres) and one cell index.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/planes/plane_frame.h"

namespace wsm::planes::detail {

/// The grid's per-point arrays. One set per thread is reused from call to call (fresh ones
/// cost more in page faults than the work: wsm/core/scratch.h); a second grid alive at the same
/// time on the same thread gets its own.
struct PlaneGridStorage {
  std::vector<std::uint32_t> index;  ///< slot → index into the input
  std::vector<float> u, v;           ///< slot → 2D coordinates
  std::vector<std::int32_t> cell;    ///< slot → cell, row-major
  std::vector<std::int32_t> label;   ///< slot → component (label_components)
  bool busy = false;
};

class PlaneGrid {
 public:
  /// Projects the finite `cloud.positions[indices]` on `frame` and bins them in square cells of
  /// `cell_m` (grown by doubling until there are at most 2^22 cells); cell_m = 0 chooses 64
  /// cells along the longer side. Throws std::out_of_range for an index out of range.
  PlaneGrid(const PlaneFrame& frame, const core::Cloud& cloud, std::span<const std::uint32_t> indices, double cell_m);
  /// The same for 3D points (non-finite ones skipped); index(slot) is the position in `points`.
  PlaneGrid(const PlaneFrame& frame, std::span<const Eigen::Vector3d> points, double cell_m);
  ~PlaneGrid();
  PlaneGrid(const PlaneGrid&) = delete;
  PlaneGrid& operator=(const PlaneGrid&) = delete;

  [[nodiscard]] std::size_t size() const { return index_.size(); }
  [[nodiscard]] double cell_m() const { return cell_; }
  [[nodiscard]] std::uint32_t index(std::size_t slot) const { return index_[slot]; }

  /// The 8-connected components of occupied cells: a label per slot, labels numbered in raster
  /// order of the cells (deterministic), and each label's size.
  struct Labels {
    std::span<const std::int32_t> of_slot;  ///< valid while the grid lives (its storage)
    std::vector<std::size_t> size;
  };
  [[nodiscard]] Labels label_components();
  /// Slots of every component, largest first.
  [[nodiscard]] std::vector<std::vector<std::uint32_t>> components();

  /// Bounds of the points of one component (`labels` and `label`), or of all points when
  /// `labels` is null: hull (exact; only points in cells without occupied cells in all four
  /// diagonal quadrants are candidates, sorted column by column), box axes from the covariance
  /// of a stride sample (or `axis`, 2D, when non-zero), box extents from the hull.
  [[nodiscard]] core::PlaneBounds bounds(const Labels* labels = nullptr, std::int32_t label = 0,
                                         const Eigen::Vector2d& axis = Eigen::Vector2d::Zero()) const;

 private:
  explicit PlaneGrid(const PlaneFrame& frame);  ///< claims the storage, empty
  void bin(double cell_m, float ulo, float uhi, float vlo, float vhi);

  std::unique_ptr<PlaneGridStorage> own_;  ///< when this thread's shared storage is busy
  PlaneGridStorage& store_;
  PlaneFrame frame_;
  std::vector<std::uint32_t>& index_;
  std::vector<float>&u_, &v_;
  std::vector<std::int32_t>& cell_of_;
  std::vector<std::int32_t>& label_of_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_ = 0;
  std::int32_t w_ = 0, h_ = 0;
};

}  // namespace wsm::planes::detail
