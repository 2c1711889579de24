// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Surface samples of a model with a kd-tree over them: the model side of ICP, depth
// verification and substitution. Private to recognize.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <vector>

#include "wsm/core/mesh.h"

namespace wsm::recognize {

struct SamplePoints {
  std::vector<Eigen::Vector3f> points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using SampleTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SamplePoints>, SamplePoints,
                                                       3, std::uint32_t>;

struct ModelSamples {
  /// Object frame. Held by pointer: the tree refers to it, and a ModelSamples moves.
  std::unique_ptr<SamplePoints> samples = std::make_unique<SamplePoints>();
  std::vector<Eigen::Vector3f> normals; ///< outward unit normals
  std::unique_ptr<SampleTree> tree;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< bounds centre, object frame
  double radius = 0;                                 ///< bounding sphere about `centre`

  /// Occupancy of the samples on a grid of `cell` (object frame; coarsened so that an axis has at
  /// most 256 cells), dilated by two cells: a point
  /// within 2·cell of a sample is near the surface, and a point found near is within about
  /// 5·cell of one. O(1) per point, for substitution.
  double cell = 0;
  Eigen::Vector3d grid_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3i grid_size = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> near_grid;
  void build_near_grid(double cell_m);
  [[nodiscard]] bool near_surface(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d g = (x - grid_origin) / cell;
    if (!(g.x() >= 0 && g.y() >= 0 && g.z() >= 0)) return false;
    const Eigen::Vector3i i = g.cast<int>();
    if ((i.array() >= grid_size.array()).any()) return false;
    return near_grid[(static_cast<std::size_t>(i.z()) * grid_size.y() + i.y()) * grid_size.x() + i.x()] != 0;
  }

  /// Nearest sample to `x` (object frame): index and squared distance.
  /// Infinite distance when the model has no samples.
  std::pair<std::uint32_t, float> nearest(const Eigen::Vector3f& x) const {
    std::uint32_t i = 0;
    float d2 = std::numeric_limits<float>::infinity();
    if (samples->points.empty()) return {i, d2};
    nanoflann::KNNResultSet<float, std::uint32_t> rs(1);
    rs.init(&i, &d2);
    tree->findNeighbors(rs, x.data(), nanoflann::SearchParams(8));
    return {i, d2};
  }
};

/// About `target` samples spread over the mesh's area (deterministic: a fixed-seed stream of
/// its own, independent of any caller's).
[[nodiscard]] ModelSamples sample_model(const core::Mesh& mesh, std::size_t target = 2500);

}  // namespace wsm::recognize
