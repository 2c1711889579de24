// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// 2D geometry of a cluster's footprint on the table, private to grasp's bounding volumes
// (seed 002 §IV-B): the minimum-area rectangle of its convex hull (core::convex_hull_2d), and
// a circle through an arc of points.

#include <Eigen/Core>
#include <vector>

namespace wsm::grasp::detail {

struct Rectangle2 {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_x = Eigen::Vector2d::UnitX();  ///< unit; y is its left normal
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     ///< full extents along x and y
};

/// The rectangle holding a convex polygon whose sides the `wall` points lie closest to (rms
/// distance to its boundary), among those within (1 + area_slack) of the minimum area. One
/// side of the minimum-area rectangle lies on a hull edge (Freeman & Shapira 1975), so each
/// edge direction is tried; O(h²) for h vertices, which a cluster's hull keeps to a few
/// hundred. The walls settle what the area cannot: a box seen from one side shows two walls,
/// an L whose hull is a right triangle, which fits the rectangle along its legs and the one
/// along its hypotenuse with the same area. A hull of 1-2 vertices gives the segment's box.
[[nodiscard]] Rectangle2 bounding_rectangle(const std::vector<Eigen::Vector2d>& hull,
                                            const std::vector<Eigen::Vector2d>& wall,
                                            double area_slack);

struct Circle2 {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
  double rms = 0;  ///< rms of |‖p − centre‖ − radius| over the points fitted
  bool valid = false;
};

/// Circle through points on an arc: the algebraic (Kåsa) fit, then Gauss-Newton on the
/// geometric residual ‖p − c‖ − r, which a part-circle biases far less than the algebraic one.
/// Not valid for fewer than 3 points or collinear ones.
[[nodiscard]] Circle2 fit_circle(const std::vector<Eigen::Vector2d>& points, int iterations);

}  // namespace wsm::grasp::detail
