// SPDX-License-Identifier: BSD-3-Clause
// The collision world against geometry placed by hand: spheres just clear of or just into a
// bounded table slab and a turned box, distances known in closed form, the filters, and the
// octree policy (occupied anywhere, unknown inside the locality sphere only, the target's own
// cells left out) on octrees whose every leaf is chosen.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plan/plan_scenes.h"
#include "support/test_support.h"
#include "wsm/plan/collision_world.h"

namespace wsm::plan {
namespace {

using Eigen::Vector3d;
using test::sphere_at;

constexpr double kTableZ = 0.74;

// The table: the square [−0.5, 0.5]² at z = 0.74; a 10 × 20 × 30 cm box standing on it at
// (0.3, 0.2), turned by 30° about z.
const core::Pose kBoxPose = test::pose_at(Vector3d(0.3, 0.2, kTableZ + 0.15), M_PI / 6);
const Vector3d kBoxSize(0.1, 0.2, 0.3);

scene::WorkspaceModel table_and_box() {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", test::table_plane(kTableZ, -0.5, 0.5, -0.5, 0.5)});
  m.objects.push_back(test::box_object(7, "box", kBoxSize, kBoxPose));
  return m;
}

const octree::LocalitySphere kSphere{Vector3d(0, 0, 1), 0.4};

TEST(CollisionWorld, TableSlab) {
  const scene::WorkspaceModel m = table_and_box();
  const CollisionWorld w(m, -1, kSphere);
  EXPECT_EQ(w.size().planes, 1u);
  EXPECT_EQ(w.size().objects, 1u);
  EXPECT_EQ(w.size().cells, 0u);
  EXPECT_EQ(w.target_index(), -1);

  // 1 cm above the top: free.
  EXPECT_FALSE(w.collides(*sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.06)), {}));
  // 1 cm into the top: the table.
  WorldContact c;
  EXPECT_TRUE(w.collides(*sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.04)), {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::plane);
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(c.name, "table");
  // Wholly inside the 3 cm slab (z from 0.71 to 0.74): solid, not a surface.
  EXPECT_TRUE(w.collides(*sphere_at(0.005, Vector3d(0.1, -0.2, kTableZ - 0.015)), {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::plane);
  // 5 mm below the slab's underside, and 5 cm beside its edge at x = 0.5: free.
  EXPECT_FALSE(w.collides(*sphere_at(0.005, Vector3d(0.1, -0.2, kTableZ - 0.04)), {}));
  EXPECT_FALSE(w.collides(*sphere_at(0.05, Vector3d(0.6, 0, kTableZ)), {}));
  // Into the edge by 1 cm.
  EXPECT_TRUE(w.collides(*sphere_at(0.05, Vector3d(0.54, 0, kTableZ - 0.01)), {}));

  // Thicker slab: 5 mm below a 3 cm slab is inside a 5 cm one.
  WorldParams thick;
  thick.plane_thickness_m = 0.05;
  const CollisionWorld w5(m, -1, kSphere, thick);
  EXPECT_TRUE(w5.collides(*sphere_at(0.005, Vector3d(0.1, -0.2, kTableZ - 0.04)), {}));
}

TEST(CollisionWorld, TurnedBox) {
  const scene::WorkspaceModel m = table_and_box();
  const CollisionWorld w(m, -1, kSphere);
  // Points in the box frame 1 cm outside its +x face (half width 0.05), and inside it.
  const Vector3d outside = kBoxPose * Vector3d(0.06, 0.03, 0.05);
  const Vector3d centre_top = kBoxPose * Vector3d(0, 0, 0.1);
  WorldContact c;
  EXPECT_TRUE(w.collides(*sphere_at(0.02, outside), {}, &c));  // reaches 1 cm into the box
  EXPECT_EQ(c.kind, WorldContact::Kind::object);
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(c.name, "object 7 (box)");
  EXPECT_FALSE(w.collides(*sphere_at(0.008, outside), {}, &c));  // 2 mm short
  EXPECT_EQ(c.kind, WorldContact::Kind::none);
  // Crossing the top face (z = 0.15 in the box frame).
  EXPECT_TRUE(w.collides(*sphere_at(0.06, centre_top), {}));
  // Along the box's +y face (half depth 0.1), 3 cm out: the distance is 3 cm less the radius.
  const Vector3d beside = kBoxPose * Vector3d(0.0, 0.13, 0.0);
  EXPECT_NEAR(w.distance(*sphere_at(0.01, beside), {}), 0.02, 1e-3);
}

// Objects' meshes are surfaces to FCL: a sphere wholly inside one touches no triangle, so
// collides() is false there; inside_object() is the test that sees it (the arm's checks call it
// for every shape's centre), and says which object, while a point outside is not inside.
TEST(CollisionWorld, PointWhollyInsideAnObjectIsInside) {
  const scene::WorkspaceModel m = table_and_box();
  const CollisionWorld w(m, -1, kSphere);
  const Vector3d centre = kBoxPose * Vector3d(0, 0, 0.1);  // 4 cm from every face
  EXPECT_FALSE(w.collides(*sphere_at(0.01, centre), {}));
  WorldContact c;
  EXPECT_TRUE(w.inside_object(centre, {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::object);
  EXPECT_EQ(c.index, 0);
  EXPECT_FALSE(w.inside_object(kBoxPose * Vector3d(0, 0.13, 0.1), {}));
  EXPECT_FALSE(w.inside_object(Vector3d(5, 5, 5), {}));
}

TEST(CollisionWorld, UnnamedPlaneIsNamedByIndex) {
  scene::WorkspaceModel m = table_and_box();
  m.planes.push_back({"", test::table_plane(0.2, 2, 3, 2, 3)});
  const CollisionWorld w(m, -1, kSphere);
  WorldContact c;
  EXPECT_TRUE(w.collides(*sphere_at(0.05, Vector3d(2.5, 2.5, 0.2)), {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::plane);
  EXPECT_EQ(c.index, 1);
  EXPECT_EQ(c.name, "plane 1");
}

TEST(CollisionWorld, DistanceToTheTable) {
  const scene::WorkspaceModel m = table_and_box();
  const CollisionWorld w(m, -1, kSphere);
  // r = 0.05 at 0.2 above the top, far from the box (its nearest corner is ≥ 0.5 m away):
  // 0.2 − 0.05.
  const auto s = sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.2));
  EXPECT_NEAR(w.distance(*s, {}), 0.15, 1e-3);
  // Asked to stop below 0.5 m, it may stop at the first obstacle nearer than that.
  EXPECT_LE(w.distance(*s, {}, 0.5), 0.5);
  // Touching: ≤ 0.
  EXPECT_LE(w.distance(*sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.03)), {}), 0.0);
  // Above the top but beside the table (its edge at x = 0.5): a lower bound on the true
  // distance, √(0.3² + 0.1²) − 0.05 to the slab's top edge, positive.
  const double beside = w.distance(*sphere_at(0.05, Vector3d(0.8, 0, kTableZ + 0.1)), {});
  EXPECT_GT(beside, 0.0);
  EXPECT_LE(beside, std::hypot(0.3, 0.1) - 0.05 + 1e-9);
  // Below the slab (its underside at 0.71), 0.1 under it: exact.
  EXPECT_NEAR(w.distance(*sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ - 0.03 - 0.15)), {}), 0.1, 1e-3);
  // Without the planes, the box is what is nearest: more than 0.15 away.
  EXPECT_GT(w.distance(*s, {true, false}), 0.4);
  // An empty world: +inf.
  const CollisionWorld empty(scene::WorkspaceModel{}, -1, kSphere);
  EXPECT_EQ(empty.distance(*s, {}), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(empty.collides(*s, {}));
}

TEST(CollisionWorld, FiltersLeaveOutTheTargetOrThePlanes) {
  const scene::WorkspaceModel m = table_and_box();
  const CollisionWorld w(m, 0, kSphere);  // the box is the target
  EXPECT_EQ(w.target_index(), 0);
  EXPECT_EQ(w.size().objects, 0u);  // the target is kept apart
  const auto in_box = sphere_at(0.02, kBoxPose * Vector3d(0.06, 0.03, 0.05));
  const auto in_table = sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.04));
  WorldContact c;
  EXPECT_TRUE(w.collides(*in_box, {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::object);
  EXPECT_EQ(c.index, 0);
  EXPECT_FALSE(w.collides(*in_box, {.target = false, .planes = true}));
  EXPECT_TRUE(w.collides(*in_table, {.target = false, .planes = true}));
  EXPECT_FALSE(w.collides(*in_table, {.target = true, .planes = false}));
  EXPECT_TRUE(w.collides(*in_box, {.target = true, .planes = false}));

  // Distances: without the target and the planes nothing is left.
  const auto above = sphere_at(0.05, Vector3d(-0.3, -0.3, kTableZ + 0.2));
  EXPECT_NEAR(w.distance(*above, {.target = false, .planes = true}), 0.15, 1e-3);
  EXPECT_EQ(w.distance(*above, {.target = false, .planes = false}), std::numeric_limits<double>::infinity());
  EXPECT_LE(w.distance(*in_box, {}), 0.0);
  EXPECT_GT(w.distance(*in_box, {.target = false, .planes = true}), 0.0);
}

// Cells of 2 cm (res 0.02, finest depth), empty space around them. The sphere is centred at
// (0, 0, 1) with radius 0.4.
constexpr double kRes = 0.02;
// Points at cell centres (odd hundredths), away from the cells' faces.
const Vector3d kUnknownIn(0.11, 0.01, 1.01), kUnknownOut(0.81, 0.01, 1.01);
const Vector3d kOccupiedIn(-0.11, 0.01, 1.01), kOccupiedOut(-0.81, 0.01, 1.01);

scene::WorkspaceModel model_with_cells() {
  using octree::CellState;
  scene::WorkspaceModel m;
  m.obstacles = test::tree_with_cells(kRes, CellState::empty,
                                      {{kUnknownIn, 16, CellState::unknown},
                                       {kUnknownOut, 16, CellState::unknown},
                                       {kOccupiedIn, 16, CellState::occupied},
                                       {kOccupiedOut, 16, CellState::occupied}});
  return m;
}

// A sphere of 4 mm at the centre of the leaf holding p.
std::unique_ptr<fcl::CollisionObjectd> in_cell(const octree::Octree& t, const Vector3d& p) {
  const auto c = t.cell_at(p);
  EXPECT_TRUE(c.has_value());
  return sphere_at(0.004, c ? c->centre : p);
}

TEST(CollisionWorld, HandMadeTreeIsAsSpecified) {
  // The helper's tree, read back through the octree's own queries.
  const scene::WorkspaceModel m = model_with_cells();
  const octree::Octree& t = *m.obstacles;
  EXPECT_EQ(t.state_at(kUnknownIn), octree::CellState::unknown);
  EXPECT_EQ(t.state_at(kOccupiedOut), octree::CellState::occupied);
  EXPECT_EQ(t.state_at(Vector3d(0, 0, 1)), octree::CellState::empty);
  EXPECT_EQ(t.counts().occupied, 2u);
  EXPECT_EQ(t.counts().unknown, 2u);
  const auto c = t.cell_at(kUnknownIn);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->size_m, kRes, 1e-12);
  EXPECT_NEAR((c->centre - Vector3d(0.11, 0.01, 1.01)).norm(), 0, 1e-9);
}

TEST(CollisionWorld, OctreePolicy) {
  const scene::WorkspaceModel m = model_with_cells();
  const octree::Octree& t = *m.obstacles;
  WorldParams unknown_blocks;  // default: unknown_is_obstacle
  const CollisionWorld w(m, -1, kSphere, unknown_blocks);
  EXPECT_EQ(w.size().cells, 3u);  // both occupied, the unknown one in the sphere
  EXPECT_EQ(w.size().cell_boxes, 3u);
  WorldContact c;
  EXPECT_TRUE(w.collides(*in_cell(t, kUnknownIn), {}, &c));
  EXPECT_EQ(c.kind, WorldContact::Kind::cell);
  EXPECT_EQ(c.name.rfind("octree cell at (0.11, 0.01, 1.01)", 0), 0u) << c.name;
  EXPECT_FALSE(w.collides(*in_cell(t, kUnknownOut), {}));
  EXPECT_TRUE(w.collides(*in_cell(t, kOccupiedIn), {}));
  EXPECT_TRUE(w.collides(*in_cell(t, kOccupiedOut), {}));
  // Empty space beside a cell: free; the distance from a cell's face is known.
  EXPECT_FALSE(w.collides(*sphere_at(0.004, Vector3d(0, 0, 1)), {}));
  // The occupied cell inside spans x in [−0.12, −0.10]: a sphere at x = −0.05 is 5 cm off.
  EXPECT_NEAR(w.distance(*sphere_at(0.01, Vector3d(-0.05, 0.01, 1.01)), {}), 0.04, 1e-3);
  // Cells are not planes: a filter without planes still sees them.
  EXPECT_TRUE(w.collides(*in_cell(t, kOccupiedOut), {.target = true, .planes = false}));

  WorldParams unknown_free;
  unknown_free.unknown_is_obstacle = false;
  const CollisionWorld w2(m, -1, kSphere, unknown_free);
  EXPECT_EQ(w2.size().cells, 2u);
  EXPECT_FALSE(w2.collides(*in_cell(t, kUnknownIn), {}));
  EXPECT_FALSE(w2.collides(*in_cell(t, kUnknownOut), {}));
  EXPECT_TRUE(w2.collides(*in_cell(t, kOccupiedIn), {}));
  EXPECT_TRUE(w2.collides(*in_cell(t, kOccupiedOut), {}));

  // A sphere big enough to hold every cell: every unknown one blocks.
  const CollisionWorld w3(m, -1, octree::LocalitySphere{Vector3d(0, 0, 1), 2.0});
  EXPECT_EQ(w3.size().cells, 4u);
  EXPECT_TRUE(w3.collides(*in_cell(t, kUnknownOut), {}));
}

TEST(CollisionWorld, TargetsOwnCellsAreNotObstacles) {
  using octree::CellState;
  // A 6 cm target box centred at (0.05, 0.05, 1.05) (a 2 cm cell's centre), one occupied and
  // one unknown 2 cm cell wholly inside it (its own points, its hidden inside), and an
  // occupied cell 10 cm off (an obstacle).
  const Vector3d centre(0.05, 0.05, 1.05);
  scene::WorkspaceModel m;
  m.objects.push_back(test::box_object(1, "target", Vector3d::Constant(0.06), test::pose_at(centre)));
  const Vector3d own_occupied = centre + Vector3d(0.02, 0.02, 0.02);    // cell [0.06, 0.08]³ (+ 1 m in z)
  const Vector3d own_unknown = centre + Vector3d(-0.02, -0.02, -0.02);  // cell [0.02, 0.04]³
  const Vector3d other = centre + Vector3d(0.14, 0, 0);                  // x in [0.18, 0.20]
  m.obstacles = test::tree_with_cells(kRes, CellState::empty,
                                      {{own_occupied, 16, CellState::occupied},
                                       {own_unknown, 16, CellState::unknown},
                                       {other, 16, CellState::occupied}});
  const octree::Octree& t = *m.obstacles;

  const CollisionWorld with_target(m, 0, kSphere);
  EXPECT_EQ(with_target.size().cells, 1u);
  EXPECT_EQ(with_target.size().objects, 0u);
  // Without the target's mesh, nothing of it is left inside its box.
  EXPECT_FALSE(with_target.collides(*in_cell(t, own_occupied), {.target = false, .planes = true}));
  EXPECT_FALSE(with_target.collides(*in_cell(t, own_unknown), {.target = false, .planes = true}));
  EXPECT_TRUE(with_target.collides(*in_cell(t, other), {.target = false, .planes = true}));

  // No target: every cell counts, and the box is an ordinary object.
  const CollisionWorld no_target(m, -1, kSphere);
  EXPECT_EQ(no_target.size().cells, 3u);
  EXPECT_EQ(no_target.size().objects, 1u);

  // A cell just outside the box's +x face (x = 0.08): the cell [0.08, 0.10] is wholly
  // inside the box grown by a margin ≥ 2 cm only.
  const Vector3d ledge = centre + Vector3d(0.04, 0, 0);
  m.obstacles = test::tree_with_cells(kRes, CellState::empty, {{ledge, 16, CellState::occupied}});
  EXPECT_EQ(CollisionWorld(m, 0, kSphere).size().cells, 1u);  // grown by 1.5 cm: sticks out
  WorldParams wide;
  wide.target_margin_m = 0.025;
  EXPECT_EQ(CollisionWorld(m, 0, kSphere, wide).size().cells, 0u);
  // The same cell unknown: the unknown margin (3 cm by default) holds it.
  m.obstacles = test::tree_with_cells(kRes, CellState::empty, {{ledge, 16, CellState::unknown}});
  EXPECT_EQ(CollisionWorld(m, 0, kSphere).size().cells, 0u);
  WorldParams narrow;
  narrow.target_unknown_margin_m = 0.01;
  EXPECT_EQ(CollisionWorld(m, 0, kSphere, narrow).size().cells, 1u);
}

TEST(CollisionWorld, LeafStraddlingTheTargetIsSplit) {
  using octree::CellState;
  // One 16 cm occupied leaf (depth 13: [0, 0.16] × [0, 0.16] × [0.96, 1.12]) with a 6 cm
  // target in one corner: the part outside the target's grown box is an obstacle, the part
  // inside is not.
  scene::WorkspaceModel m;
  const Vector3d centre(0.04, 0.04, 1.0);
  m.objects.push_back(test::box_object(1, "target", Vector3d::Constant(0.06), test::pose_at(centre)));
  m.obstacles = test::tree_with_cells(kRes, CellState::empty, {{Vector3d(0.08, 0.08, 1.04), 13, CellState::occupied}});
  const auto leaf = m.obstacles->cell_at(Vector3d(0.08, 0.08, 1.04));
  ASSERT_TRUE(leaf);
  ASSERT_NEAR(leaf->size_m, 0.16, 1e-12);
  ASSERT_NEAR((leaf->centre - Vector3d(0.08, 0.08, 1.04)).norm(), 0, 1e-12);

  const CollisionWorld w(m, 0, kSphere);
  EXPECT_EQ(w.size().cells, 1u);
  EXPECT_GT(w.size().cell_boxes, 1u);
  const WorldFilter no_target{.target = false, .planes = true};
  // The far corner of the leaf: an obstacle.
  EXPECT_TRUE(w.collides(*sphere_at(0.005, Vector3d(0.14, 0.14, 1.10)), no_target));
  // Inside the target's box (its grown box spans [0.01 − 0.015, 0.07 + 0.015] on x and y):
  // not an obstacle.
  EXPECT_FALSE(w.collides(*sphere_at(0.005, centre), no_target));
  EXPECT_FALSE(w.collides(*sphere_at(0.005, centre + Vector3d(0.02, 0.02, 0.02)), no_target));
  // Below the leaf (z < 0.96), outside it: free.
  EXPECT_FALSE(w.collides(*sphere_at(0.005, Vector3d(0.14, 0.14, 0.95)), no_target));
}

TEST(CollisionWorld, BadInputsThrowWithAMessage) {
  scene::WorkspaceModel m = table_and_box();
  EXPECT_THROW_WITH(CollisionWorld(m, 1, kSphere), std::invalid_argument, "target_index=1");
  EXPECT_THROW_WITH(CollisionWorld(m, -2, kSphere), std::invalid_argument, "target_index=-2");
  WorldParams p;
  p.plane_thickness_m = -0.01;
  EXPECT_THROW_WITH(CollisionWorld(m, -1, kSphere, p), std::invalid_argument, "plane_thickness_m");
  p = {};
  p.target_margin_m = std::nan("");
  EXPECT_THROW_WITH(CollisionWorld(m, -1, kSphere, p), std::invalid_argument, "target_margin_m");
  p = {};
  p.unbounded_plane_half_size_m = 0;
  EXPECT_THROW_WITH(CollisionWorld(m, -1, kSphere, p), std::invalid_argument, "unbounded_plane_half_size_m");
  EXPECT_THROW(CollisionWorld(m, -1, octree::LocalitySphere{Vector3d::Zero(), 0.0}), std::invalid_argument);

  scene::WorkspaceModel nan_pose = m;
  nan_pose.objects[0].T_world_object.translation().x() = std::nan("");
  EXPECT_THROW_WITH(CollisionWorld(nan_pose, -1, kSphere), std::invalid_argument, "object 7 (box)");
  scene::WorkspaceModel sheared = m;
  sheared.objects[0].T_world_object.linear()(0, 1) += 0.2;
  EXPECT_THROW_WITH(CollisionWorld(sheared, -1, kSphere), std::invalid_argument, "not rigid");
  // The target's pose is checked as well.
  EXPECT_THROW_WITH(CollisionWorld(nan_pose, 0, kSphere), std::invalid_argument, "not rigid");

  scene::WorkspaceModel bad_mesh = m;
  bad_mesh.objects[0].mesh.triangles.push_back({0, 1, 999});
  EXPECT_THROW(CollisionWorld(bad_mesh, -1, kSphere), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::plan
