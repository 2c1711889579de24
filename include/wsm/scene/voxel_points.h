// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The obstacle points of many views merged on a voxel grid, world frame: what the unknown
// objects are clustered from at the end of modelling (seed 002 §IV-B approximates the obstacle
// points by bounding volumes). The octree keeps every point as a finest-level key; the clusters
// need positions, and one mean per voxel keeps them in bounded memory however many views come,
// while it evens out the density (near views are no denser than far ones) and the sensor noise.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "wsm/scene/export.h"

namespace wsm::scene {

/// Points with the views that saw them.
struct ViewPoints {
  std::vector<Eigen::Vector3f> positions;
  /// Per point, bit v set when view v saw it (views 63 and beyond share bit 63); empty: every
  /// point is from one view, view 0.
  std::vector<std::uint64_t> views;
};

struct VoxelPointsParams {
  double voxel_m = 0.004;  ///< edge of a voxel; its points become their mean
  /// At most this many voxels are kept (48 bytes each, twice that while a batch is merged):
  /// points falling in a new voxel beyond it are dropped and counted. 5·10⁵ voxels of 4 mm cover 8
  /// m² of surface, far more than the obstacles on a table.
  std::size_t max_voxels = 500000;
};

/// Accumulates points into voxels. Not thread-safe; deterministic (the output depends only on
/// the points given). Each add sorts its points: O(n log n + voxels).
class WSM_SCENE_EXPORT VoxelPoints {
 public:
  /// Throws std::invalid_argument for a voxel that is not finite and > 0 or max_voxels = 0.
  explicit VoxelPoints(const VoxelPointsParams& params = {});
  ~VoxelPoints();
  VoxelPoints(VoxelPoints&&) noexcept;
  VoxelPoints& operator=(VoxelPoints&&) noexcept;

  /// Adds `points` seen in view `view` (>= 0; throws std::invalid_argument otherwise).
  /// Non-finite points and points beyond ±2²⁰ voxels of the origin are skipped and counted.
  /// When the grid is full, the new voxels of a batch are dropped (the highest in grid order
  /// first, so that which are kept does not depend on the points' order).
  void add(std::span<const Eigen::Vector3f> points, int view);
  /// Adds points with their views (`views` empty: view 0). Throws std::invalid_argument for
  /// `views` of another length than `positions`.
  void add(const ViewPoints& points);

  /// One point per voxel, the mean of its points, ordered by voxel (z, then y, then x), with
  /// the views that saw it.
  [[nodiscard]] ViewPoints points() const;

  [[nodiscard]] std::size_t voxels() const;
  [[nodiscard]] std::size_t added() const;    ///< points merged into voxels
  [[nodiscard]] std::size_t skipped() const;  ///< non-finite or out of the grid's range
  [[nodiscard]] std::size_t dropped() const;  ///< fell in a new voxel after max_voxels
  [[nodiscard]] const VoxelPointsParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The points merged per voxel in one step (VoxelPoints::add and points on one set).
[[nodiscard]] WSM_SCENE_EXPORT ViewPoints voxel_downsample(const ViewPoints& points,
                                                           const VoxelPointsParams& params = {});

}  // namespace wsm::scene
