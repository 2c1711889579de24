// SPDX-License-Identifier: BSD-3-Clause
// The subdivision against analytic cases and against the simulator's ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/octree_eval.h"
#include "wsm/octree/build.h"

namespace wsm::octree {
namespace {

const core::PinholeCamera kCam{300, 300, 159.5, 119.5, 320, 240, 0.1, 10.0};

/// A camera at the origin looking along world +y at a wall y = 1 (camera frame z = 1 m).
ObservedView wall_view(double wall_m, bool obstacle_points) {
  ObservedView v;
  v.camera = kCam;
  v.T_world_camera = core::look_at(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0));
  v.free_depth = core::ImageF32(kCam.width, kCam.height, 1, static_cast<float>(wall_m));
  if (obstacle_points) {
    for (int y = 0; y < kCam.height; ++y) {
      for (int x = 0; x < kCam.width; ++x) {
        v.points.push_back((v.T_world_camera * kCam.back_project(x, y, wall_m)).cast<float>());
        v.footprint_m.push_back(static_cast<float>(wall_m / kCam.fx));
      }
    }
  }
  return v;
}

TEST(OctreeBuild, WallInFrontOfTheCamera) {
  OctreeParams p;
  p.finest_leaf_m = 0.02;
  OctreeBuilder b(p, LocalitySphere{Eigen::Vector3d(0, 1, 0), 0.3});
  b.add_view(wall_view(1.0, true));
  BuildStats st;
  const Octree t = b.build(&st);
  EXPECT_EQ(st.points, static_cast<std::size_t>(kCam.width * kCam.height));
  // The wall is occupied at the finest size inside the sphere.
  const auto wall = t.cell_at(Eigen::Vector3d(0.05, 1.0, 0.05));
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->state, CellState::occupied);
  EXPECT_NEAR(wall->size_m, 0.02, 1e-12);
  // Between camera and wall: empty. Behind the wall: unknown. Outside the frustum: unknown.
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0.0, 0.5, 0.0)), CellState::empty);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0.1, 0.9, -0.1)), CellState::empty);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0.0, 1.2, 0.0)), CellState::unknown);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0.0, -0.5, 0.0)), CellState::unknown);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(3.0, 0.5, 0.0)), CellState::unknown);
  // Every wall point is in an occupied cell: nothing measured is missed.
  for (double x = -0.4; x <= 0.4; x += 0.013) {
    for (double z = -0.3; z <= 0.3; z += 0.017) {
      ASSERT_EQ(t.state_at(Eigen::Vector3d(x, 1.0, z)), CellState::occupied) << x << " " << z;
    }
  }
}

TEST(OctreeBuild, FillFactorIsIndependentOfDistance) {
  // Far from the sphere, a wall densely covering its cells stops as coarse occupied cells at
  // 1 m and at 2 m alike (the weighted density of seed 000 Fig. 6).
  for (double wall : {1.0, 2.0}) {
    OctreeParams p;
    p.finest_leaf_m = 0.01;
    p.coarsest_leaf_m = 0.01;  // the required leaf alone would stop at 1 cm
    // Only the wall's neighbourhood: free space at 1 cm across the whole frustum is not the point.
    p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-0.6, wall - 0.1, -0.5), Eigen::Vector3d(0.6, wall + 0.1, 0.5));
    OctreeBuilder b(p, LocalitySphere{Eigen::Vector3d(0, -5, 0), 0.1});
    b.add_view(wall_view(wall, true));
    const Octree t = b.build();
    const auto [lo, hi] = t.leaf_size_range(CellState::occupied);
    EXPECT_GE(hi, 0.04) << "at " << wall << " m the wall should stop in coarse cells";
    EXPECT_EQ(t.state_at(Eigen::Vector3d(0.01, wall, 0.01)), CellState::occupied);
  }
}

TEST(OctreeBuild, TaskOrientedResolution) {
  OctreeParams p;
  p.finest_leaf_m = 0.01;
  p.coarsest_leaf_m = 0.08;
  p.coarsen_every_m = 0.1;
  p.fill_threshold = 1e9;  // no early stop: sizes come from the distance to the sphere only
  OctreeBuilder b(p, LocalitySphere{Eigen::Vector3d(0, 1, 0), 0.1});
  b.add_view(wall_view(1.0, true));
  const Octree t = b.build();
  EXPECT_NEAR(t.cell_at(Eigen::Vector3d(0.005, 1.0, 0.005))->size_m, 0.01, 1e-12);
  EXPECT_NEAR(t.cell_at(Eigen::Vector3d(0.55, 1.0, 0.005))->size_m, 0.08, 1e-12);
  const auto [lo, hi] = t.leaf_size_range(CellState::occupied);
  EXPECT_NEAR(lo, 0.01, 1e-12);
  EXPECT_NEAR(hi, 0.08, 1e-12);
}

TEST(OctreeBuild, FusionUpdatesCells) {
  // View A sees the wall at 1 m; view B, from the side, sees space behind it free.
  OctreeParams p;
  p.finest_leaf_m = 0.02;
  OctreeBuilder b(p, LocalitySphere{Eigen::Vector3d(0, 1, 0), 0.5});
  b.add_view(wall_view(1.0, false));
  const Eigen::Vector3d behind(0.0, 1.3, 0.0);
  EXPECT_EQ(b.build().state_at(behind), CellState::unknown);
  ObservedView side;
  side.camera = kCam;
  side.T_world_camera = core::look_at(Eigen::Vector3d(-1.5, 1.3, 0), Eigen::Vector3d(0, 1.3, 0));
  side.free_depth = core::ImageF32(kCam.width, kCam.height, 1, 3.0f);
  b.add_view(side);
  EXPECT_EQ(b.view_count(), 2u);
  EXPECT_EQ(b.build().state_at(behind), CellState::empty);
}

TEST(OctreeBuild, BadInputs) {
  OctreeParams p;
  EXPECT_THROW(OctreeBuilder(p, LocalitySphere{Eigen::Vector3d::Zero(), 0.0}), std::invalid_argument);
  EXPECT_THROW(OctreeBuilder(p, LocalitySphere{Eigen::Vector3d::Zero(), -1.0}), std::invalid_argument);
  EXPECT_THROW(OctreeBuilder(p, LocalitySphere{Eigen::Vector3d(std::nan(""), 0, 0), 0.4}), std::invalid_argument);
  OctreeParams bad = p;
  bad.finest_leaf_m = 0;
  EXPECT_THROW(OctreeBuilder(bad, LocalitySphere{}), std::invalid_argument);
  bad = p;
  bad.coarsest_leaf_m = 0.001;
  EXPECT_THROW(OctreeBuilder(bad, LocalitySphere{}), std::invalid_argument);

  OctreeBuilder b(p, LocalitySphere{});
  ObservedView v = wall_view(1.0, true);
  v.free_depth = core::ImageF32(10, 10, 1, 1.0f);
  EXPECT_THROW(b.add_view(v), std::invalid_argument);
  v = wall_view(1.0, true);
  v.footprint_m.pop_back();
  EXPECT_THROW(b.add_view(v), std::invalid_argument);
  v = wall_view(1.0, true);
  v.T_world_camera.linear() *= 2.0;
  EXPECT_THROW(b.add_view(v), std::invalid_argument);

  // No points at all, and all points NaN: a tree of free and unknown space, no error.
  OctreeBuilder none(p, LocalitySphere{Eigen::Vector3d(0, 1, 0), 0.3});
  ObservedView nan = wall_view(1.0, false);
  nan.points.assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  nan.footprint_m.assign(100, 0.003f);
  nan.free_depth = core::ImageF32(kCam.width, kCam.height, 1, std::numeric_limits<float>::quiet_NaN());
  const AddStats st = none.add_view(nan);
  EXPECT_EQ(st.points_dropped, 100u);
  EXPECT_EQ(st.points_added, 0u);
  const Octree t = none.build();
  EXPECT_EQ(t.counts().occupied, 0u);
  EXPECT_EQ(t.counts().empty, 0u);  // nothing measured: nothing known
  // A builder with no views gives the unknown tree.
  EXPECT_EQ(OctreeBuilder(p, LocalitySphere{}).build().counts().unknown, 1u);
  // make_view checks the cloud against the camera.
  EXPECT_THROW((void)make_view(core::Cloud::organized(4, 4), kCam, core::Pose::Identity()), std::invalid_argument);
}

/// The simulator's ground truth: clutter surfaces never lie in empty cells inside the sphere;
/// cells behind objects are unknown.
class OctreeSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer_ = new render::Renderer();
    scene_ = new sim::Scene(sim::generate_scene({.seed = 7, .known_objects = 2, .clutter_objects = 5}));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete renderer_;
  }
  static render::Renderer* renderer_;
  static sim::Scene* scene_;
};
render::Renderer* OctreeSim::renderer_ = nullptr;
sim::Scene* OctreeSim::scene_ = nullptr;

TEST_F(OctreeSim, NoObstacleSurfaceInEmptyCells) {
  sim::SceneRenderer sr(*renderer_, *scene_);
  const auto views = test::simulate_octree_views(sr, *scene_, 3, 0.9, 1.2, 11);
  const LocalitySphere sphere{scene_->target().T_world_object.translation(), 0.4};
  OctreeBuilder b(OctreeParams{}, sphere);
  for (const auto& v : views) b.add_view(v.view);
  const Octree t = b.build();
  std::size_t inside = 0, missed_inside = 0, outside = 0, missed_outside = 0, occupied_inside = 0;
  for (const auto& p : test::clutter_surface_samples(*scene_, 0.005)) {
    const bool in = (p - sphere.centre).norm() <= sphere.radius_m;
    const CellState s = t.state_at(p);
    (in ? inside : outside)++;
    if (s == CellState::empty) (in ? missed_inside : missed_outside)++;
    if (in && s == CellState::occupied) ++occupied_inside;
  }
  ASSERT_GT(inside, 1000u);
  EXPECT_EQ(missed_inside, 0u) << "of " << inside;
  EXPECT_GT(occupied_inside, inside / 5) << "clutter seen from three sides should be largely occupied";
  std::printf("clutter surface samples: inside %zu (missed 0 required: %zu, occupied %zu), outside %zu (missed %zu)\n",
              inside, missed_inside, occupied_inside, outside, missed_outside);
}

TEST_F(OctreeSim, BehindObjectsIsUnknown) {
  sim::SceneRenderer sr(*renderer_, *scene_);
  const auto views = test::simulate_octree_views(sr, *scene_, 1, 0.9, 0.0, 12);
  const auto& v = views.front();
  OctreeBuilder b(OctreeParams{}, LocalitySphere{scene_->target().T_world_object.translation(), 0.4});
  b.add_view(v.view);
  const Octree t = b.build();
  // Along rays through object pixels, points 3 cm past the measured surface, still above the
  // table top, are behind the object: unknown, never empty.
  const auto& cam = v.view.camera;
  std::size_t tested = 0, unknown = 0;
  for (int y = 0; y < cam.height; y += 7) {
    for (int x = 0; x < cam.width; x += 7) {
      const std::uint32_t label = v.frame.labels.at(x, y);
      const float z = v.frame.true_depth.at(x, y);
      if (label < sim::kFirstObjectLabel || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = v.view.T_world_camera * cam.back_project(x, y, z + 0.03);
      if (p.z() < scene_->table_height_m + 0.01) continue;
      ++tested;
      const CellState s = t.state_at(p);
      EXPECT_NE(s, CellState::empty) << x << "," << y;
      unknown += s == CellState::unknown ? 1 : 0;
    }
  }
  ASSERT_GT(tested, 100u);
  EXPECT_GT(unknown, tested * 8 / 10);
}

}  // namespace
}  // namespace wsm::octree

#include "wsm/octree/locality.h"

namespace wsm::octree {
namespace {

TEST(OctreeLocality, RadiusFromTheObstaclesAround) {
  const Eigen::Vector3d c(0.1, 0.2, 0.8);
  std::vector<Eigen::Vector3f> pts;
  // The target's own points (within 6 cm) do not count; neighbours at 0.2 m and 0.3 m do.
  for (int i = 0; i < 100; ++i) pts.push_back((c + Eigen::Vector3d(0.03, 0, 0)).cast<float>());
  for (int i = 0; i < 50; ++i) pts.push_back((c + Eigen::Vector3d(0.2, 0, 0)).cast<float>());
  for (int i = 0; i < 50; ++i) pts.push_back((c + Eigen::Vector3d(0, 0.3, 0)).cast<float>());
  pts.push_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const LocalitySphere s = estimate_locality_sphere(c, pts);
  EXPECT_NEAR(s.radius_m, 0.2 + 0.15, 1e-6);  // the median neighbour distance plus the clearance
  EXPECT_EQ(estimate_locality_sphere(c, {}).radius_m, 0.25);  // nothing around: the smallest
  std::vector<Eigen::Vector3f> far(10, (c + Eigen::Vector3d(0.55, 0, 0)).cast<float>());
  EXPECT_EQ(estimate_locality_sphere(c, far).radius_m, 0.6);  // clamped
  EXPECT_THROW((void)estimate_locality_sphere(Eigen::Vector3d::Constant(std::nan("")), pts), std::invalid_argument);
  EXPECT_THROW((void)estimate_locality_sphere(c, pts, {.min_radius_m = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::octree
