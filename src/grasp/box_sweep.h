// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Where a box translating along one of its own axes first touches a triangle mesh: the
// collision query of the GraspIt!-style grasp simulation (seed 002 §IV-C: the hand "moves
// along each approach until it touches, closes"). Exact for this motion: a box moving along its
// axis k sweeps a prism over its cross-section, and a point p of a triangle inside that prism is
// first reached by the box's leading face when the box has travelled p_k − h_k. That travel is
// linear over the triangle, so its minimum over the triangle clipped to the prism lies at a
// vertex of the clipped polygon (Sutherland–Hodgman clipping); no sampling, no tunnelling.
// Triangles are found through an axis-aligned bounding-volume hierarchy, pruned by the swept
// box (an oriented box) with separating-axis tests.

#include <Eigen/Core>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"

namespace wsm::grasp::detail {

/// A median-split AABB tree over a mesh's triangles (built once, queried from any thread).
class TriangleBvh {
 public:
  /// Keeps the triangles of positive area; throws std::invalid_argument naming `where` for a
  /// mesh without any, or an inconsistent mesh (core::Mesh::check_consistent).
  TriangleBvh(const core::Mesh& mesh, const char* where);

  struct Node {
    Eigen::Vector3d lo, hi;     ///< bounds
    int left = -1, right = -1;  ///< children; -1 for a leaf
    int first = 0, count = 0;   ///< a leaf's triangles in `order_`
  };
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d outward;  ///< unit normal (counter-clockwise seen from outside)
  };

  [[nodiscard]] const std::vector<Node>& nodes() const { return nodes_; }
  [[nodiscard]] const std::vector<Triangle>& triangles() const {
    return triangles_;
  }  ///< in leaf order

 private:
  int build(int first, int count, std::vector<Eigen::Vector3d>& centroids);
  std::vector<Node> nodes_;
  std::vector<Triangle> triangles_;
};

/// A box moving along one of its axes.
struct SweptBox {
  core::Pose T_object_box = core::Pose::Identity();  ///< centre and axes
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();  ///< half side lengths
  int axis = 2;                                      ///< the box axis it moves along
  double sign = 1.0;                                 ///< +1: along +axis, −1: along −axis
  double max_distance_m = 0;
};

struct SweepHit {
  bool hit = false;               ///< touched within max_distance_m
  bool overlap_at_start = false;  ///< already touching or intersecting before moving
  double distance_m = 0;          ///< travel to the first touch
  /// The contact point: the centroid of the patch — the mesh within `patch_tolerance_m` of the
  /// leading face at the touch (a pad that yields that much), weighted by the area projected on
  /// the face — moved onto the face when the touch lies inside it.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Into the object: the leading face's normal (the motion) when the touch lies inside the
  /// face (a mesh vertex, edge or face against it), else the patch's mean inward triangle
  /// normal (the face's rim against a mesh face).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

/// The first touch of `box` with the mesh while it moves up to max_distance_m; a hit at
/// distance 0 with overlap_at_start when it starts in contact.
[[nodiscard]] SweepHit sweep_box(const TriangleBvh& bvh, const SweptBox& box,
                                 double patch_tolerance_m);

}  // namespace wsm::grasp::detail
