// SPDX-License-Identifier: BSD-3-Clause
// The 2D convex hull against analytic polygons and degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wsm/core/convex_hull_2d.h"

namespace wsm::core {
namespace {

using Eigen::Vector2d;

double signed_area(const std::vector<Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vector2d& p = poly[i];
    const Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

TEST(ConvexHull2d, SquareWithInteriorEdgeAndDuplicatePointsKeepsItsFourCorners) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector2d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng));
  for (int i = -4; i <= 4; ++i) pts.emplace_back(0.25 * i, 1.0);  // collinear on the top edge
  for (const double x : {-1.0, 1.0}) {
    for (const double y : {-1.0, 1.0}) {
      pts.emplace_back(x, y);
      pts.emplace_back(x, y);  // duplicated corner
    }
  }
  const std::vector<Vector2d> hull = convex_hull_2d(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(signed_area(hull), 4.0, 1e-12);  // positive: counter-clockwise
  for (const Vector2d& v : hull) {
    EXPECT_EQ(std::abs(v.x()), 1.0);
    EXPECT_EQ(std::abs(v.y()), 1.0);
  }
}

TEST(ConvexHull2d, RegularPolygonKeepsEveryVertexCounterClockwise) {
  std::vector<Vector2d> pts;
  const int n = 37;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    pts.emplace_back(std::cos(t), std::sin(t));
    pts.emplace_back(0.5 * std::cos(t), 0.5 * std::sin(t));
  }
  const std::vector<Vector2d> hull = convex_hull_2d(pts);
  ASSERT_EQ(hull.size(), static_cast<std::size_t>(n));
  EXPECT_NEAR(signed_area(hull), 0.5 * n * std::sin(2 * M_PI / n), 1e-12);
  for (const Vector2d& v : hull) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
}

TEST(ConvexHull2d, PresortedPathGivesTheSameHull) {
  std::vector<Vector2d> pts{{0, 0}, {0, 2}, {1, 1}, {2, 0}, {2, 2}, {2, 2}};
  const std::vector<Vector2d> hull = convex_hull_of_sorted(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(signed_area(hull), 4.0, 1e-12);
  EXPECT_EQ(pts.size(), 5u);  // the duplicate removed in place
}

TEST(ConvexHull2d, DegenerateInputsGiveFewerThanThreeVertices) {
  EXPECT_TRUE(convex_hull_2d({}).empty());
  EXPECT_EQ(convex_hull_2d({{1, 2}}).size(), 1u);
  EXPECT_EQ(convex_hull_2d({{1, 2}, {1, 2}, {1, 2}}).size(), 1u);
  const std::vector<Vector2d> line = convex_hull_2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  ASSERT_EQ(line.size(), 2u);  // collinear: the segment's two ends
  EXPECT_EQ(line[0], Vector2d(0, 0));
  EXPECT_EQ(line[1], Vector2d(3, 3));
}

TEST(ConvexHull2d, NonFinitePointsAreLeftOut) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vector2d> hull =
      convex_hull_2d({{0, 0}, {nan, 1}, {1, 0}, {inf, 0}, {0, 1}, {1, nan}, {1, 1}, {-inf, -inf}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(signed_area(hull), 1.0, 1e-12);
}

}  // namespace
}  // namespace wsm::core
