// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/octree/export.h"
#include "wsm/octree/octree.h"

namespace wsm::octree {

/// The target's locality sphere (seed 000 §3.4): inside it the tree is at its finest.
struct LocalitySphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_m = 0.4;
  /// Throws std::invalid_argument naming `where` unless the centre is finite and the radius > 0.
  void validate(const char* where) const;
};

/// How the tree is subdivided (seed 000 §3.3, seed 001 §V). Formulas, for a cell of edge s:
///
/// - Required leaf size (task-oriented resolution): with δ the distance from the cell to the
///   locality sphere (0 when they overlap), leaf(δ) = min(coarsest_leaf_m,
///   finest_leaf_m · 2^⌊δ / coarsen_every_m⌋). A cell no larger than leaf(δ) is never split.
/// - Point weight: w = z / f, the footprint of the point's pixel (depth × pixel size / focal
///   length, seed 000 §3.3). Each point stands for the surface area w² its pixel sees.
/// - Fill factor (the seed's weighted density): F = Σ w² / s², the share of the cell's face
///   that the measured surface covers. Summing w² rather than w makes F independent of the
///   distance to the camera, which is what the seed's Fig. 6 asks of the weighting (Σ w / s²
///   still falls as 1/z).
/// - Uniformity: area-weighted mean m_a and variance v_a of the points on each axis a (each
///   point taken at the centre of its finest cell: points are gathered per finest cell when a
///   view is added, so memory and time follow the occupied cells, not the pixels). A
///   uniform spread over the cell has m_a at the cell centre c_a and v_a = s²/12. A surface
///   crossing the cell is spread on two axes and flat on the third, so the test takes the two
///   axes of largest v_a and asks |m_a − c_a| / s ≤ max_mean_bias and v_a / (s²/12) ≥
///   min_variance_ratio on both.
/// - A cell with points is occupied when it is no larger than leaf(δ) and holds at least
///   min_points points, or, outside the sphere (or everywhere with early_stop_in_sphere),
///   when F ≥ fill_threshold and the points are uniform. Otherwise it is split.
/// - A cell without points is empty when some view sees all of it in front of its surfaces:
///   every pixel of the cell's projection has a depth beyond the cell's far side plus
///   free_margin_m + free_margin_per_m2 · z². It is unknown when no view does and it is no
///   larger than leaf(δ), or when every view either misses it or sees it only behind surfaces.
///   Otherwise (partly seen free) it is split.
struct OctreeParams {
  double finest_leaf_m = 0.01;
  double coarsest_leaf_m = 0.16;
  double coarsen_every_m = 0.15;
  double fill_threshold = 0.5;
  double max_mean_bias = 0.2;
  double min_variance_ratio = 0.4;
  bool early_stop_in_sphere = false;
  int min_points = 2;            ///< at the required leaf size, outside the sphere
  int min_points_in_sphere = 1;  ///< inside the sphere every measured point counts
  double free_margin_m = 0.01;
  double free_margin_per_m2 = 0.005;
  /// Space is observed free only up to this range from a camera; beyond it, unknown.
  double max_range_m = 4.0;
  /// A pixel without a measurement, in a hole that measurements enclose within this many
  /// pixels (on its left, right, above and below), takes the nearest depth measured
  /// around it: its ray is free up to the nearest surface beside it. Otherwise the
  /// structured-light shadow beside every depth edge, and the many small holes of stereo,
  /// would cut cones of unknown space through the free space in front of objects. Wider or
  /// open holes stay unknown. 0: every missing pixel leaves its whole ray unknown.
  int fill_holes_px = 16;
  /// Threads for the subdivision (0 = one per hardware thread); the tree is the same at any
  /// thread count.
  int threads = 0;
  /// Cells wholly outside this box stay unknown without being examined. Default: the bounds
  /// of the views' frusta (to max_range_m) and of the points.
  std::optional<Eigen::AlignedBox3d> workspace;
  /// Throws std::invalid_argument naming `where` for non-finite or non-positive sizes.
  void validate(const char* where) const;
};

/// One registered view. `free_depth` (metres along the camera's +z, NaN = nothing measured)
/// says how far each pixel's ray is known to be free; `points` are the obstacle measurements
/// in the world frame with `footprint_m` = z / f each (see OctreeParams). Usually both come from
/// one depth image by `make_view`, after masking (the masked pixels keep their free depth but
/// give no obstacle points). A view without `free_depth` adds points only.
struct ObservedView {
  core::PinholeCamera camera;
  core::Pose T_world_camera = core::Pose::Identity();
  core::ImageF32 free_depth;
  std::vector<Eigen::Vector3f> points;
  std::vector<float> footprint_m;
};

/// A view from an organized cloud in the camera frame (`cloud` pixel (u, v) = camera pixel) and
/// its pose: free depth from every finite point's z, obstacle points from those with
/// `keep[i] != 0` (all when `keep` is empty). Throws std::invalid_argument when the cloud is not
/// organized as width × height of the camera, or `keep` has another length.
[[nodiscard]] WSM_OCTREE_EXPORT ObservedView make_view(const core::Cloud& cloud, const core::PinholeCamera& camera,
                                                       const core::Pose& T_world_camera,
                                                       const std::vector<std::uint8_t>& keep = {});

/// What adding one view did.
struct AddStats {
  double ms = 0;                   ///< keys and Morton order of the points, the depth pyramid
  std::size_t points_added = 0;
  std::size_t points_dropped = 0;  ///< non-finite or outside the root cube
};

/// What one build did.
struct BuildStats {
  double ms = 0;                   ///< the recursive subdivision
  std::size_t points = 0;          ///< obstacle points of all views
  std::size_t cells_visited = 0;
};

/// Builds the tree from registered views and updates it as views are added (fusion). Keeps the
/// obstacle points of all views (as finest-level keys) and each view's depth pyramid; `build`
/// re-runs the subdivision over all of them, so adding a view updates every cell it touches.
class WSM_OCTREE_EXPORT OctreeBuilder {
 public:
  /// Throws std::invalid_argument for invalid params or sphere.
  OctreeBuilder(const OctreeParams& params, const LocalitySphere& sphere);
  ~OctreeBuilder();
  OctreeBuilder(OctreeBuilder&&) noexcept;
  OctreeBuilder& operator=(OctreeBuilder&&) noexcept;

  /// Adds one view. Non-finite points are dropped (counted in the stats). Throws
  /// std::invalid_argument for an invalid camera or pose, a free_depth of another size than the
  /// camera, or points and footprints of different lengths.
  AddStats add_view(const ObservedView& view);
  [[nodiscard]] std::size_t view_count() const;

  /// Moves the locality sphere (a new target); the next build uses it.
  void set_sphere(const LocalitySphere& sphere);

  /// The tree over all views added so far.
  [[nodiscard]] Octree build(BuildStats* stats = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::octree
