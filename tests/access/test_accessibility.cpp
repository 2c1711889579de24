// SPDX-License-Identifier: BSD-3-Clause
// Accessibility by visibility tests (seed 000 §4) on scenes with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wsm/access/accessibility.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::access {
namespace {

using Eigen::Vector3d;

core::Mesh box_on_floor(const Vector3d& size) {  // object frame: standing on z = 0
  core::Mesh m = core::make_box(size);
  for (auto& v : m.vertices) v.z() += static_cast<float>(0.5 * size.z());
  return m;
}

core::Plane table_plane() {
  core::Plane p = core::Plane::from_point_normal(Vector3d::Zero(), Vector3d::UnitZ());
  p.has_bounds = true;
  p.bounds.hull = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  p.bounds.half_extents_m = {0.5, 0.5};
  p.bounds.area_m2 = 1;
  return p;
}

scene::ModelObject object(int id, const core::Mesh& mesh, const Vector3d& at) {
  scene::ModelObject o;
  o.id = id;
  o.name = "object_" + std::to_string(id);
  o.mesh = mesh;
  o.T_world_object = core::Pose::Identity();
  o.T_world_object.translation() = at;
  return o;
}

// A 6 × 6 × 15 cm box (fits the 8 cm jaws across either side) at the origin, reached along ±x.
scene::WorkspaceModel box_scene() {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", table_plane()});
  scene::ModelObject t = object(1, box_on_floor({0.06, 0.06, 0.15}), Vector3d::Zero());
  t.target = true;
  t.access = {{{1, 0, 0}, 1.0}, {{-1, 0, 0}, 1.0}};
  m.objects.push_back(t);
  return m;
}

// A wall 2 cm thick, 40 cm wide, 40 cm tall, its face toward the box at x = face_x.
scene::ModelObject wall(int id, double face_x) {
  return object(id, box_on_floor({0.02, 0.4, 0.4}), Vector3d(face_x + 0.01, 0, 0));
}

const DirectionResult& along(const AccessResult& r, const Vector3d& d) {
  for (const DirectionResult& x : r.directions) {
    if ((x.direction_world - d).norm() < 1e-9) return x;
  }
  throw std::runtime_error("direction not analysed");
}

int grasps_along(const AccessResult& r, const Vector3d& d) {
  int n = 0;
  for (const GraspCandidate& g : r.grasps) n += (r.directions[static_cast<std::size_t>(g.direction)].direction_world - d).norm() < 1e-9;
  return n;
}

class Access : public ::testing::Test {
 protected:
  render::Renderer renderer;
};

TEST_F(Access, WallOnOneSideBlocksThatSideOnly) {
  scene::WorkspaceModel m = box_scene();
  m.objects.push_back(wall(2, 0.05));  // 2 cm from the box's +x face: no room for a finger
  const AccessResult r = analyze_access(renderer, m, 0);
  ASSERT_EQ(r.directions.size(), 2u);
  const DirectionResult& px = along(r, Vector3d::UnitX());
  const DirectionResult& nx = along(r, -Vector3d::UnitX());
  EXPECT_FALSE(px.accessible);
  EXPECT_LT(px.visible_px, px.target_px / 10);  // the wall hides nearly all of it
  EXPECT_TRUE(nx.accessible);
  EXPECT_GT(nx.target_px, 0u);
  EXPECT_EQ(nx.visible_px, nx.target_px);
  EXPECT_EQ(grasps_along(r, Vector3d::UnitX()), 0);
  EXPECT_GT(grasps_along(r, -Vector3d::UnitX()), 0);
  EXPECT_TRUE(r.status.ok()) << r.status.detail;

  // The box seen along x covers 6 × 15 cm less the contact row at the table: about
  // 30 × 75 px at 2 mm, plus the line pass's boundary offset.
  EXPECT_GT(nx.target_px, 30u * 70u);
  EXPECT_LT(nx.target_px, 34u * 78u);

  // Moved out of the way (beyond the locality sphere), the wall blocks nothing.
  m.objects[1] = wall(2, 0.9);
  const AccessResult r2 = analyze_access(renderer, m, 0);
  EXPECT_TRUE(along(r2, Vector3d::UnitX()).accessible);
  EXPECT_TRUE(along(r2, -Vector3d::UnitX()).accessible);
  EXPECT_GT(grasps_along(r2, Vector3d::UnitX()), 0);
}

TEST_F(Access, FullGraspGeometry) {
  const scene::WorkspaceModel m = box_scene();
  AccessParams p;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_FALSE(r.grasps.empty());
  const double R = r.locality.radius_m;
  EXPECT_GE(R, p.locality.min_radius_m);
  const double hand_half = 0.5 * std::max(p.gripper.palm_width_m, p.gripper.wrist_size_m);
  int full = 0;
  for (const GraspCandidate& g : r.grasps) {
    const Vector3d d = r.directions[static_cast<std::size_t>(g.direction)].direction_world;
    const double z = g.T_world_grasp.translation().z();
    // Nothing around but the table: a sample whose hand clears the table reaches the full
    // depth, the fingers' whole length less the palm's clearance; a lower one would push the
    // wrist into the table and stops short or is not offered. The jaws close across y
    // (along z the box is too tall).
    if (z - hand_half < -0.003) {
      EXPECT_LT(g.gripper_visible_px, g.gripper_px) << "z " << z;
      continue;
    }
    if (z - hand_half < p.clearance_m + 0.003) continue;  // within a pixel of the table
    ++full;
    EXPECT_EQ(g.gripper_visible_px, g.gripper_px) << "z " << z;
    EXPECT_NEAR(g.go, 1.0, 1e-9);
    EXPECT_NEAR(g.overlap_m, p.gripper.finger_length_m - p.clearance_m, 1e-6);
    const Eigen::Matrix3d Rg = g.T_world_grasp.linear();
    EXPECT_NEAR(Rg.col(2).dot(-d), 1.0, 1e-9);  // approach into the object
    EXPECT_NEAR(std::abs(Rg.col(1).y()), 1.0, 1e-9);
    // Fingertips 4.5 cm past the face at x = ±3 cm, centred on the box across y.
    const Vector3d tip = g.T_world_grasp.translation();
    EXPECT_NEAR(tip.dot(d), 0.03 - 0.045, 0.0025);
    EXPECT_NEAR(tip.y(), 0.0, 0.0025);
    EXPECT_GT(tip.z(), 0.0);
    EXPECT_LT(tip.z(), 0.15);
    // Access pose: the same hand on the line, on the sphere's surface; removal retraces it.
    EXPECT_NEAR((g.T_world_access.translation() - r.locality.centre).norm(), R, 1e-9);
    EXPECT_NEAR((g.T_world_access.translation() - tip).normalized().dot(d), 1.0, 1e-9);
    EXPECT_TRUE(g.T_world_access.linear().isApprox(Rg));
    EXPECT_TRUE(g.T_world_removal.isApprox(g.T_world_access));
    EXPECT_NEAR(g.opening_m, 0.06 + 2 * p.clearance_m, 2 * 0.002 + 1e-9);
  }
  EXPECT_GE(full, 12);  // of 2 directions × 10 samples over 15 cm of height
}

TEST_F(Access, ATableReachingPastTheSphereStillStopsTheHand) {
  // A 3 × 3 m table (bounded, or unbounded): seen from the side, its slab is cut by the view's
  // near plane and shows no face there; the hand must still not go below its top.
  for (const bool bounded : {true, false}) {
    for (const bool line_pass : {true, false}) {
      scene::WorkspaceModel m = box_scene();
      core::Plane& t = m.planes[0].plane;
      t.has_bounds = bounded;
      t.bounds.hull = {{-1.5, -1.5, 0}, {1.5, -1.5, 0}, {1.5, 1.5, 0}, {-1.5, 1.5, 0}};
      AccessParams p;
      p.line_pass = line_pass;
      const AccessResult r = analyze_access(renderer, m, 0, p);
      ASSERT_FALSE(r.grasps.empty());
      const double hand_half = 0.5 * std::max(p.gripper.palm_width_m, p.gripper.wrist_size_m);
      for (const GraspCandidate& g : r.grasps) {
        EXPECT_GT(g.T_world_grasp.translation().z() - hand_half, -0.003)
            << "bounded " << bounded << " line pass " << line_pass;
      }
    }
  }
}

TEST_F(Access, ThinPoleBetweenPixelCentresFoundOnlyWithTheLinePass) {
  scene::WorkspaceModel m = box_scene();
  // A vertical pole 0.8 mm thick, 10 cm in front of the −x face, on the view's axis: the
  // image is centred on the box, so the pole lies on a pixel corner and misses every pixel
  // centre (they are 1 mm to either side at 2 mm pixels).
  core::Mesh pole = core::make_cylinder(0.0004, 0.3, 8);
  m.objects.push_back(object(2, pole, Vector3d(-0.13, 0, 0)));
  AccessParams p;
  p.line_pass = false;
  const AccessResult without = analyze_access(renderer, m, 0, p);
  EXPECT_TRUE(along(without, -Vector3d::UnitX()).accessible) << "the pole should be missed without the line pass";
  p.line_pass = true;
  const AccessResult with = analyze_access(renderer, m, 0, p);
  const DirectionResult& nx = along(with, -Vector3d::UnitX());
  EXPECT_FALSE(nx.accessible);
  EXPECT_LT(nx.visible_px, nx.target_px);
  EXPECT_TRUE(along(with, Vector3d::UnitX()).accessible);
}

TEST_F(Access, NeighbourBlocksLowSamplesOnly) {
  scene::WorkspaceModel m = box_scene();
  // Two low posts beside the approach from −x, outside the box's silhouette (|y| ≥ 4.5 cm),
  // 5 cm tall: the jaws and the palm hit them low down, not higher up.
  const core::Mesh post = box_on_floor({0.06, 0.02, 0.05});
  m.objects.push_back(object(2, post, Vector3d(-0.09, 0.055, 0)));
  m.objects.push_back(object(3, post, Vector3d(-0.09, -0.055, 0)));
  const AccessResult r = analyze_access(renderer, m, 0);
  const DirectionResult& nx = along(r, -Vector3d::UnitX());
  EXPECT_TRUE(nx.accessible);
  AccessParams p;
  const double palm_half = 0.5 * p.gripper.palm_width_m, wrist_half = 0.5 * p.gripper.wrist_size_m;
  int along_nx = 0;
  for (const GraspCandidate& g : r.grasps) {
    if (r.directions[static_cast<std::size_t>(g.direction)].direction_world.x() > -0.5) continue;
    ++along_nx;
    // Every grasp found keeps the hand above the posts (5 cm + clearance).
    EXPECT_GT(g.T_world_grasp.translation().z() - std::max(palm_half, wrist_half), 0.05 - 0.003);
  }
  // 10 samples over 15 cm: the lower ones (hand below 5.5 cm + half the wrist) fail.
  EXPECT_GT(along_nx, 0);
  EXPECT_LT(along_nx, 10);
  // The far side is untouched: as many grasps as without the posts.
  EXPECT_EQ(grasps_along(r, Vector3d::UnitX()), grasps_along(analyze_access(renderer, box_scene(), 0), Vector3d::UnitX()));
}

TEST_F(Access, PartialAccessStopsShortAndScoresLower) {
  scene::WorkspaceModel m = box_scene();
  // Posts beside the box's back half (x from 0 to 6 cm), 6 cm tall: low grasps from −x slide
  // along the front half and stop at the posts (seed 000 Fig. 14); high grasps go full depth.
  const core::Mesh post = box_on_floor({0.06, 0.03, 0.06});
  m.objects.push_back(object(2, post, Vector3d(0.03, 0.06, 0)));
  m.objects.push_back(object(3, post, Vector3d(0.03, -0.06, 0)));
  const AccessResult r = analyze_access(renderer, m, 0);
  // Among the partial grasps, those held back by the posts alone (not also by the table, low
  // down) stop with the fingertips a clearance before the posts at x = 0: 2.5 cm past the face.
  double partial_go = -1, full_go = -1, partial_overlap = -1;
  for (const GraspCandidate& g : r.grasps) {
    if (r.directions[static_cast<std::size_t>(g.direction)].direction_world.x() > -0.5) continue;
    if (g.gripper_visible_px < g.gripper_px) {
      EXPECT_GT(g.shortfall_m, 0.0);
      EXPECT_LE(g.overlap_m, 0.025 + 0.003);
      if (g.overlap_m > partial_overlap) {
        partial_overlap = g.overlap_m;
        partial_go = g.go;
      }
    } else {
      full_go = g.go;
    }
  }
  EXPECT_NEAR(partial_overlap, 0.03 - 0.005, 0.003);
  ASSERT_GE(partial_go, 0) << "no partial grasp found";
  ASSERT_GE(full_go, 0) << "no full grasp found";
  EXPECT_LT(partial_go, full_go);
  EXPECT_NEAR(full_go, 1.0, 1e-9);
  EXPECT_NEAR(partial_go, 0.025 / 0.045, 0.07);
}

TEST_F(Access, UnknownSpaceBlocksUnlessAllowed) {
  scene::WorkspaceModel m = box_scene();
  m.obstacles.emplace(0.01, octree::CellState::unknown);  // nothing observed yet
  AccessParams p;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  EXPECT_FALSE(along(r, Vector3d::UnitX()).accessible);
  EXPECT_FALSE(along(r, -Vector3d::UnitX()).accessible);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.status.code, core::StatusCode::not_found);
  EXPECT_EQ(r.obstacle_cells, 1u);
  p.unknown_is_obstacle = false;
  const AccessResult r2 = analyze_access(renderer, m, 0, p);
  EXPECT_TRUE(along(r2, Vector3d::UnitX()).accessible);
  EXPECT_TRUE(along(r2, -Vector3d::UnitX()).accessible);
  EXPECT_EQ(r2.obstacle_cells, 0u);
}

TEST_F(Access, RankingFollowsEquationOneAndRepeats) {
  scene::WorkspaceModel m = box_scene();
  m.objects[0].access = {{{1, 0, 0}, 0.3}, {{-1, 0, 0}, 0.9}, {{0, 0, 1}, 0.6}};
  m.objects[0].mesh = box_on_floor({0.06, 0.06, 0.08});
  const core::Mesh post = box_on_floor({0.06, 0.03, 0.03});  // partial access from +x, low down
  m.objects.push_back(object(2, post, Vector3d(-0.01, 0.065, 0)));
  AccessParams p;
  p.k_o = 0.7;
  p.k_d = 0.3;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_GT(r.grasps.size(), 5u);
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    const GraspCandidate& g = r.grasps[i];
    EXPECT_NEAR(g.ad, r.directions[static_cast<std::size_t>(g.direction)].quality, 1e-12);
    EXPECT_NEAR(g.score, 0.7 * g.go + 0.3 * g.ad, 1e-12);
    if (i > 0) {
      EXPECT_GE(r.grasps[i - 1].score, g.score);
    }
  }
  EXPECT_NEAR(r.grasps.front().ad, 0.9, 1e-12);
  const AccessResult again = analyze_access(renderer, m, 0, p);
  ASSERT_EQ(again.grasps.size(), r.grasps.size());
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    EXPECT_EQ(again.grasps[i].score, r.grasps[i].score);
    EXPECT_TRUE(again.grasps[i].T_world_grasp.isApprox(r.grasps[i].T_world_grasp, 0));
  }
  for (std::size_t i = 0; i < r.directions.size(); ++i) {
    EXPECT_EQ(again.directions[i].visible_px, r.directions[i].visible_px);
  }

  // A robot base on the −x side makes −x the front: ad = quality · (1 + cos θ) / 2.
  p.robot_base = Vector3d(-1, 0, 0);
  const AccessResult based = analyze_access(renderer, m, 0, p);
  for (const GraspCandidate& g : based.grasps) {
    const DirectionResult& d = based.directions[static_cast<std::size_t>(g.direction)];
    const Vector3d to_base = (Vector3d(-1, 0, 0) - Vector3d(0, 0, 0.04)).normalized();
    EXPECT_NEAR(g.ad, d.quality * 0.5 * (1 + d.direction_world.dot(to_base)), 1e-9);
  }
}

TEST_F(Access, TopGraspOverTheTable) {
  scene::WorkspaceModel m = box_scene();
  m.objects[0].access = {{{0, 0, 1}, 1.0}};
  const AccessResult r = analyze_access(renderer, m, 0);
  ASSERT_EQ(r.directions.size(), 1u);
  EXPECT_TRUE(r.directions[0].accessible);
  ASSERT_FALSE(r.grasps.empty());
  for (const GraspCandidate& g : r.grasps) {
    // From above, fingertips 4.5 cm below the top at 15 cm, jaws around the 6 cm box.
    EXPECT_NEAR(g.T_world_grasp.translation().z(), 0.15 - 0.045, 0.0025);
    EXPECT_NEAR(g.go, 1.0, 1e-9);
  }
}

TEST_F(Access, ObjectFrameDirectionsFollowThePose) {
  scene::WorkspaceModel m = box_scene();
  m.objects.push_back(wall(2, 0.05));
  // Turn the target by 90° about z: its +x now points along world +y, away from the wall.
  m.objects[0].T_world_object = core::Pose::Identity();
  m.objects[0].T_world_object.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  const AccessResult r = analyze_access(renderer, m, 0);
  EXPECT_TRUE(along(r, Vector3d::UnitY()).accessible);
  EXPECT_TRUE(along(r, -Vector3d::UnitY()).accessible);
}

TEST_F(Access, BadInputs) {
  scene::WorkspaceModel m = box_scene();
  EXPECT_THROW(analyze_access(renderer, m, 1), std::invalid_argument);
  AccessParams p;
  p.pixel_m = 0;
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.pixel_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.clearance_m = 0.06;
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.samples_per_axis = 0;
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.gripper.finger_length_m = -1;
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.robot_base = Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);
  p = {};
  p.gripper_mesh = core::Mesh{};
  EXPECT_THROW(analyze_access(renderer, m, 0, p), std::invalid_argument);

  scene::WorkspaceModel bad = m;
  bad.objects[0].mesh = core::Mesh{};
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);
  bad = m;
  bad.objects[0].T_world_object.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);
  bad = m;
  bad.objects[0].mesh.vertices[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);
  bad = m;
  bad.objects.push_back(wall(2, 0.2));
  bad.objects[1].T_world_object.translation().y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);
  bad = m;
  bad.objects[0].access = {{{0, 0, 0}, 1.0}};
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);
  bad = m;
  bad.locality = octree::LocalitySphere{Vector3d::Zero(), -1};
  EXPECT_THROW(analyze_access(renderer, bad, 0), std::invalid_argument);

  // A target wider than the jaws along every side: visible, but no grasp.
  bad = m;
  bad.objects[0].mesh = box_on_floor({0.2, 0.2, 0.2});
  const AccessResult r = analyze_access(renderer, bad, 0);
  EXPECT_TRUE(r.directions[0].accessible);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.status.code, core::StatusCode::not_found);
  // The renderer stays usable after every throw.
  EXPECT_FALSE(analyze_access(renderer, m, 0).grasps.empty());
}

}  // namespace
}  // namespace wsm::access
