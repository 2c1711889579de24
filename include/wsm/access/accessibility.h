// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Accessibility analysis by visibility tests (seed 000 §4): inside the target's locality sphere
// the gripper moves on straight lines, so "can the gripper reach, grasp and pull the target out
// along d" becomes "is the target, and then the gripper at the grasp point, fully visible
// along d". Each accessible direction is one orthographic view from the sphere's surface; the
// environment is rasterized once per direction and the target and every gripper sample are
// tested against that one image.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wsm/access/export.h"
#include "wsm/access/gripper.h"
#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/octree/locality.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::access {

struct AccessParams {
  GripperParams gripper{};
  /// A gripper given as a mesh (gripper frame as in GripperParams, fingers open at
  /// gripper.max_opening_m) instead of the boxes; gripper.finger_length_m still gives the depth
  /// the fingers can reach past the object's face.
  std::optional<core::Mesh> gripper_mesh{};
  /// Pixel edge of the orthographic views, metres. Thin obstacles narrower than this can fall
  /// between pixel centres; the line pass finds them (seed 000 §4.2).
  double pixel_m = 0.002;
  int max_image_px = 512;  ///< the pixel grows when the target and gripper need more than this
  bool line_pass = true;   ///< boundary offset by drawing every triangle's edges (seed 000 §4.2)
  /// Unknown octree cells count as obstacles (what is not seen may be there). Off: only
  /// occupied cells block.
  bool unknown_is_obstacle = true;
  int samples_per_axis = 10;  ///< grasp samples across the face, per closing axis
  /// Jaw opening beyond the object's width on each side, and the least gap kept to obstacles
  /// along the approach.
  double clearance_m = 0.005;
  /// Target surface within this height of a supporting plane touches it: contact, not
  /// occlusion (an object slides out along its table).
  double contact_tolerance_m = 0.004;
  double min_overlap_m = 0.01;    ///< least finger–object overlap along the approach for a grasp
  double plane_thickness_m = 0.03;///< planes are solid slabs this thick behind their surface
  /// Occupied octree cells wholly inside the target's box grown by this are the target's own
  /// (points the masking missed), not obstacles: about a recognized object's pose error plus a
  /// finest cell.
  double target_margin_m = 0.015;
  /// The same for unknown cells, which reach farther: free-space carving leaves a shell of
  /// unknown cells 1-3 cm thick around every surface it measured, the target's included (its
  /// free margin plus the cells its oblique views see past the surface).
  double target_unknown_margin_m = 0.03;
  /// Weights of seed 000 eq. (1), aq = k_o·go + k_d·ad.
  double k_o = 0.5, k_d = 0.5;
  /// World position of the robot base. When set, ad = quality · (1 + cos θ) / 2 with θ between
  /// the direction and the way from the target to the base (front faces as seen from the
  /// robot are easier, seed 000 §4.3); otherwise ad is the database quality alone.
  std::optional<Eigen::Vector3d> robot_base{};
  /// The baseline of seed 000 Table 2 ("without accessibility analysis"): every direction's
  /// grasps as the database gives them, whether the direction is accessible or not, with the
  /// fingertips' depth found against the target alone (the environment is not looked at) and
  /// the grasps left in direction, then sample order (no ranking). The planner then finds out
  /// by itself which of them the arm can reach.
  bool database_grasps = false;
  /// The locality sphere when the model has none: octree::estimate_locality_sphere over the
  /// obstacles (occupied cells and points on the other objects' surfaces).
  octree::LocalityParams locality{};

  /// Throws std::invalid_argument naming `where` for non-finite or out-of-range values.
  void validate(const char* where) const;
};

/// The visibility test of the target along one accessible direction (seed 000 §4.1, Fig. 12).
struct DirectionResult {
  Eigen::Vector3d direction_object = Eigen::Vector3d::UnitX();  ///< as in the database
  Eigen::Vector3d direction_world = Eigen::Vector3d::UnitX();   ///< from the target toward the gripper
  double quality = 1;             ///< the database's direction quality
  std::uint64_t target_px = 0;    ///< m: pixels of the target rendered alone (contact pixels left out)
  std::uint64_t visible_px = 0;   ///< n: of those, not hidden by the environment
  bool accessible = false;        ///< m = n > 0: the target can be pulled out along the direction
  int grasps = 0;                 ///< grasp candidates found along it
  double time_ms = 0;
};

/// A grasp along an accessible direction (seed 000 §4.1-4.4).
struct GraspCandidate {
  int direction = 0;            ///< index into AccessResult::directions
  double score = 0;             ///< aq = k_o·go + k_d·ad (seed 000 eq. 1)
  double go = 0;                ///< gripper–object overlap quality in [0, 1] (Fig. 14)
  double ad = 0;                ///< accessible-direction quality in [0, 1]
  double overlap_m = 0;         ///< how far the fingertips pass the object's face
  double opening_m = 0;         ///< jaw opening on the approach
  /// p: gripper pixels at the full-depth grasp, q: those not hidden by the environment or the
  /// target. p = q: the gripper reaches the full depth; q < p: it stops short (partial access).
  std::uint64_t gripper_px = 0, gripper_visible_px = 0;
  double shortfall_m = 0;       ///< how far short of the full depth it stops (0 when p = q)
  core::Pose T_world_grasp = core::Pose::Identity();    ///< gripper frame at the grasp
  core::Pose T_world_access = core::Pose::Identity();   ///< where the line enters the sphere
  /// Where the removal, the access path reversed with the object held, leaves the sphere: the
  /// same gripper pose as T_world_access (seed 000 §4: "the removal path is the inverse of the
  /// access path").
  core::Pose T_world_removal = core::Pose::Identity();
};

struct AccessTiming {
  double prepare_ms = 0;     ///< environment meshes built and uploaded, locality sphere
  double directions_ms = 0;  ///< every direction's renders and tests
  double total_ms = 0;
};

struct AccessResult {
  /// ok: at least one grasp; not_found: no direction accessible or no grasp on any.
  core::Status status;
  /// Centred on the target's bounds centre; the radius is the model's, or estimated.
  octree::LocalitySphere locality;
  std::vector<DirectionResult> directions;
  std::vector<GraspCandidate> grasps;   ///< best first (score, then direction, then sample order); unranked with database_grasps
  std::size_t obstacle_cells = 0;       ///< octree cells drawn as obstacles
  AccessTiming timing;
};

/// Runs the accessibility analysis for `model.objects[target_index]`. Its accessible
/// directions are the object's own (object frame), or the defaults from its mesh bounds when
/// it has none. The environment is every plane (as a slab), every other object's solid model,
/// and the obstacle octree's occupied cells (and unknown ones unless disallowed) that overlap
/// the locality sphere (drawn as the boundary faces of the obstacle volume), except the parts
/// of cells inside the target's own box grown by `target_margin_m` (occupied) or
/// `target_unknown_margin_m` (unknown): its model explains them. Uses `renderer` for all rasterization (meshes are uploaded and removed again).
/// Throws std::invalid_argument for a target index out of range, an empty target mesh or
/// invalid params.
[[nodiscard]] WSM_ACCESS_EXPORT AccessResult analyze_access(render::Renderer& renderer,
                                                            const scene::WorkspaceModel& model,
                                                            std::size_t target_index,
                                                            const AccessParams& params = {});

}  // namespace wsm::access
