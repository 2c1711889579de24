// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A generic hand made of boxes — a palm and fingers whose pads translate along their closing
// directions — with named preshapes (finger placements), for the grasps that seed 002 §IV-C
// simulates GraspIt!-style: "the hand, in one of a few preshapes, moves along each approach
// until it touches, closes, and the grasp is scored". Two hands come ready: the parallel-jaw
// gripper used elsewhere in wsm and a three-finger hand (Robotiq 3-Finger-like).
//
// The finger model is first order: a finger is one rigid box that translates along its
// closing direction, which is what a parallel jaw does exactly and what the phalanges of a
// Robotiq 3-Finger or a Barrett hand do to first order near the contact (their curling, the
// distal joints' wrapping and finger-finger collisions are not modelled).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/parallel_jaw.h"

namespace wsm::grasp {

/// A box of the hand: its centre's pose and its full side lengths.
struct HandBox {
  core::Pose T_hand_box = core::Pose::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

/// One finger: a box in its own frame — x across the finger, y the closing direction (the
/// pad's outward normal), z along the finger toward its tip — spanning x ∈ [−w/2, w/2],
/// y ∈ [−t, 0], z ∈ [0, L]: the pad is the face y = 0, the root at z = 0. Closing by q moves
/// the finger by q along its y.
struct Finger {
  std::string name;
  Eigen::Vector3d size_m = Eigen::Vector3d(0.02, 0.01, 0.045);  ///< (w, t, L)
  double max_travel_m = 0.04;  ///< the farthest closing from the preshape's placement
};

/// A named preshape: each finger's frame in the hand frame at zero closure (fully open).
struct Preshape {
  std::string name;
  std::vector<core::Pose> T_hand_finger;
};

/// A hand. Hand frame: origin at the middle of the palm's face toward the fingers, +z the
/// approach (out of the palm toward the object). The palm boxes do not move; each finger's box
/// must have the hand's z along one of its own axes (so the approach moves it along an axis of
/// its own: the simulation's sweeps are exact).
struct WSM_GRASP_EXPORT Hand {
  std::string name;
  std::vector<HandBox> palm;  ///< fixed boxes (palm, wrist), in the hand frame
  std::vector<Finger> fingers;
  std::vector<Preshape> preshapes;     ///< at least one
  double friction = 0.5;               ///< Coulomb coefficient of the pads
  double torsion_per_force_m = 0.005;  ///< pad torsional friction (soft finger, wrench_space.h)

  /// Throws std::invalid_argument naming `where`, the part and the value unless: there is a
  /// finger and a preshape; every size is finite and > 0; travels finite and > 0; every
  /// preshape has one rigid pose per finger with the hand's z along one of the finger's axes;
  /// preshape names are unique and non-empty; friction and torsion finite and >= 0.
  void validate(const char* where) const;
  /// The preshape of that name; throws std::invalid_argument naming `where` and listing the
  /// hand's preshapes when there is none.
  [[nodiscard]] const Preshape& preshape(std::string_view name, const char* where) const;
};

/// The parallel-jaw gripper's shape beyond what ParallelJawHand says (defaults: the Franka
/// hand's fingers and a palm spanning the stroke).
struct ParallelJawShape {
  double finger_width_m = 0.02;      ///< across the finger (hand x)
  double finger_thickness_m = 0.01;  ///< along the closing axis (hand y)
  Eigen::Vector3d palm_size_m = Eigen::Vector3d(0.06, 0.20, 0.06);  ///< (x, y, z), behind z = 0
};

/// The two-finger parallel gripper: fingers "left" (at y = −max_opening_m / 2, closing +y) and
/// "right" (mirrored), each `finger_length_m` long with a travel of max_opening_m / 2 (they
/// meet in the middle), one preshape "pinch". The whole inner face of a finger is its pad
/// (ParallelJawHand::pad_depth_m is not used here: the simulation finds where the pad touches).
/// Throws std::invalid_argument for non-finite or non-positive sizes or negative friction.
[[nodiscard]] WSM_GRASP_EXPORT Hand parallel_jaw_hand(const ParallelJawHand& jaw = {},
                                                      const ParallelJawShape& shape = {});

/// A three-finger hand (defaults: about a Robotiq 3-Finger's size — 155 mm between opposing
/// pads when open, 9 cm fingers).
struct ThreeFingerHandParams {
  double max_opening_m = 0.155;  ///< gap between opposing pads when open (twice the pads' radius)
  double finger_width_m = 0.03;
  double finger_thickness_m = 0.015;
  double finger_length_m = 0.09;
  /// "basic": centre distance of the two side-by-side fingers (along hand x).
  double finger_spacing_m = 0.07;
  Eigen::Vector3d palm_size_m = Eigen::Vector3d(0.15, 0.15, 0.08);  ///< behind z = 0
  double friction = 0.5;
  double torsion_per_force_m = 0.005;
};

/// The three-finger hand: fingers "A" (the thumb), "B" and "C", each travelling up to the
/// hand's axis (max_opening_m / 2). Preshapes:
/// - "basic" (cylindrical): B and C side by side at y = −max_opening_m / 2, x = ∓finger_spacing_m /
/// 2,
///   closing +y; A opposite them at y = +max_opening_m / 2, closing −y — for boxes and the
///   sides of cylinders (the hand's x along the cylinder's axis);
/// - "pinch": as basic with B and C touching (spacing = finger width): a narrower grasp;
/// - "tripod" (spherical): the three at 120° about the hand's z at radius max_opening_m / 2,
///   each closing toward the axis — for spheres and cylinder caps.
/// Throws std::invalid_argument for non-finite or non-positive sizes, a spacing narrower than
/// a finger, or negative friction.
[[nodiscard]] WSM_GRASP_EXPORT Hand three_finger_hand(const ThreeFingerHandParams& params = {});

/// The hand's boxes in the hand frame — palm boxes, then one per finger — with the fingers of
/// `preshape` closed by `closure_m` (one value per finger, each in [0, max_travel_m]; empty: all
/// open). Throws std::invalid_argument for an invalid hand, an unknown preshape or closures of
/// the wrong count or out of range.
[[nodiscard]] WSM_GRASP_EXPORT std::vector<HandBox> hand_boxes(
    const Hand& hand, std::string_view preshape, const std::vector<double>& closure_m = {});

/// The same boxes as one mesh in the hand frame (for drawing and collision checks).
[[nodiscard]] WSM_GRASP_EXPORT core::Mesh hand_mesh(const Hand& hand, std::string_view preshape,
                                                    const std::vector<double>& closure_m = {});

/// A finger's box (centre pose in the hand frame, sizes) when placed at T_hand_finger and
/// closed by q: the one definition of the finger frame above.
[[nodiscard]] WSM_GRASP_EXPORT HandBox finger_box(const Finger& finger,
                                                  const core::Pose& T_hand_finger, double q);

}  // namespace wsm::grasp
