// SPDX-License-Identifier: BSD-3-Clause
// Planned grasps tested at run time (seed 002 §IV-C: the grasp database "searched at run time for
// a grasp the arm can execute without collision") with the visibility tests of seed 000 §4.1, on
// hand-built tables whose answers follow from their geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wsm/access/accessibility.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/grasp/primitive_mesh.h"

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

// The target's pose: turned 30° about z and moved off the origin, so that no world axis lines up
// with its faces.
core::Pose target_pose() {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 6, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Vector3d(0.1, -0.05, 0);
  return T;
}

// A grasp in the object frame from its axes (x across the fingers, y closing, z the approach into
// the object) and its fingertips' midpoint.
recognize::Grasp grasp_at(const Vector3d& x, const Vector3d& y, const Vector3d& z, const Vector3d& tip, double width,
                          double quality) {
  recognize::Grasp g;
  g.T_object_gripper.linear().col(0) = x;
  g.T_object_gripper.linear().col(1) = y;
  g.T_object_gripper.linear().col(2) = z;
  g.T_object_gripper.translation() = tip;
  g.width_m = width;
  g.quality = quality;
  g.epsilon = 0.1 * quality;
  g.volume = 0.01;
  g.force_closure = true;
  g.preshape = "pinch-box-face";
  return g;
}

// The target: 5 (x) × 10 (y) × 15 (z) cm, standing on the table; its jaws close across x (5 cm).
// Three planned grasps, the fingertips a pad (18 mm) inside the face the palm comes from:
//   0: from +y (approach −y) at 9 cm height, quality 0.9;
//   1: from −y (approach +y) at 9 cm height, quality 0.8;
//   2: from the top (approach −z), quality 1.
// At 9 cm the hand's lowest part (the wrist, ±3.5 cm about the fingers' midline) stays 5.5 cm
// above the table.
constexpr double kHalfY = 0.05, kTop = 0.15, kPad = 0.018, kWidth = 0.05;

scene::ModelObject target_box() {
  scene::ModelObject t;
  t.id = 1;
  t.name = "target_box";
  t.mesh = box_on_floor({kWidth, 2 * kHalfY, kTop});
  t.T_world_object = target_pose();
  t.target = true;
  t.known = true;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  t.grasps = {grasp_at(-Z, X, -Y, {0, kHalfY - kPad, 0.09}, kWidth, 0.9),
              grasp_at(Z, X, Y, {0, -kHalfY + kPad, 0.09}, kWidth, 0.8),
              grasp_at(Y, X, -Z, {0, 0, kTop - kPad}, kWidth, 1.0)};
  return t;
}

// A box of `size` standing on the table at `at` in the target's frame.
scene::ModelObject neighbour(int id, const Vector3d& size, const Vector3d& at) {
  scene::ModelObject o;
  o.id = id;
  o.name = "neighbour_" + std::to_string(id);
  o.mesh = box_on_floor(size);
  o.T_world_object = target_pose();
  o.T_world_object.translation() += target_pose().linear() * at;
  o.known = true;
  return o;
}

scene::WorkspaceModel scene_with(const std::vector<scene::ModelObject>& others) {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", table_plane()});
  m.objects.push_back(target_box());
  for (const scene::ModelObject& o : others) m.objects.push_back(o);
  // A fixed sphere: what lies beyond 0.35 m of the target is outside the analysis.
  m.locality = octree::LocalitySphere{target_pose() * Vector3d(0, 0, 0.5 * kTop), 0.35};
  return m;
}

const PlannedGraspResult& record_of(const AccessResult& r, int index) {
  for (const PlannedGraspResult& p : r.planned) {
    if (p.index == index) return p;
  }
  throw std::runtime_error("no record of planned grasp " + std::to_string(index));
}

const GraspCandidate* candidate_of(const AccessResult& r, int index) {
  for (const GraspCandidate& c : r.grasps) {
    if (c.planned && c.planned_index == index) return &c;
  }
  return nullptr;
}

testing::AssertionResult same_pose(const core::Pose& a, const core::Pose& b) {
  const double err = (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
  if (err <= 1e-12) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "poses differ by " << err << ":\n" << a.matrix() << "\nvs\n" << b.matrix();
}

// A candidate at exactly its planned pose, with the planned grasp's figures, its access pose on
// the sphere straight back along its approach, and eq. (1) with ad = 1 (no robot base).
void expect_planned_candidate(const AccessResult& r, const scene::ModelObject& t, int index, const AccessParams& p) {
  const GraspCandidate* c = candidate_of(r, index);
  ASSERT_NE(c, nullptr) << "planned grasp " << index << " did not survive: "
                        << to_string(record_of(r, index).status);
  const recognize::Grasp& g = t.grasps[static_cast<std::size_t>(index)];
  EXPECT_TRUE(same_pose(c->T_world_grasp, t.T_world_object * g.T_object_gripper));
  EXPECT_DOUBLE_EQ(c->go, g.quality);
  EXPECT_DOUBLE_EQ(c->ad, 1.0);
  EXPECT_DOUBLE_EQ(c->score, p.k_o * g.quality + p.k_d * 1.0);
  EXPECT_DOUBLE_EQ(c->epsilon, g.epsilon);
  EXPECT_TRUE(c->force_closure);
  EXPECT_EQ(c->preshape, g.preshape);
  EXPECT_NEAR(c->opening_m, kWidth + 2 * p.clearance_m, 1e-12);
  EXPECT_EQ(c->gripper_visible_px, c->gripper_px);
  // The fingertips a pad past the face (within the line pass's pixel).
  EXPECT_NEAR(c->overlap_m, kPad, p.pixel_m);
  const DirectionResult& dr = r.directions[static_cast<std::size_t>(c->direction)];
  EXPECT_TRUE(dr.planned);
  EXPECT_TRUE(dr.accessible);
  const Vector3d d = -c->T_world_grasp.linear().col(2);
  EXPECT_NEAR(dr.direction_world.dot(d), 1.0, 1e-12);
  const Vector3d out = c->T_world_access.translation() - c->T_world_grasp.translation();
  EXPECT_NEAR(out.normalized().dot(d), 1.0, 1e-9);
  EXPECT_NEAR((c->T_world_access.translation() - r.locality.centre).norm(), r.locality.radius_m, 1e-9);
  EXPECT_TRUE(c->T_world_access.linear().isApprox(c->T_world_grasp.linear(), 1e-12));
  EXPECT_TRUE(same_pose(c->T_world_removal, c->T_world_access));
}

// An unknown cluster (id 7, "cluster_7") modelled by a bounding box of `size` standing on the
// table at the target pose, the target; nothing else on the table.
scene::WorkspaceModel cluster_on_table(const Vector3d& size) {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", table_plane()});
  scene::ModelObject u;
  u.id = 7;
  u.name = "cluster_7";
  grasp::Primitive box;
  box.type = grasp::PrimitiveType::box;
  box.T_frame_primitive.translation() = Vector3d(0, 0, 0.5 * size.z());
  box.size = size;
  u.volume = box;
  u.mesh = grasp::primitive_mesh(box);
  u.T_world_object = target_pose();
  u.target = true;
  m.objects.push_back(u);
  m.locality = octree::LocalitySphere{target_pose() * Vector3d(0, 0, 0.5 * size.z()), 0.35};
  return m;
}

class PlannedAccess : public ::testing::Test {
 protected:
  render::Renderer renderer;
};

TEST_F(PlannedAccess, NeighbourInFrontOfOneSideFiltersTheGraspThroughIt) {
  // A 10 × 4 × 20 cm box 1 cm beyond the target's +y face, wider than the target: seen along +y
  // it hides the target, so grasp 0's line is not free (m < n); the other two are untouched.
  const scene::ModelObject t = target_box();
  const scene::WorkspaceModel m = scene_with({neighbour(2, {0.10, 0.04, 0.20}, {0, kHalfY + 0.01 + 0.02, 0})});
  AccessParams p;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_TRUE(r.status.ok()) << r.status.detail;
  EXPECT_EQ(r.grasp_source, GraspSource::planned);
  ASSERT_EQ(r.planned.size(), 3u);
  EXPECT_EQ(r.directions.size(), 3u);  // three distinct approaches: one view each
  EXPECT_EQ(record_of(r, 0).status, PlannedGraspStatus::not_accessible);
  const DirectionResult& blocked = r.directions[static_cast<std::size_t>(record_of(r, 0).direction)];
  EXPECT_FALSE(blocked.accessible);
  EXPECT_LT(blocked.visible_px, blocked.target_px / 10);
  EXPECT_EQ(record_of(r, 1).status, PlannedGraspStatus::accepted);
  EXPECT_EQ(record_of(r, 2).status, PlannedGraspStatus::accepted);
  EXPECT_EQ(r.planned_count(PlannedGraspStatus::accepted), 2);
  ASSERT_EQ(r.grasps.size(), 2u);
  EXPECT_EQ(candidate_of(r, 0), nullptr);
  expect_planned_candidate(r, t, 1, p);
  expect_planned_candidate(r, t, 2, p);
  // Eq. (1) ranks the top grasp (quality 1) before the −y one (0.8).
  EXPECT_EQ(r.grasps[0].planned_index, 2);
  EXPECT_EQ(r.grasps[1].planned_index, 1);

  // Moved beyond the locality sphere, the neighbour lets grasp 0 through, ranked second.
  const scene::WorkspaceModel far = scene_with({neighbour(2, {0.10, 0.04, 0.20}, {0, 0.6, 0})});
  const AccessResult r2 = analyze_access(renderer, far, 0, p);
  ASSERT_EQ(r2.grasps.size(), 3u);
  EXPECT_EQ(r2.planned_count(PlannedGraspStatus::accepted), 3);
  for (int i = 0; i < 3; ++i) expect_planned_candidate(r2, t, i, p);
  EXPECT_EQ(r2.grasps[0].planned_index, 2);
  EXPECT_EQ(r2.grasps[1].planned_index, 0);
  EXPECT_EQ(r2.grasps[2].planned_index, 1);
}

TEST_F(PlannedAccess, PostBesideTheLineCollidesWithTheFingerOnly) {
  // A 1 × 4 × 20 cm post 1 cm beyond the +y face, at x ∈ [3.4, 4.4] cm: along +y it stands
  // beside the target's silhouette (x within ±2.5 cm), so the target is fully visible, but the
  // jaws open to 5 + 2 × 0.5 = 6 cm put a finger at x ∈ [3, 4] cm, into the post.
  const scene::ModelObject t = target_box();
  const scene::WorkspaceModel m = scene_with({neighbour(2, {0.01, 0.04, 0.20}, {0.039, kHalfY + 0.01 + 0.02, 0})});
  AccessParams p;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_TRUE(r.status.ok()) << r.status.detail;
  const PlannedGraspResult& rec = record_of(r, 0);
  EXPECT_EQ(rec.status, PlannedGraspStatus::collides);
  EXPECT_GT(rec.blocked_px, 0u);
  EXPECT_TRUE(r.directions[static_cast<std::size_t>(rec.direction)].accessible);
  EXPECT_EQ(candidate_of(r, 0), nullptr);
  expect_planned_candidate(r, t, 1, p);
  expect_planned_candidate(r, t, 2, p);
}

TEST_F(PlannedAccess, EachGraspOfOneViewAtItsOwnRoll) {
  // A 5 × 5 × 12 cm target and two top grasps along the same line (one view), closing across x
  // and across y. A post 1 × 1 × 14 cm beside its +x face at x ∈ [3.4, 4.4] cm, y ∈ ±0.5 cm:
  // the fingers of the grasp closing across x (at x ∈ [3, 4] cm, from 10.2 to 15.2 cm high)
  // meet it; those closing across y stand at y ∈ ±[3, 4] cm, x within ±1 cm, clear of it, and
  // the palm (from 15.2 cm up) passes above its top.
  scene::WorkspaceModel m;
  m.planes.push_back({"table", table_plane()});
  scene::ModelObject t;
  t.id = 1;
  t.name = "cube";
  t.mesh = box_on_floor({0.05, 0.05, 0.12});
  t.T_world_object = target_pose();
  t.target = true;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  t.grasps = {grasp_at(Y, X, -Z, {0, 0, 0.12 - kPad}, 0.05, 1.0), grasp_at(-X, Y, -Z, {0, 0, 0.12 - kPad}, 0.05, 0.9)};
  m.objects.push_back(t);
  m.objects.push_back(neighbour(2, {0.01, 0.01, 0.14}, {0.039, 0, 0}));
  m.locality = octree::LocalitySphere{target_pose() * Vector3d(0, 0, 0.06), 0.35};
  const AccessResult r = analyze_access(renderer, m, 0);
  EXPECT_EQ(r.directions.size(), 1u);
  EXPECT_EQ(record_of(r, 0).status, PlannedGraspStatus::collides);
  EXPECT_EQ(record_of(r, 1).status, PlannedGraspStatus::accepted);
  ASSERT_EQ(r.grasps.size(), 1u);
  EXPECT_TRUE(same_pose(r.grasps[0].T_world_grasp, t.T_world_object * t.grasps[1].T_object_gripper));
}

TEST_F(PlannedAccess, PalmMustNotPassTheTargetsFace) {
  // The top grasp 6 cm deep: with 5 cm fingers the palm's face would be 1 cm inside the target.
  scene::WorkspaceModel m = scene_with({});
  m.objects[0].grasps[2].T_object_gripper.translation().z() = kTop - 0.06;
  const AccessResult r = analyze_access(renderer, m, 0);
  EXPECT_EQ(record_of(r, 2).status, PlannedGraspStatus::palm_meets_target);
  EXPECT_GT(record_of(r, 2).blocked_px, 0u);
  EXPECT_EQ(record_of(r, 0).status, PlannedGraspStatus::accepted);
  EXPECT_EQ(record_of(r, 1).status, PlannedGraspStatus::accepted);
}

TEST_F(PlannedAccess, GraspsTooWideOrOffTheTargetAreFiltered) {
  scene::WorkspaceModel m = scene_with({});
  m.objects[0].grasps[0].width_m = 0.09;                        // more than the 85 mm stroke
  m.objects[0].grasps[1].T_object_gripper.translation().x() = 0.2;  // 17.5 cm beside the box
  const AccessResult r = analyze_access(renderer, m, 0);
  EXPECT_EQ(record_of(r, 0).status, PlannedGraspStatus::too_wide);
  EXPECT_EQ(record_of(r, 1).status, PlannedGraspStatus::off_target);
  EXPECT_EQ(record_of(r, 2).status, PlannedGraspStatus::accepted);
  EXPECT_EQ(r.grasps.size(), 1u);
}

TEST_F(PlannedAccess, AllBlockedFallsBackToSampledGraspsAndSaysSo) {
  // Only the +y grasp, behind the neighbour; the object's own accessible directions: −y and +z.
  scene::WorkspaceModel m = scene_with({neighbour(2, {0.10, 0.04, 0.20}, {0, kHalfY + 0.01 + 0.02, 0})});
  m.objects[0].grasps.resize(1);
  m.objects[0].access = {{{0, -1, 0}, 1.0}, {{0, 0, 1}, 1.0}};
  const AccessResult r = analyze_access(renderer, m, 0);
  ASSERT_TRUE(r.status.ok()) << r.status.detail;
  EXPECT_EQ(r.grasp_source, GraspSource::sampled_fallback);
  EXPECT_NE(r.status.detail.find("none of the 1 planned grasps"), std::string::npos) << r.status.detail;
  EXPECT_NE(r.status.detail.find("1 not accessible"), std::string::npos) << r.status.detail;
  EXPECT_EQ(record_of(r, 0).status, PlannedGraspStatus::not_accessible);
  // The planned view first, then the two sampled directions, both open.
  ASSERT_EQ(r.directions.size(), 3u);
  EXPECT_TRUE(r.directions[0].planned);
  EXPECT_FALSE(r.directions[1].planned);
  EXPECT_TRUE(r.directions[1].accessible);
  EXPECT_TRUE(r.directions[2].accessible);
  ASSERT_FALSE(r.grasps.empty());
  for (const GraspCandidate& c : r.grasps) {
    EXPECT_FALSE(c.planned);
    EXPECT_GE(c.direction, 1);
  }

  // Without the fallback: not found, and why.
  AccessParams p;
  p.sampled_fallback = false;
  const AccessResult none = analyze_access(renderer, m, 0, p);
  EXPECT_EQ(none.status.code, core::StatusCode::not_found);
  EXPECT_NE(none.status.detail.find("none of the 1 planned grasps: 1 not accessible"), std::string::npos)
      << none.status.detail;
  EXPECT_TRUE(none.grasps.empty());
  EXPECT_EQ(none.grasp_source, GraspSource::planned);
}

TEST_F(PlannedAccess, SwitchedOffOrDefaultGraspsSample) {
  scene::WorkspaceModel m = scene_with({});
  AccessParams p;
  p.planned_grasps = false;
  const AccessResult off = analyze_access(renderer, m, 0, p);
  EXPECT_EQ(off.grasp_source, GraspSource::sampled);
  EXPECT_TRUE(off.planned.empty());
  ASSERT_FALSE(off.grasps.empty());
  for (const GraspCandidate& c : off.grasps) {
    EXPECT_FALSE(c.planned);
  }
  // The unscored grasps of old databases ("default") are not planned grasps.
  for (recognize::Grasp& g : m.objects[0].grasps) g.preshape = "default";
  const AccessResult old = analyze_access(renderer, m, 0);
  EXPECT_EQ(old.grasp_source, GraspSource::sampled);
  EXPECT_EQ(old.grasps.size(), off.grasps.size());
}

TEST_F(PlannedAccess, BaselineTakesEveryPlannedGraspInItsOwnOrder) {
  // Seed 000 Table 2's baseline: the database's grasps, the environment not looked at.
  const scene::WorkspaceModel m = scene_with({neighbour(2, {0.10, 0.04, 0.20}, {0, kHalfY + 0.01 + 0.02, 0})});
  AccessParams p;
  p.database_grasps = true;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_EQ(r.grasps.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.grasps[static_cast<std::size_t>(i)].planned_index, i);
    EXPECT_TRUE(same_pose(r.grasps[static_cast<std::size_t>(i)].T_world_grasp,
                          m.objects[0].T_world_object * m.objects[0].grasps[static_cast<std::size_t>(i)].T_object_gripper));
  }
}

TEST_F(PlannedAccess, UnknownClusterGetsGraspsOnItsVolumeAcrossItsNarrowSide) {
  // An unknown cluster modelled by its bounding box, 5 × 10 × 15 cm (seed 002 §IV-B), no
  // planned grasps: the fast path plans them on the box. Only the 5 cm side fits the 85 mm jaws
  // (10 cm + clearance does not), so every grasp closes across x, with a 5 cm width, and
  // approaches across y or from the top.
  scene::WorkspaceModel m = cluster_on_table(Vector3d(0.05, 0.10, 0.15));
  const scene::ModelObject u = m.objects[0];
  AccessParams p;
  const AccessResult r = analyze_access(renderer, m, 0, p);
  ASSERT_TRUE(r.status.ok()) << r.status.detail;
  EXPECT_EQ(r.grasp_source, GraspSource::volume);
  ASSERT_FALSE(r.volume_grasps.empty());
  EXPECT_LE(r.volume_grasps.size(), p.volume_max_grasps);
  EXPECT_EQ(r.planned.size(), r.volume_grasps.size());
  ASSERT_FALSE(r.grasps.empty());
  const Eigen::Matrix3d R_wo = u.T_world_object.linear();
  for (const GraspCandidate& c : r.grasps) {
    ASSERT_TRUE(c.planned);
    ASSERT_GE(c.planned_index, 0);
    const recognize::Grasp& g = r.volume_grasps[static_cast<std::size_t>(c.planned_index)];
    EXPECT_TRUE(same_pose(c.T_world_grasp, u.T_world_object * g.T_object_gripper));
    EXPECT_NEAR(g.width_m, 0.05, 1e-6);
    EXPECT_TRUE(g.force_closure);
    const Eigen::Matrix3d R_og = R_wo.transpose() * c.T_world_grasp.linear();
    EXPECT_NEAR(std::abs(R_og.col(1).x()), 1.0, 1e-9);  // closing across the 5 cm side
    EXPECT_NEAR(R_og.col(2).x(), 0.0, 1e-9);            // approaching across y or z
    EXPECT_DOUBLE_EQ(c.go, g.quality);
  }
  // The table stops the approach from below (none offered) and the low side grasps' wrists.
  for (const GraspCandidate& c : r.grasps) {
    EXPECT_LT(c.T_world_grasp.linear().col(2).z(), 0.5);
  }

  // A volume wider than the jaws across every side (10 × 10 × 10 cm) has no grasps: sampled as
  // without one, and the samples find no side either.
  m = cluster_on_table(Vector3d(0.10, 0.10, 0.10));
  const AccessResult wide = analyze_access(renderer, m, 0, p);
  EXPECT_TRUE(wide.volume_grasps.empty());
  EXPECT_EQ(wide.grasp_source, GraspSource::sampled);
  EXPECT_EQ(wide.status.code, core::StatusCode::not_found);
  EXPECT_TRUE(wide.grasps.empty());
}

TEST_F(PlannedAccess, GraspsArePlannedOnTheFittedSurfaceWhenTheVolumeIsGrownPastTheJaws) {
  // A 6 × 9.5 × 14.5 cm object whose containing volume the noise grew to 9 × 10 × 15 cm: wider
  // than the 85 mm jaws both ways, so the volume alone gets no grasp and the analysis samples;
  // with its fitted surface (scene::ModelObject::surface) the grasps close across its 6 cm
  // (9.5 cm and the clearances do not fit).
  scene::WorkspaceModel m = cluster_on_table(Vector3d(0.09, 0.10, 0.15));
  const scene::ModelObject u = m.objects[0];
  const grasp::Primitive box = *u.volume;
  const AccessResult grown = analyze_access(renderer, m, 0);
  EXPECT_TRUE(grown.volume_grasps.empty());
  EXPECT_NE(grown.grasp_source, GraspSource::volume);

  grasp::Primitive surface = box;
  surface.T_frame_primitive.translation() = Vector3d(0, 0, 0.0725);
  surface.size = Vector3d(0.06, 0.095, 0.145);
  m.objects[0].surface = surface;
  const AccessResult r = analyze_access(renderer, m, 0);
  ASSERT_TRUE(r.status.ok()) << r.status.detail;
  EXPECT_EQ(r.grasp_source, GraspSource::volume);
  ASSERT_FALSE(r.grasps.empty());
  for (const GraspCandidate& c : r.grasps) {
    ASSERT_TRUE(c.planned);
    const recognize::Grasp& g = r.volume_grasps[static_cast<std::size_t>(c.planned_index)];
    EXPECT_NEAR(g.width_m, 0.06, 1e-6);
    const Eigen::Matrix3d R_og = u.T_world_object.linear().transpose() * c.T_world_grasp.linear();
    EXPECT_NEAR(std::abs(R_og.col(1).x()), 1.0, 1e-9);  // closing across the 6 cm side
    // Opened to clear the 9 cm volume, which the true object lies within, as far as they go.
    const AccessParams p;
    EXPECT_NEAR(c.opening_m, std::min(0.09 + 2 * p.clearance_m, p.gripper.max_opening_m), 1e-9);
  }

  m.objects[0].surface->size.y() = 0;
  try {
    (void)analyze_access(renderer, m, 0);
    ADD_FAILURE() << "no exception for a surface of zero size";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'cluster_7': its bounding volume's surface"), std::string::npos) << e.what();
  }
}

TEST_F(PlannedAccess, BadPlannedGraspsAndParamsThrowNamingThem) {
  scene::WorkspaceModel m = scene_with({});
  auto expect_message = [&](const scene::WorkspaceModel& model, const AccessParams& p, const std::string& part) {
    try {
      (void)analyze_access(renderer, model, 0, p);
      ADD_FAILURE() << "no exception; expected one naming " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  scene::WorkspaceModel scaled = m;
  scaled.objects[0].grasps[1].T_object_gripper.linear() *= 2;  // not rigid
  expect_message(scaled, {}, "planned grasp 1 of 'target_box'");
  scene::WorkspaceModel nan = m;
  nan.objects[0].grasps[2].T_object_gripper.translation().x() = std::nan("");
  expect_message(nan, {}, "planned grasp 2 of 'target_box'");
  scene::WorkspaceModel width = m;
  width.objects[0].grasps[0].width_m = -0.01;
  expect_message(width, {}, "planned grasp 0 of 'target_box': width_m=-0.01");
  scene::WorkspaceModel quality = m;
  quality.objects[0].grasps[0].quality = 1.5;
  expect_message(quality, {}, "quality=1.5");
  // Switched off, the planned grasps are not read.
  AccessParams off;
  off.planned_grasps = false;
  EXPECT_NO_THROW((void)analyze_access(renderer, scaled, 0, off));

  AccessParams p;
  p.planned_direction_tolerance_rad = -0.1;
  expect_message(m, p, "planned_direction_tolerance_rad=-0.1");
  p = {};
  p.volume_max_grasps = 0;
  expect_message(m, p, "volume_max_grasps=0");

  // A bounding volume of zero size.
  scene::WorkspaceModel vol;
  vol.planes.push_back({"table", table_plane()});
  scene::ModelObject u;
  u.name = "cluster_0";
  u.mesh = box_on_floor({0.05, 0.05, 0.05});
  grasp::Primitive box;
  box.size = Vector3d(0.05, 0, 0.05);
  u.volume = box;
  u.target = true;
  vol.objects.push_back(u);
  expect_message(vol, {}, "'cluster_0': its bounding volume");
}

}  // namespace
}  // namespace wsm::access
