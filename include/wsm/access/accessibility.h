// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Accessibility analysis by visibility tests (seed 000 §4): inside the target's locality sphere
// the gripper moves on straight lines, so "can the gripper reach, grasp and pull the target out
// along d" becomes "is the target, and then the gripper at the grasp point, fully visible
// along d". Each accessible direction is one orthographic view from the sphere's surface; the
// environment is rasterized once per direction and the target and every gripper sample are
// tested against that one image. A target with planned grasps (seed 002 §IV-C: a grasp database
// "searched at run time for a grasp the arm can execute without collision") has those tested
// instead of samples: each along its own approach line.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/access/export.h"
#include "wsm/access/gripper.h"
#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/octree/locality.h"
#include "wsm/recognize/object_database.h"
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
  /// by itself which of them the arm can reach. With planned grasps: all of them in their own
  /// order, only their width and place on the target checked.
  bool database_grasps = false;
  /// The locality sphere when the model has none: octree::estimate_locality_sphere over the
  /// obstacles (occupied cells and points on the other objects' surfaces).
  octree::LocalityParams locality{};
  /// Seed 002 §IV-C at run time: when the target has planned grasps (ModelObject::grasps with a
  /// preshape other than "default", the unscored grasps of old databases) they are tested
  /// instead of sampling; when it has none but a bounding volume (ModelObject::volume, an
  /// unknown cluster), grasps are planned on it first — on its fitted surface
  /// (ModelObject::surface) when it has one — (recognize::grasps_on_primitive
  /// with the fast path's recognize::fast_grasp_params, the hand planning_hand(gripper), the
  /// jaws' clearance clearance_m). Off: always sampled.
  bool planned_grasps = true;
  /// When planned grasps exist but none survives the tests, sample grasps along the target's
  /// accessible directions as without them (AccessResult::grasp_source and status.detail say
  /// so). On by default: the samples pass the same visibility tests, so they are as free of
  /// the environment, only unscored by the wrench space; and a primitive's few grasps can all
  /// be blocked where a sample still fits (a 8 × 2 × 8 cm cluster on the sim table: its 4
  /// volume grasps all blocked, 7 sampled). Off: the analysis ends with not_found, and its
  /// planned-grasp records say why each failed.
  bool sampled_fallback = true;
  /// Planned grasps whose approach directions agree within this angle share one view (one
  /// render); each is tested with the view's direction, so this bounds the error: 0.005 rad
  /// is 2 mm sideways at 0.4 m, about a pixel. Grasps planned on a primitive's face share
  /// their direction exactly.
  double planned_direction_tolerance_rad = 0.005;
  std::size_t volume_max_grasps = 20;  ///< on-the-fly grasps kept per bounding volume, best first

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
  /// Not one of the object's accessible directions but the approach shared by planned grasps
  /// (within AccessParams::planned_direction_tolerance_rad); quality is then 1.
  bool planned = false;
};

/// A grasp along an accessible direction (seed 000 §4.1-4.4), sampled or planned.
struct GraspCandidate {
  int direction = 0;            ///< index into AccessResult::directions
  double score = 0;             ///< aq = k_o·go + k_d·ad (seed 000 eq. 1)
  /// Sampled: the gripper–object overlap quality in [0, 1] (Fig. 14). Planned: the planned
  /// grasp's quality (recognize::Grasp::quality, its epsilon over the object's best).
  double go = 0;
  /// Accessible-direction quality in [0, 1]: the direction's database quality (1 for a planned
  /// grasp, whose fit across the object its epsilon already measures), times the robot-base
  /// factor when AccessParams::robot_base is set.
  double ad = 0;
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
  /// From the target's planned grasps (AccessResult::grasp_source planned or volume): then
  /// T_world_grasp is exactly T_world_object · T_object_gripper of grasp `planned_index`
  /// (into ModelObject::grasps, or AccessResult::volume_grasps), and the wrench-space figures
  /// are the planned grasp's.
  bool planned = false;
  int planned_index = -1;
  double epsilon = 0;           ///< Ferrari-Canny epsilon (planned only)
  bool force_closure = false;   ///< (planned only)
  std::string preshape;         ///< (planned only)
};

/// Where an analysis' grasps come from.
enum class GraspSource {
  sampled,           ///< sampled across the target along its accessible directions (seed 000 §4.3)
  planned,           ///< the target's planned grasps (ModelObject::grasps, seed 002 §IV-C)
  volume,            ///< planned on the fly on the target's bounding volume (ModelObject::volume)
  sampled_fallback,  ///< planned grasps existed but none survived: sampled instead
};
[[nodiscard]] WSM_ACCESS_EXPORT std::string_view to_string(GraspSource source);

/// What became of one planned grasp.
enum class PlannedGraspStatus {
  accepted,           ///< a GraspCandidate
  too_wide,           ///< its width exceeds the jaws' stroke
  off_target,         ///< its fingertips lie outside the target's bounds grown by clearance_m
  not_accessible,     ///< the target is not fully visible along its approach (m < n, seed 000 §4.1)
  collides,           ///< the gripper meets the environment before it reaches the grasp
  palm_meets_target,  ///< the palm would pass the target's face (the grasp is deeper than the fingers)
};
[[nodiscard]] WSM_ACCESS_EXPORT std::string_view to_string(PlannedGraspStatus status);

struct PlannedGraspResult {
  int index = 0;       ///< into ModelObject::grasps, or AccessResult::volume_grasps
  int direction = -1;  ///< into AccessResult::directions
  PlannedGraspStatus status = PlannedGraspStatus::accepted;
  /// Gripper pixels in the environment's way (collides) or with the palm past the target's
  /// face (palm_meets_target), at the grasp.
  std::uint64_t blocked_px = 0;
};

struct AccessTiming {
  double prepare_ms = 0;     ///< environment meshes built and uploaded, locality sphere, volume grasps
  double directions_ms = 0;  ///< every direction's renders and tests
  double volume_grasps_ms = 0;  ///< planning the bounding volume's grasps (GraspSource::volume)
  double total_ms = 0;
};

struct AccessResult {
  /// ok: at least one grasp; not_found: no direction accessible or no grasp on any.
  core::Status status;
  /// Centred on the target's bounds centre; the radius is the model's, or estimated.
  octree::LocalitySphere locality;
  std::vector<DirectionResult> directions;
  /// Best first (score, then direction, then sample or planned order); unranked with
  /// database_grasps (then in the planned grasps' own order when planned).
  std::vector<GraspCandidate> grasps;
  std::size_t obstacle_cells = 0;       ///< octree cells drawn as obstacles
  AccessTiming timing;
  GraspSource grasp_source = GraspSource::sampled;
  /// One record per planned grasp tested (planned or volume grasps, also when they fell back).
  std::vector<PlannedGraspResult> planned;
  std::vector<recognize::Grasp> volume_grasps;  ///< the on-the-fly grasps, object frame (GraspSource::volume)
  /// How many planned grasps ended with `which`.
  [[nodiscard]] int planned_count(PlannedGraspStatus which) const;
};

/// Runs the accessibility analysis for `model.objects[target_index]`. With planned grasps (see
/// AccessParams::planned_grasps) each is tested along its approach line d = −z of its gripper
/// frame: the target fully visible along d (one view per distinct direction), the gripper,
/// opened to the grasp's width plus clearance_m each side (at most its stroke), reaching the
/// grasp pose along d without meeting the environment (the target is not in its way: the
/// grasp's contacts were planned on its model; only the palm must not pass its face).
/// Otherwise, its accessible directions are the object's own (object frame), or the defaults
/// from its mesh bounds when it has none. The environment is every plane (as a slab), every other object's solid model,
/// and the obstacle octree's occupied cells (and unknown ones unless disallowed) that overlap
/// the locality sphere (drawn as the boundary faces of the obstacle volume), except the parts
/// of cells inside the target's own box grown by `target_margin_m` (occupied) or
/// `target_unknown_margin_m` (unknown): its model explains them. Uses `renderer` for all rasterization (meshes are uploaded and removed again).
/// Throws std::invalid_argument for a target index out of range, an empty target mesh, a
/// planned grasp that is not a rigid transform or has a bad width or quality (naming its
/// index), a bounding volume that is not, or invalid params.
[[nodiscard]] WSM_ACCESS_EXPORT AccessResult analyze_access(render::Renderer& renderer,
                                                            const scene::WorkspaceModel& model,
                                                            std::size_t target_index,
                                                            const AccessParams& params = {});

}  // namespace wsm::access
