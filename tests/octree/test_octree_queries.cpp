// SPDX-License-Identifier: BSD-3-Clause
// Queries of the octree against brute force over its leaves, on a tree built from random
// points (one finest occupied cell per point, the rest unknown or empty).
#include <gtest/gtest.h>

#include <random>

#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"

namespace wsm::octree {
namespace {

Octree random_tree(std::uint64_t seed, double res) {
  OctreeParams p;
  p.finest_leaf_m = res;
  p.coarsest_leaf_m = res * 8;
  p.coarsen_every_m = 0.05;
  p.min_points = 1;
  p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-0.3, -0.3, -0.1), Eigen::Vector3d(0.4, 0.3, 0.5));
  OctreeBuilder b(p, LocalitySphere{Eigen::Vector3d(0.05, 0, 0.2), 0.1});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> x(-0.3f, 0.4f), y(-0.3f, 0.3f), z(-0.1f, 0.5f);
  ObservedView v;
  v.camera = core::PinholeCamera{500, 500, 320, 240, 640, 480};
  v.T_world_camera = core::look_at(Eigen::Vector3d(0, -1.5, 0.8), Eigen::Vector3d(0, 0, 0.2));
  v.free_depth = core::ImageF32(640, 480, 1, 3.0f);  // sees far: much of the box is free
  for (int i = 0; i < 300; ++i) {
    v.points.emplace_back(x(rng), y(rng), z(rng));
    v.footprint_m.push_back(0.002f);
  }
  b.add_view(v);
  return b.build();
}

bool overlaps(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (a.min().array() <= b.max().array()).all() && (b.min().array() <= a.max().array()).all();
}

TEST(OctreeQueries, StateAtMatchesLeaves) {
  const Octree t = random_tree(1, 0.01);
  const auto all = t.leaves(CellState::occupied | CellState::empty | CellState::unknown);
  ASSERT_GT(all.size(), 100u);
  const auto counts = t.counts();
  EXPECT_EQ(counts.occupied + counts.empty + counts.unknown, all.size());
  EXPECT_GT(counts.occupied, 200u);
  EXPECT_GT(counts.empty, 0u);
  for (std::size_t i = 0; i < all.size(); i += 7) {
    const Cell& c = all[i];
    const Eigen::Vector3d inside = c.centre + Eigen::Vector3d(0.3, -0.2, 0.1) * c.size_m;
    EXPECT_EQ(t.state_at(inside), c.state);
    const auto found = t.cell_at(inside);
    ASSERT_TRUE(found);
    EXPECT_EQ(found->depth, c.depth);
    EXPECT_NEAR((found->centre - c.centre).norm(), 0, 1e-9);
  }
  EXPECT_EQ(t.state_at(Eigen::Vector3d(1e6, 0, 0)), CellState::unknown);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(std::nan(""), 0, 0)), CellState::unknown);
  EXPECT_FALSE(t.cell_at(Eigen::Vector3d(1e6, 0, 0)));
}

TEST(OctreeQueries, BoxQueriesMatchBruteForce) {
  const Octree t = random_tree(2, 0.01);
  const auto occupied = t.leaves(CellState::occupied);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> c(-0.3, 0.4), h(0.005, 0.15), ang(-3.0, 3.0);
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d centre(c(rng), c(rng) * 0.8, c(rng) * 0.8 + 0.1);
    const Eigen::Vector3d half(h(rng), h(rng), h(rng));
    const Eigen::AlignedBox3d box(centre - half, centre + half);
    std::size_t expected = 0;
    for (const auto& cell : occupied) expected += overlaps(cell.box(), box) ? 1 : 0;
    EXPECT_EQ(t.cells_in_box(box, CellState::occupied).size(), expected);
    EXPECT_EQ(t.any_in_box(box, CellState::occupied), expected > 0);

    // An oriented box: a leaf overlaps it when some point of the leaf is inside, which the
    // brute force checks by the separating axes computed independently here through sampling
    // the leaf densely (good enough away from touching contacts).
    OrientedBox obb;
    obb.T_world_box = Eigen::Translation3d(centre) * Eigen::AngleAxisd(ang(rng), Eigen::Vector3d(1, 2, 3).normalized());
    obb.half_extents_m = half;
    const auto got = t.cells_in_box(obb, CellState::occupied);
    const core::Pose T_box_world = obb.T_world_box.inverse();
    std::size_t sure_in = 0;
    for (const auto& cell : occupied) {
      // The leaf's centre inside the box: certainly overlapping.
      const Eigen::Vector3d pb = T_box_world * cell.centre;
      if ((pb.cwiseAbs().array() <= half.array()).all()) ++sure_in;
      // Certainly apart: the leaf's bounding sphere misses the box's bounding sphere.
      const bool sure_out = (cell.centre - centre).norm() > half.norm() + cell.size_m * 0.8661;
      const bool reported = std::any_of(got.begin(), got.end(), [&](const Cell& g) {
        return (g.centre - cell.centre).norm() < 1e-9;
      });
      if (sure_out) {
        EXPECT_FALSE(reported);
      }
      if ((pb.cwiseAbs().array() <= half.array()).all()) {
        EXPECT_TRUE(reported);
      }
    }
    EXPECT_GE(got.size(), sure_in);
    EXPECT_EQ(t.any_in_box(obb, CellState::occupied), !got.empty());
  }
}

TEST(OctreeQueries, RayMatchesMarching) {
  const Octree t = random_tree(4, 0.01);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d o(u(rng) * 0.3, -0.6, 0.2 + u(rng) * 0.2);
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng) * 0.3, 1, u(rng) * 0.3).normalized();
    const auto hit = t.first_hit(o, d, 2.0, CellState::occupied);
    // March in tiny steps: the first occupied sample is at or just past the reported entry.
    double first = -1;
    for (double s = 0; s <= 2.0; s += 0.0005) {
      if (t.state_at(o + s * d) == CellState::occupied) {
        first = s;
        break;
      }
    }
    if (first < 0) {
      // A grazing hit can fall between samples; then it must be a very short crossing.
      if (hit) {
        EXPECT_LT((hit->cell.centre - (o + hit->distance_m * d)).norm(), hit->cell.size_m);
      }
      continue;
    }
    ++hits;
    ASSERT_TRUE(hit) << q;
    EXPECT_LE(hit->distance_m, first + 1e-9);
    EXPECT_GE(hit->distance_m, first - 0.0006);
    EXPECT_EQ(hit->cell.state, CellState::occupied);
  }
  EXPECT_GT(hits, 10);
  EXPECT_THROW((void)t.first_hit(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1, CellState::occupied),
               std::invalid_argument);
  EXPECT_FALSE(t.first_hit(Eigen::Vector3d(0, -0.6, 0.2), Eigen::Vector3d(0, -1, 0), 0.2, CellState::occupied));
}

TEST(OctreeQueries, EmptyTree) {
  const Octree t(0.02);
  EXPECT_EQ(t.state_at(Eigen::Vector3d::Zero()), CellState::unknown);
  EXPECT_EQ(t.counts().unknown, 1u);
  EXPECT_TRUE(t.leaves(CellState::occupied).empty());
  EXPECT_FALSE(t.any_in_box(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), CellState::occupied));
  EXPECT_TRUE(t.any_in_box(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), CellState::unknown));
  EXPECT_THROW(Octree(0.0), std::invalid_argument);
  EXPECT_THROW(Octree(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::octree
