// SPDX-License-Identifier: BSD-3-Clause
// The hand description: the parallel jaw's and the three-finger hand's finger placements
// against their stated geometry (pads at ±opening/2 facing each other, a 120° tripod closing
// toward the axis), the boxes and mesh at a given closure, and the errors of bad hands.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/test_support.h"
#include "wsm/grasp/hand.h"

namespace wsm::grasp {
namespace {

// The middle of a finger box's pad face (the finger frame's y = 0 face) and its outward normal.
struct Pad {
  Eigen::Vector3d centre, normal;
};
Pad pad_of(const HandBox& b) {
  const Eigen::Vector3d y = b.T_hand_box.linear().col(1);
  return {b.T_hand_box.translation() + y * (b.size_m.y() / 2), y};
}

TEST(Hand, ParallelJawPadsFaceEachOtherAcrossTheOpening) {
  const Hand h = parallel_jaw_hand();  // Franka: 8 cm opening, 4.5 cm fingers
  ASSERT_EQ(h.fingers.size(), 2u);
  ASSERT_EQ(h.preshapes.size(), 1u);
  EXPECT_EQ(h.preshapes[0].name, "pinch");
  EXPECT_NEAR(h.fingers[0].max_travel_m, 0.04, 1e-12);
  const auto boxes = hand_boxes(h, "pinch");
  ASSERT_EQ(boxes.size(), 3u);  // palm + two fingers
  // The palm lies behind z = 0.
  EXPECT_NEAR(boxes[0].T_hand_box.translation().z() + boxes[0].size_m.z() / 2, 0.0, 1e-12);
  const Pad left = pad_of(boxes[1]), right = pad_of(boxes[2]);
  // Pad middles at y = ∓0.04, half way along the 4.5 cm finger, facing each other along y.
  EXPECT_TRUE(left.centre.isApprox(Eigen::Vector3d(0, -0.04, 0.0225), 1e-12))
      << left.centre.transpose();
  EXPECT_TRUE(right.centre.isApprox(Eigen::Vector3d(0, 0.04, 0.0225), 1e-12))
      << right.centre.transpose();
  EXPECT_TRUE(left.normal.isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(right.normal.isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  // Closed by 1 cm and 2.5 cm: the pads at y = −0.03 and +0.015.
  const auto closed = hand_boxes(h, "pinch", {0.01, 0.025});
  EXPECT_NEAR(pad_of(closed[1]).centre.y(), -0.03, 1e-12);
  EXPECT_NEAR(pad_of(closed[2]).centre.y(), 0.015, 1e-12);
}

TEST(Hand, ParallelJawTakesTheGivenSizes) {
  ParallelJawHand jaw;
  jaw.max_opening_m = 0.085;
  jaw.finger_length_m = 0.05;
  jaw.friction = 0.8;
  ParallelJawShape shape;
  shape.finger_width_m = 0.025;
  const Hand h = parallel_jaw_hand(jaw, shape);
  EXPECT_NEAR(h.fingers[1].max_travel_m, 0.0425, 1e-12);
  EXPECT_TRUE(h.fingers[0].size_m.isApprox(Eigen::Vector3d(0.025, 0.01, 0.05)));
  EXPECT_EQ(h.friction, 0.8);
}

TEST(Hand, ThreeFingerPreshapes) {
  const ThreeFingerHandParams p;
  const Hand h = three_finger_hand(p);
  ASSERT_EQ(h.fingers.size(), 3u);
  const double r = p.max_opening_m / 2;
  {  // basic: B and C side by side at y = −r, 7 cm apart along x, opposing A at y = +r
    const auto b = hand_boxes(h, "basic");
    ASSERT_EQ(b.size(), 4u);
    const Pad A = pad_of(b[1]), B = pad_of(b[2]), C = pad_of(b[3]);
    const double mid = p.finger_length_m / 2;
    EXPECT_TRUE(A.centre.isApprox(Eigen::Vector3d(0, r, mid), 1e-12)) << A.centre.transpose();
    EXPECT_TRUE(B.centre.isApprox(Eigen::Vector3d(-0.035, -r, mid), 1e-12)) << B.centre.transpose();
    EXPECT_TRUE(C.centre.isApprox(Eigen::Vector3d(0.035, -r, mid), 1e-12)) << C.centre.transpose();
    EXPECT_TRUE(A.normal.isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
    EXPECT_TRUE(B.normal.isApprox(Eigen::Vector3d::UnitY(), 1e-12));
    EXPECT_TRUE(C.normal.isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  }
  {  // pinch: B and C touching (3 cm finger width apart)
    const auto b = hand_boxes(h, "pinch");
    EXPECT_NEAR(pad_of(b[3]).centre.x() - pad_of(b[2]).centre.x(), p.finger_width_m, 1e-12);
  }
  {  // tripod: pads on a circle of radius r, 120° apart, each closing toward the axis
    const auto b = hand_boxes(h, "tripod");
    for (int i = 0; i < 3; ++i) {
      const Pad pad = pad_of(b[static_cast<std::size_t>(1 + i)]);
      const Eigen::Vector2d xy = pad.centre.head<2>();
      EXPECT_NEAR(xy.norm(), r, 1e-12);
      EXPECT_NEAR(pad.normal.head<2>().dot(-xy.normalized()), 1.0, 1e-12);
      EXPECT_NEAR(pad.normal.z(), 0.0, 1e-12);
      const Pad next = pad_of(b[static_cast<std::size_t>(1 + (i + 1) % 3)]);
      EXPECT_NEAR(std::acos(xy.normalized().dot(next.centre.head<2>().normalized())), 2 * M_PI / 3,
                  1e-9);
    }
    // Closed all the way, the pads reach the axis.
    const auto closed = hand_boxes(h, "tripod", {r, r, r});
    for (int i = 1; i <= 3; ++i)
      EXPECT_NEAR(pad_of(closed[static_cast<std::size_t>(i)]).centre.head<2>().norm(), 0.0, 1e-12);
  }
}

TEST(Hand, MeshIsTheBoxes) {
  const Hand h = parallel_jaw_hand();
  const core::Mesh m = hand_mesh(h, "pinch", {0.02, 0.02});
  EXPECT_EQ(m.vertices.size(), 3u * 24u);
  EXPECT_EQ(m.triangles.size(), 3u * 12u);
  const core::Bounds3 b = m.bounds();
  // Palm 0.06 x 0.20 x 0.06 behind z = 0, fingers reaching z = 0.045.
  EXPECT_NEAR(b.min.z(), -0.06, 1e-6);
  EXPECT_NEAR(b.max.z(), 0.045, 1e-6);
  EXPECT_NEAR(b.max.y(), 0.10, 1e-6);
  EXPECT_NEAR(b.max.x(), 0.03, 1e-6);
}

TEST(Hand, BadHandsSayWhy) {
  ParallelJawHand jaw;
  jaw.max_opening_m = 0;
  EXPECT_THROW_WITH((void)parallel_jaw_hand(jaw), std::invalid_argument, "max_opening_m=0");
  jaw = ParallelJawHand{};
  jaw.finger_length_m = std::nan("");
  EXPECT_THROW_WITH((void)parallel_jaw_hand(jaw), std::invalid_argument, "finger_length_m=nan");
  jaw = ParallelJawHand{};
  jaw.friction = -1;
  EXPECT_THROW_WITH((void)parallel_jaw_hand(jaw), std::invalid_argument, "friction=-1");
  ParallelJawShape shape;
  shape.palm_size_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH((void)parallel_jaw_hand({}, shape), std::invalid_argument, "palm box 0");

  ThreeFingerHandParams p;
  p.finger_spacing_m = 0.01;  // narrower than a 3 cm finger
  EXPECT_THROW_WITH((void)three_finger_hand(p), std::invalid_argument, "finger_spacing_m=0.01");
  p = ThreeFingerHandParams{};
  p.finger_length_m = -0.09;
  EXPECT_THROW_WITH((void)three_finger_hand(p), std::invalid_argument, "finger_length_m=-0.09");

  const Hand good = three_finger_hand();
  EXPECT_THROW_WITH((void)hand_boxes(good, "power"), std::invalid_argument, "basic, pinch, tripod");
  EXPECT_THROW_WITH((void)hand_boxes(good, "basic", {0.01, 0.01}), std::invalid_argument,
                    "2 closures given for 3");
  EXPECT_THROW_WITH((void)hand_boxes(good, "basic", {0.01, 0.2, 0.0}), std::invalid_argument,
                    "closure of finger 'B'");
  EXPECT_THROW_WITH((void)hand_boxes(good, "basic", {0.01, -0.001, 0.0}), std::invalid_argument,
                    "closure of finger 'B'");

  Hand tilted = good;  // a finger leaning 0.3 rad: the approach would not move it along an axis
  tilted.preshapes[0].T_hand_finger[0].rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_THROW_WITH(tilted.validate("test"), std::invalid_argument, "one of the finger's axes");
  Hand short_preshape = good;
  short_preshape.preshapes[1].T_hand_finger.pop_back();
  EXPECT_THROW_WITH(short_preshape.validate("test"), std::invalid_argument, "places 2 fingers");
  Hand twice = good;
  twice.preshapes[1].name = "basic";
  EXPECT_THROW_WITH(twice.validate("test"), std::invalid_argument, "repeated");
  Hand no_fingers = good;
  no_fingers.fingers.clear();
  EXPECT_THROW_WITH(no_fingers.validate("test"), std::invalid_argument, "no fingers");
  Hand no_travel = good;
  no_travel.fingers[2].max_travel_m = 0;
  EXPECT_THROW_WITH(no_travel.validate("test"), std::invalid_argument, "max_travel_m=0");
  Hand bad_pose = good;
  bad_pose.preshapes[2].T_hand_finger[1].translation().x() = std::nan("");
  EXPECT_THROW_WITH(bad_pose.validate("test"), std::invalid_argument, "not a finite rigid motion");
}

}  // namespace
}  // namespace wsm::grasp
