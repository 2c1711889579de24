// SPDX-License-Identifier: BSD-3-Clause
// Parallel-jaw candidates on primitives of known size: only the closings the hand's opening
// allows, contacts on the primitive's surface with normals facing each other, grasp frames
// right-handed, every pad grasp in force closure, and none on a shape too wide to hold.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "wsm/grasp/parallel_jaw.h"

namespace wsm::grasp {
namespace {

Primitive shape(PrimitiveType type, const Eigen::Vector3d& size) {
  Primitive p;
  p.type = type;
  p.size = size;
  return p;
}

void expect_well_formed(const Primitive& prim, const std::vector<GraspCandidate>& grasps) {
  for (const auto& g : grasps) {
    const Eigen::Matrix3d R = g.T_primitive_grasp.linear();
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-9));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
    ASSERT_EQ(g.contacts.size(), 2u);
    for (const auto& c : g.contacts) EXPECT_NEAR(surface_distance(prim, c.point), 0.0, 1e-9) << g.preshape;
    // The pads push toward each other along the closing axis.
    EXPECT_TRUE(g.contacts[0].normal.isApprox(-g.contacts[1].normal));
    EXPECT_NEAR(std::abs(g.contacts[0].normal.dot(R.col(1))), 1.0, 1e-9);
    EXPECT_NEAR((g.contacts[0].point - g.contacts[1].point).norm(), g.opening_m, 1e-9);
    EXPECT_TRUE(g.quality.force_closure) << g.preshape;
    EXPECT_GT(g.quality.epsilon, 0);
  }
  for (std::size_t k = 1; k < grasps.size(); ++k) EXPECT_GE(grasps[k - 1].quality.epsilon, grasps[k].quality.epsilon);
}

TEST(ParallelJaw, ACrackerBoxIsGraspedAcrossItsThinSideOnly) {
  const Primitive box = shape(PrimitiveType::box, {0.16, 0.06, 0.21});
  const auto grasps = parallel_jaw_grasps(box);
  // Closing along y only (0.16 and 0.21 exceed the 8 cm opening): approaches along ±x and ±z,
  // three positions along the free edge each.
  ASSERT_EQ(grasps.size(), 12u);
  for (const auto& g : grasps) {
    EXPECT_NEAR(g.opening_m, 0.06, 1e-12);
    EXPECT_NEAR(std::abs(g.T_primitive_grasp.linear().col(1).y()), 1.0, 1e-12);
    EXPECT_EQ(g.preshape, "pinch-box-face");
  }
  expect_well_formed(box, grasps);
}

TEST(ParallelJaw, ACanFromTheSideAndFromAbove) {
  const Primitive can = shape(PrimitiveType::cylinder, {0.068, 0.068, 0.10});
  const auto grasps = parallel_jaw_grasps(can);
  std::set<std::string> kinds;
  for (const auto& g : grasps) kinds.insert(g.preshape);
  EXPECT_EQ(kinds, (std::set<std::string>{"pinch-cylinder-side", "pinch-cylinder-top"}));
  EXPECT_EQ(grasps.size(), 8u * 3u + 4u * 2u);
  expect_well_formed(can, grasps);
}

TEST(ParallelJaw, ASphereRadially) {
  const Primitive ball = shape(PrimitiveType::sphere, {0.06, 0.06, 0.06});
  const auto grasps = parallel_jaw_grasps(ball);
  EXPECT_EQ(grasps.size(), 24u);
  expect_well_formed(ball, grasps);
}

TEST(ParallelJaw, TooWideForTheHandGivesNone) {
  EXPECT_TRUE(parallel_jaw_grasps(shape(PrimitiveType::box, {0.1, 0.12, 0.2})).empty());
  EXPECT_TRUE(parallel_jaw_grasps(shape(PrimitiveType::cylinder, {0.09, 0.09, 0.1})).empty());
  ParallelJawHand wide;
  wide.max_opening_m = 0.2;
  EXPECT_FALSE(parallel_jaw_grasps(shape(PrimitiveType::cylinder, {0.09, 0.09, 0.1}), wide).empty());
}

TEST(ParallelJaw, MoreFrictionBetterGrasps) {
  const Primitive box = shape(PrimitiveType::box, {0.16, 0.06, 0.21});
  ParallelJawHand slippery;
  slippery.friction = 0.2;
  ParallelJawHand grippy;
  grippy.friction = 0.8;
  EXPECT_GT(parallel_jaw_grasps(box, grippy).front().quality.epsilon,
            parallel_jaw_grasps(box, slippery).front().quality.epsilon);
}

TEST(ParallelJaw, BadInputsSayWhy) {
  const Primitive box = shape(PrimitiveType::box, {0.05, 0.05, 0.05});
  ParallelJawHand hand;
  hand.max_opening_m = 0;
  EXPECT_THROW((void)parallel_jaw_grasps(box, hand), std::invalid_argument);
  hand = ParallelJawHand{};
  hand.pad_depth_m = 0.1;  // longer than the finger
  EXPECT_THROW((void)parallel_jaw_grasps(box, hand), std::invalid_argument);
  GraspGenParams params;
  params.offset_steps = 0;
  EXPECT_THROW((void)parallel_jaw_grasps(box, {}, params), std::invalid_argument);
  EXPECT_THROW((void)parallel_jaw_grasps(shape(PrimitiveType::box, {std::nan(""), 0.05, 0.05})), std::invalid_argument);
  EXPECT_THROW((void)parallel_jaw_grasps(shape(PrimitiveType::box, {-0.05, 0.05, 0.05})), std::invalid_argument);
  // A degenerate (zero) box: nothing to grasp.
  EXPECT_TRUE(parallel_jaw_grasps(shape(PrimitiveType::box, Eigen::Vector3d::Zero())).empty());
}

}  // namespace
}  // namespace wsm::grasp
