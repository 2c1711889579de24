// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A nanoflann kd-tree over 3D points, for ICP's correspondences and the overlap test of feature
// hypotheses. Private to registration.

#include <Eigen/Core>
#include <cstdint>
#include <nanoflann.hpp>
#include <vector>

namespace wsm::registration {

struct PointSet {
  std::vector<Eigen::Vector3f> p;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return p.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return p[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using PointTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointSet>, PointSet, 3, std::uint32_t>;

/// Index and squared distance of the point nearest `q`.
inline std::pair<std::uint32_t, float> nearest(const PointTree& tree, const Eigen::Vector3f& q) {
  std::uint32_t idx = 0;
  float d2 = 0;
  nanoflann::KNNResultSet<float, std::uint32_t> rs(1);
  rs.init(&idx, &d2);
  tree.findNeighbors(rs, q.data(), nanoflann::SearchParams(32));
  return {idx, d2};
}

}  // namespace wsm::registration
