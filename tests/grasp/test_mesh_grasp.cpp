// SPDX-License-Identifier: BSD-3-Clause
// Grasps simulated against meshes with known answers: a parallel jaw coming down on a box stops
// where its palm meets the top face and its pads close onto the side faces at the analytic
// patch centroid; fingertips land on a box too wide to hold and nothing closes on it; a
// three-finger cylindrical grasp around a can and a tripod on a ball touch the surface where
// the geometry says, in force closure; planning from primitives ranks and deduplicates, gives
// the same at any thread count; YCB meshes give force-closure grasps with both hands, their
// contacts on the mesh (a brute-force point–triangle distance); bad inputs throw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/grasp/mesh_grasp.h"
#include "wsm/grasp/surface_samples.h"
#include "wsm/io/mesh_io.h"

namespace wsm::grasp {
namespace {

// A hand pose from its x and z axes (y = z × x) and position.
core::Pose hand_pose(const Eigen::Vector3d& x, const Eigen::Vector3d& z,
                     const Eigen::Vector3d& at) {
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = at;
  return T;
}

// Brute-force distance from p to a triangle (the closest point by the triangle's Voronoi
// regions: vertices, edges, face), the oracle for "the contact lies on the mesh".
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.norm() > 0) {
    const Eigen::Vector3d u = n.normalized();
    const Eigen::Vector3d q = p - u * u.dot(p - a);  // projection on the plane
    // Inside when q is on the inner side of every edge.
    if (((b - a).cross(q - a)).dot(n) >= 0 && ((c - b).cross(q - b)).dot(n) >= 0 &&
        ((a - c).cross(q - c)).dot(n) >= 0) {
      return (p - q).norm();
    }
  }
  auto segment = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
    const double len2 = (e - s).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - s).dot(e - s) / len2, 0.0, 1.0) : 0.0;
    return (p - (s + t * (e - s))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

double mesh_distance(const core::Mesh& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    best = std::min(best, point_triangle_distance(p, m.vertices[t[0]].cast<double>(),
                                                  m.vertices[t[1]].cast<double>(),
                                                  m.vertices[t[2]].cast<double>()));
  }
  return best;
}

Primitive primitive(PrimitiveType type, const Eigen::Vector3d& size,
                    const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  Primitive p;
  p.type = type;
  p.size = size;
  p.T_frame_primitive.translation() = centre;
  return p;
}

TEST(MeshGraspTarget, CentreAndScaleOfABox) {
  // A closed box: the volume centroid is its centre; the farthest vertex is half the diagonal.
  core::Mesh box = core::make_box({0.04, 0.05, 0.10});
  for (auto& v : box.vertices) v += Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  const MeshGraspTarget t(box);
  EXPECT_TRUE(t.center().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6)) << t.center().transpose();
  EXPECT_NEAR(t.torque_scale_m(), 0.5 * std::sqrt(0.04 * 0.04 + 0.05 * 0.05 + 0.01), 1e-6);
  EXPECT_NEAR(t.bounding_radius_m(), t.torque_scale_m(), 1e-6);
}

// The Franka-like jaw (8 cm opening, 4.5 cm fingers 2 cm wide, palm 6 x 20 cm) comes straight
// down on a 4 x 5 x 10 cm box from 20 cm above its centre, closing along y.
TEST(SimulateGrasp, ParallelJawFromAboveStopsAtThePalmAndPinchesTheSides) {
  const MeshGraspTarget box(core::make_box({0.04, 0.05, 0.10}));
  const Hand hand = parallel_jaw_hand();
  MeshGraspParams params;  // standoff 2 mm
  const core::Pose start =
      hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.2});
  const MeshGrasp g = simulate_grasp(box, hand, "pinch", start, params);
  ASSERT_EQ(g.status, MeshGraspStatus::ok) << to_string(g.status);
  // The open fingers (at y = ±4 cm) pass beside the 5 cm box; the palm face meets the top
  // (z = 0.05) after 0.15 m, backs off 2 mm.
  EXPECT_EQ(g.first_touch, "palm");
  EXPECT_NEAR(g.approach_travel_m, 0.148, 1e-9);
  EXPECT_NEAR(g.T_object_hand.translation().z(), 0.052, 1e-9);
  // Each pad travels 4 − 2.5 = 1.5 cm to the side faces y = ∓0.025.
  ASSERT_EQ(g.closure_m.size(), 2u);
  EXPECT_NEAR(g.closure_m[0], 0.015, 1e-9);
  EXPECT_NEAR(g.closure_m[1], 0.015, 1e-9);
  ASSERT_EQ(g.contacts.size(), 2u);
  // The patch is the pad (x in ±1 cm, z from 0.052 − 0.045 = 0.007 up) on the face (z up to
  // 0.05): its centroid at z = (0.007 + 0.05) / 2.
  const double zc = (0.007 + 0.05) / 2;
  for (std::size_t i = 0; i < 2; ++i) {
    const double side = g.contact_finger[i] == 0 ? -1 : 1;  // finger "left" sits at −y
    const Contact& c = g.contacts[i];
    EXPECT_TRUE(c.point.isApprox(Eigen::Vector3d(0, side * 0.025, zc), 1e-6))
        << c.point.transpose();
    EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0, -side, 0), 1e-9)) << c.normal.transpose();
  }
  EXPECT_TRUE(g.contacts[0].normal.isApprox(-g.contacts[1].normal, 1e-9));
  EXPECT_TRUE(g.quality.force_closure);
  EXPECT_GT(g.quality.epsilon, 0);
  // The grasp frame: the hand's axes, origin midway between the pads.
  EXPECT_TRUE(g.T_object_grasp.translation().isApprox(Eigen::Vector3d(0, 0, zc), 1e-6));
  EXPECT_TRUE(g.T_object_grasp.linear().isApprox(start.linear()));
}

TEST(SimulateGrasp, FromTheSideAtAnOffset) {
  // The same box approached along −x from x = 0.3, 2 cm above its centre: the palm (6 cm along
  // hand x = world z) meets the face x = 0.02 after 0.28 m; the pads close on y = ∓0.025.
  const MeshGraspTarget box(core::make_box({0.04, 0.05, 0.10}));
  const core::Pose start =
      hand_pose(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(), {0.3, 0, 0.02});
  const MeshGrasp g = simulate_grasp(box, parallel_jaw_hand(), "pinch", start);
  ASSERT_EQ(g.status, MeshGraspStatus::ok);
  EXPECT_NEAR(g.approach_travel_m, 0.278, 1e-9);
  ASSERT_EQ(g.contacts.size(), 2u);
  // The pad spans x from 0.022 − 0.045 = −0.023 to 0.022, beyond the face's ±0.02: centroid 0;
  // along z the pad's 2 cm width around 0.02.
  for (const Contact& c : g.contacts) {
    EXPECT_NEAR(c.point.x(), 0, 1e-6);
    EXPECT_NEAR(c.point.z(), 0.02, 1e-6);
    EXPECT_NEAR(std::abs(c.point.y()), 0.025, 1e-9);
  }
  EXPECT_TRUE(g.quality.force_closure);
}

TEST(SimulateGrasp, TooWideTheFingertipsLandOnTopAndNothingCloses) {
  // 12 cm across the closing axis, the jaw opens 8: the fingertips (4.5 cm ahead of the palm)
  // land on the top face z = 0.05 after 0.2 − 0.045 − 0.05 = 0.105 m; the pads then close over
  // the top, 2 mm above it, and touch nothing.
  const MeshGraspTarget box(core::make_box({0.04, 0.12, 0.10}));
  const core::Pose start =
      hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.2});
  const MeshGrasp g = simulate_grasp(box, parallel_jaw_hand(), "pinch", start);
  EXPECT_EQ(g.status, MeshGraspStatus::fingers_missed);
  EXPECT_NE(g.first_touch, "palm");
  EXPECT_NEAR(g.approach_travel_m, 0.103, 1e-9);
  EXPECT_TRUE(g.contacts.empty());
  EXPECT_FALSE(g.quality.force_closure);
  EXPECT_NEAR(g.closure_m[0], 0.04, 1e-12);
}

TEST(SimulateGrasp, MissingAndStartingInside) {
  const MeshGraspTarget box(core::make_box({0.04, 0.05, 0.10}));
  const Hand hand = parallel_jaw_hand();
  // Pointing away from the box.
  const MeshGrasp away =
      simulate_grasp(box, hand, "pinch",
                     hand_pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), {0, 0, 0.2}));
  EXPECT_EQ(away.status, MeshGraspStatus::no_contact);
  // Passing 30 cm beside it.
  const MeshGrasp beside = simulate_grasp(
      box, hand, "pinch",
      hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0.3, 0, 0.2}));
  EXPECT_EQ(beside.status, MeshGraspStatus::no_contact);
  // The palm (z from 0.04 up to 0.10) through the box's top (z = 0.05): collision before moving.
  const MeshGrasp inside =
      simulate_grasp(box, hand, "pinch",
                     hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.04}));
  EXPECT_EQ(inside.status, MeshGraspStatus::collision_at_start);
  EXPECT_EQ(inside.first_touch, "palm");
  // A travel limit short of the box.
  MeshGraspParams short_reach;
  short_reach.max_approach_m = 0.1;
  EXPECT_EQ(
      simulate_grasp(box, hand, "pinch",
                     hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.2}),
                     short_reach)
          .status,
      MeshGraspStatus::no_contact);
}

// Surface distance of a point to a cylinder of radius r along z over [0, h].
double cylinder_distance(const Eigen::Vector3d& p, double r, double h) {
  const double radial = std::hypot(p.x(), p.y()) - r;
  const double axial = std::max(-p.z(), p.z() - h);
  if (axial <= 0) return radial <= 0 ? std::min(-radial, -axial) : radial;
  return radial <= 0 ? axial : std::hypot(radial, axial);
}

TEST(SimulateGrasp, ThreeFingerCylindricalAroundACan) {
  // A 7 cm can 12 cm tall (64 sides, a vertex every 5.6°, at 0° and 90°), approached along −x
  // at mid-height with the hand's x along the can's axis: the palm meets the can at x = r;
  // thumb A closes −y onto y = +r, B and C (3.5 cm either side of mid-height) +y onto y = −r.
  const double r = 0.035, h = 0.12;
  const MeshGraspTarget can(core::make_cylinder(r, h, 64));
  const Hand hand = three_finger_hand();
  const core::Pose start =
      hand_pose(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(), {0.3, 0, h / 2});
  const MeshGrasp g = simulate_grasp(can, hand, "basic", start);
  ASSERT_EQ(g.status, MeshGraspStatus::ok) << to_string(g.status);
  EXPECT_EQ(g.first_touch, "palm");
  EXPECT_NEAR(g.approach_travel_m, 0.3 - r - 0.002, 1e-9);
  ASSERT_EQ(g.contacts.size(), 3u);
  const double expect_z[3] = {h / 2, h / 2 - 0.035, h / 2 + 0.035};  // A, B, C
  for (std::size_t i = 0; i < 3; ++i) {
    const Contact& c = g.contacts[i];
    const std::size_t f = g.contact_finger[i];
    EXPECT_LT(cylinder_distance(c.point, r, h), 1e-3) << c.point.transpose();
    const double side = f == 0 ? 1 : -1;
    EXPECT_NEAR(c.point.y(), side * r, 1e-4) << c.point.transpose();
    EXPECT_NEAR(c.point.x(), 0, 1e-4);
    EXPECT_NEAR(c.point.z(), expect_z[f], 1e-4);
    EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0, -side, 0), 1e-9)) << c.normal.transpose();
    EXPECT_NEAR(g.closure_m[f], 0.155 / 2 - r, 1e-9);
  }
  EXPECT_TRUE(g.quality.force_closure);
  EXPECT_GT(g.quality.epsilon, 0);
}

TEST(SimulateGrasp, TripodOnABall) {
  // A 4 cm ball (64 x 32: an equator ring), the tripod from above: the palm meets the pole,
  // the pads (9 cm fingers reaching below the equator) close onto the equator at radius r.
  const double r = 0.04;
  const MeshGraspTarget ball(core::make_sphere(r, 64, 32));
  const core::Pose start =
      hand_pose(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.3});
  const MeshGrasp g = simulate_grasp(ball, three_finger_hand(), "tripod", start);
  ASSERT_EQ(g.status, MeshGraspStatus::ok) << to_string(g.status);
  EXPECT_NEAR(g.approach_travel_m, 0.3 - r - 0.002, 1e-6);
  ASSERT_EQ(g.contacts.size(), 3u);
  for (const Contact& c : g.contacts) {
    // On the sphere (the equator's chords sag by r(1 − cos(π/64)) = 0.05 mm at most).
    EXPECT_LT(std::abs(c.point.norm() - r), 1e-4) << c.point.transpose();
    EXPECT_NEAR(c.point.z(), 0, 1e-3);
    // Pushing toward the centre.
    EXPECT_GT(c.normal.dot(-c.point.normalized()), 0.999);
  }
  EXPECT_TRUE(g.quality.force_closure);
  // On a 4 cm ball the 155 mm tripod closes 7.75 − 4 = 3.75 cm (to within the chord sag).
  for (const double q : g.closure_m) EXPECT_NEAR(q, 0.0775 - r, 1e-4);
}

TEST(PlanMeshGrasps, BoxWithBothHands) {
  const core::Mesh mesh = core::make_box({0.04, 0.05, 0.10});
  const std::vector<Primitive> prims = {primitive(PrimitiveType::box, {0.04, 0.05, 0.10})};
  for (const Hand& hand : {parallel_jaw_hand(), three_finger_hand()}) {
    const MeshGraspPlan plan = plan_mesh_grasps(mesh, prims, hand);
    // 3 closing axes x 2 approach axes x 2 signs x 3 offsets, for each preshape.
    EXPECT_EQ(plan.candidates, 36u * hand.preshapes.size()) << hand.name;
    ASSERT_FALSE(plan.grasps.empty()) << hand.name;
    EXPECT_GT(plan.force_closure, 0u);
    EXPECT_EQ(plan.candidates, plan.grasps.size() + plan.duplicates + plan.no_contact +
                                   plan.collision_at_start + plan.fingers_missed);
    EXPECT_EQ(plan.collision_at_start, 0u);  // the starts are outside the bounding sphere
    for (std::size_t k = 0; k < plan.grasps.size(); ++k) {
      const MeshGrasp& g = plan.grasps[k];
      EXPECT_EQ(g.status, MeshGraspStatus::ok);
      EXPECT_EQ(g.contacts.size(), hand.fingers.size());
      for (const Contact& c : g.contacts) EXPECT_LT(mesh_distance(mesh, c.point), 1e-3);
      if (k > 0) {
        const MeshGrasp& prev = plan.grasps[k - 1];
        EXPECT_TRUE(prev.quality.force_closure >= g.quality.force_closure);
        if (prev.quality.force_closure == g.quality.force_closure) {
          EXPECT_GE(prev.quality.epsilon, g.quality.epsilon);
        }
      }
      for (std::size_t j = 0; j < k; ++j) {  // no two alike
        const MeshGrasp& o = plan.grasps[j];
        if (o.preshape == g.preshape) {
          EXPECT_FALSE(core::translation_error_m(o.T_object_hand, g.T_object_hand) < 0.005 &&
                       core::rotation_error_rad(o.T_object_hand, g.T_object_hand) < 0.1);
        }
      }
    }
  }
}

TEST(PlanMeshGrasps, WiderThanTheHandOpensGivesNone) {
  // 10 x 12 x 20 cm: every side exceeds the jaw's 8 cm; the three-finger hand (15.5 cm) holds it.
  const core::Mesh mesh = core::make_box({0.10, 0.12, 0.20});
  const std::vector<Primitive> prims = {primitive(PrimitiveType::box, {0.10, 0.12, 0.20})};
  const MeshGraspPlan jaw = plan_mesh_grasps(mesh, prims, parallel_jaw_hand());
  EXPECT_TRUE(jaw.grasps.empty());
  EXPECT_EQ(jaw.fingers_missed + jaw.no_contact, jaw.candidates);
  const MeshGraspPlan three = plan_mesh_grasps(mesh, prims, three_finger_hand());
  EXPECT_GT(three.force_closure, 0u);
}

TEST(PlanMeshGrasps, SameAtAnyThreadCountAndPreshapesChosen) {
  const core::Mesh mesh = core::make_cylinder(0.035, 0.12, 48);
  const std::vector<Primitive> prims = {
      primitive(PrimitiveType::cylinder, {0.07, 0.07, 0.12}, Eigen::Vector3d(0, 0, 0.06))};
  const Hand hand = three_finger_hand();
  MeshGraspParams one;
  one.threads = 1;
  MeshGraspParams two = one;
  two.threads = 2;
  const MeshGraspPlan a = plan_mesh_grasps(mesh, prims, hand, one);
  const MeshGraspPlan b = plan_mesh_grasps(mesh, prims, hand, two);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t k = 0; k < a.grasps.size(); ++k) {
    EXPECT_TRUE(a.grasps[k].T_object_hand.isApprox(b.grasps[k].T_object_hand, 0));
    EXPECT_EQ(a.grasps[k].quality.epsilon, b.grasps[k].quality.epsilon);
  }
  MeshGraspParams tripod_only;
  tripod_only.preshapes = {"tripod"};
  const MeshGraspPlan t = plan_mesh_grasps(mesh, prims, hand, tripod_only);
  // Cylinder: 8 x 3 side approaches and 4 x 2 down the axis.
  EXPECT_EQ(t.candidates, 8u * 3u + 4u * 2u);
  for (const MeshGrasp& g : t.grasps) EXPECT_EQ(g.preshape, "tripod");
  // Down the axis the tripod grips the can's rim: those are in force closure.
  bool top_closure = false;
  for (const MeshGrasp& g : t.grasps)
    top_closure |= g.approach == ApproachKind::cylinder_top && g.quality.force_closure;
  EXPECT_TRUE(top_closure);
}

TEST(MeshGrasp, BadInputsSayWhy) {
  EXPECT_THROW_WITH(MeshGraspTarget(core::Mesh{}), std::invalid_argument,
                    "no triangle of positive area");
  core::Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW_WITH(MeshGraspTarget{flat}, std::invalid_argument, "no triangle of positive area");
  core::Mesh nan_mesh = core::make_box({0.1, 0.1, 0.1});
  nan_mesh.vertices[3].x() = std::nanf("");
  EXPECT_THROW((MeshGraspTarget{nan_mesh}), std::invalid_argument);

  const MeshGraspTarget box(core::make_box({0.04, 0.05, 0.10}));
  const Hand hand = parallel_jaw_hand();
  const core::Pose start =
      hand_pose(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.2});
  core::Pose nan_pose = start;
  nan_pose.translation().y() = std::nan("");
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "pinch", nan_pose), std::invalid_argument,
                    "T_object_hand_start");
  core::Pose sheared = start;
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "pinch", sheared), std::invalid_argument,
                    "rigid");
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "tripod", start), std::invalid_argument,
                    "no preshape 'tripod'");
  MeshGraspParams p;
  p.standoff_m = 0;
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "pinch", start, p), std::invalid_argument,
                    "standoff_m=0");
  p = MeshGraspParams{};
  p.cone_edges = 2;
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "pinch", start, p), std::invalid_argument,
                    "cone_edges=2");
  p = MeshGraspParams{};
  p.contact_tolerance_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH((void)simulate_grasp(box, hand, "pinch", start, p), std::invalid_argument,
                    "contact_tolerance_m=inf");
  Hand broken = hand;
  broken.fingers[0].size_m.y() = -0.01;
  EXPECT_THROW_WITH((void)simulate_grasp(box, broken, "pinch", start), std::invalid_argument,
                    "finger 'left' size_m");

  const std::vector<Primitive> prims = {primitive(PrimitiveType::box, {0.04, 0.05, 0.10})};
  EXPECT_THROW_WITH((void)plan_mesh_grasps(box, {}, hand), std::invalid_argument, "no primitives");
  EXPECT_THROW_WITH(
      (void)plan_mesh_grasps(box, {primitive(PrimitiveType::box, {std::nan(""), 0.05, 0.1})}, hand),
      std::invalid_argument, "primitive's size");
  p = MeshGraspParams{};
  p.preshapes = {"power"};
  EXPECT_THROW_WITH((void)plan_mesh_grasps(box, prims, hand, p), std::invalid_argument,
                    "no preshape 'power'");
  p = MeshGraspParams{};
  p.threads = -1;
  EXPECT_THROW_WITH((void)plan_mesh_grasps(box, prims, hand, p), std::invalid_argument,
                    "threads=-1");
  p = MeshGraspParams{};
  p.approaches.offset_steps = 0;
  EXPECT_THROW_WITH((void)plan_mesh_grasps(box, prims, hand, p), std::invalid_argument,
                    "offset_steps=0");
}

// The YCB objects of issue 13's evaluation: primitives fitted to 3000 surface samples (the
// best one, as wsm grasps does), then every approach and preshape simulated on the mesh.
class YcbMeshGrasps : public testing::TestWithParam<const char*> {};

TEST_P(YcbMeshGrasps, ForceClosureWithBothHandsAndContactsOnTheMesh) {
  WSM_REQUIRE_DATA(path, std::string("ycb_meshes_untextured/") + GetParam() + "_textured.obj");
  io::MeshLoadParams load;
  load.load_texture = false;
  const core::Mesh mesh = io::load_mesh(path, load);
  const std::vector<Primitive> prims = {fit_primitives(surface_samples(mesh, 3000)).front()};
  const MeshGraspTarget target(mesh);
  for (const Hand& hand : {parallel_jaw_hand(), three_finger_hand()}) {
    const MeshGraspPlan plan = plan_mesh_grasps(target, prims, hand);
    std::printf(
        "  %s, %s on its %s: %zu candidates, %zu grasps, %zu in force closure, best epsilon %.4f\n",
        GetParam(), hand.name.c_str(), to_string(prims[0].type).data(), plan.candidates,
        plan.grasps.size(), plan.force_closure,
        plan.grasps.empty() ? 0.0 : plan.grasps.front().quality.epsilon);
    EXPECT_GT(plan.force_closure, 0u) << GetParam() << " " << hand.name;
    for (std::size_t k = 0; k < plan.grasps.size() && k < 5; ++k) {
      for (const Contact& c : plan.grasps[k].contacts) {
        // Within the pad's 0.5 mm patch tolerance of the mesh.
        EXPECT_LT(mesh_distance(mesh, c.point), 1e-3)
            << GetParam() << " " << hand.name << " grasp " << k;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, YcbMeshGrasps,
                         testing::Values("003_cracker_box", "004_sugar_box", "005_tomato_soup_can",
                                         "006_mustard_bottle"));

}  // namespace
}  // namespace wsm::grasp
