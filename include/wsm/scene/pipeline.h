// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The modelling pipeline (seed 000 §3, Table 1): one cycle per view — keypoints, planes,
// registration of the view into the growing model, recognition of known objects in the reduced
// search space, masking of what they explain, the leftover points into the obstacle octree —
// and, once all views are in, the fused WorkspaceModel with each element's provenance. It only
// composes the stage modules; each stage stays callable alone.
//
// Order within a view: the seed registers "the next view" at the end of a cycle, which needs
// that view's keypoints and planes; here a view's own registration runs right after its planes,
// so that recognition, masking and the octree of the same view already have its world pose. The
// work is the same; the stage table lists the stages in the seed's order.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/features/keypoints.h"
#include "wsm/octree/build.h"
#include "wsm/octree/locality.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/recognize/cad_recognizer.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/registration/model_registrar.h"
#include "wsm/scene/cluster_objects.h"
#include "wsm/scene/export.h"
#include "wsm/scene/object_fusion.h"
#include "wsm/scene/self_filter.h"
#include "wsm/scene/voxel_points.h"
#include "wsm/scene/workspace_model.h"
#include "wsm/segment/search_space.h"
#include "wsm/segment/table_scene.h"

namespace wsm::scene {

/// How a view's 3D keypoints are made: SIFT lifted with depth (RGB-D, TOF) or stereo-sis SIFT
/// (a rectified pair; its dense cloud is matched over [min_depth_m, max_depth_m]).
struct KeypointParams {
  features::SiftParams sift{};
  features::DepthLiftParams lift{};       ///< focal_px is taken from the view's camera
  features::StereoMatchParams stereo{};   ///< min/max depth are taken from below
  double min_depth_m = 0.3;               ///< stereo views: the depth range matched
  double max_depth_m = 3.0;
};

/// Every stage's parameters. The defaults are the stage modules' own.
struct PipelineParams {
  KeypointParams keypoints{};
  planes::PlaneExtractionParams planes{};
  /// Recognition searches only the keypoints above the view's table (seed 000 §3.2); false, or
  /// no table in the view: every keypoint.
  bool reduce_search_space = true;
  segment::TableParams table{};
  segment::SearchSpaceParams search_space{};
  recognize::RecognizeParams recognition{};
  ObjectFusionParams fusion{};
  SelfFilterParams masking{};
  octree::OctreeParams octree{};
  /// The locality sphere around the target (seed 000 §3.3): radius_m > 0 fixes it; 0 estimates
  /// it from the obstacles around the target (octree::estimate_locality_sphere).
  double locality_radius_m = 0;
  octree::LocalityParams locality{};
  registration::ModelRegistrarParams registration{};
  /// Start each view's registration from the camera pose the input carries (the arm's
  /// kinematics); the model's world frame is then the input's. False: features alone, the first
  /// view's camera frame is the world.
  bool use_camera_poses = true;
  /// With use_camera_poses: feature matches that the view's input pose places farther than this
  /// from their model keypoint are dropped (the registration's guess_gate_m, when that is 0).
  /// An arm's kinematics is a few centimetres off; repeated texture and symmetric views can
  /// otherwise win with a transform tens of centimetres away (seen: 32 cm on a two-view sim
  /// scene). 0 keeps every match.
  double kinematics_gate_m = 0.1;
  /// Database models with fewer SIFT features than recognize::kMinSiftFeatures (textureless
  /// objects) are found by their CAD edges inside the view's table clusters (seed 003 §IV-B,
  /// recognize::CadRecognizer with its defaults); their detections join the SIFT ones.
  bool cad_matching = true;
  /// Unknown objects as bounding volumes (seed 002 §IV-B): the obstacle points of every view (the
  /// octree's; once a view has named a table, those from 5 cm below it to 5 cm above
  /// clusters.max_height_m) are also merged on clusters.voxel_m voxels in the world frame, and
  /// at finish the clusters standing on the model's table that no plane or recognized object
  /// explains become ModelObjects (known = false, "cluster_<k>", after the recognized ones)
  /// modelled by their upright bounding volumes (scene::cluster_objects), next to the octree:
  /// solids the planner collides with and grasp targets. On by default: a robot's model should
  /// hold the objects it sees, not only their octree cells (measured: the simulated pipeline,
  /// cycle and access tests pass either way; `wsm demo` seeds 2-6 find a pick plan either way,
  /// seed 2 among 5 grasps instead of 7, the volumes blocking two); off, the model is the
  /// recognized objects and the octree.
  bool unknown_objects = true;
  ClusterObjectParams clusters{};           ///< clusters.voxel_m must be > 0 here (bounded memory)
  std::size_t unknown_max_voxels = 500000;  ///< the voxels kept over all views (VoxelPointsParams)
  /// A target point (TargetChoice::point) in a cluster's volume or within this of it makes the
  /// nearest such cluster the target, when no recognized object is.
  double cluster_target_distance_m = 0.02;
};

/// One view as the pipeline takes it. Exactly one of: `depth` given through `cloud` (an
/// organized cloud in the camera frame, RGB-D or TOF, with `image` its registered colour), or a
/// rectified stereo pair (`image` the left, `right`, `baseline_m`; the cloud is computed).
/// Views without an image give planes, registration by ICP and obstacles, but no keypoints.
struct PipelineView {
  std::string name;
  core::Cloud cloud;                       ///< camera frame; empty for a stereo pair
  core::ImageU8 image;                     ///< colour or grey; left image of a pair
  core::ImageU8 right;                     ///< stereo only
  double baseline_m = 0;                   ///< stereo only
  std::optional<core::PinholeCamera> camera;
  std::optional<core::Pose> T_world_camera;  ///< from the arm (or the dataset's poses)
};

/// The wall time of each stage of one view, milliseconds (seed 000 Table 1's rows).
struct ViewTimings {
  double keypoints_ms = 0;     ///< SIFT and lifting (stereo: dense matching too)
  double planes_ms = 0;        ///< plane extraction
  double recognition_ms = 0;   ///< table choice, search space, matching, pose, verification
  double masking_ms = 0;       ///< self filter (render the recognized objects into the view)
  double octree_ms = 0;        ///< the view's obstacle points into the octree builder (and the
                               ///< unknown objects' voxels)
  double registration_ms = 0;  ///< the view into the model
  double total_ms = 0;         ///< of the whole view, including what the rows leave out
};

/// What one view did.
struct ViewReport {
  std::string name;
  int index = 0;                    ///< position in the sequence given
  std::optional<core::PinholeCamera> camera;  ///< of its organized cloud (given or fitted)
  registration::ModelStep step;     ///< its registration into the model
  std::size_t keypoints = 0;
  std::size_t search_space = 0;     ///< keypoints recognition searched
  std::size_t planes = 0;           ///< extracted in the view
  int table = -1;                   ///< index of its table among them, -1 when none
  std::vector<recognize::Detection> detections;  ///< camera frame, after the free-space check
  std::size_t rejected_detections = 0;  ///< the sensor saw through them (seed 002 §V-B)
  std::size_t obstacle_points = 0;  ///< given to the octree
  std::size_t measured_points = 0;
  ViewTimings timing;
};

/// The end of modelling: the octree's build on all views.
struct FinishReport {
  double octree_build_ms = 0;
  /// The unknown objects' clustering (PipelineParams::unknown_objects): its counts and times, and
  /// its status — not_found with the reason when it is off or the model has no table.
  ClusterObjectStats clusters;
  std::size_t unknown_voxels = 0;   ///< the views' obstacle points kept on voxels for them
  std::size_t unknown_dropped = 0;  ///< points beyond unknown_max_voxels (none: the bound held)
  octree::LocalitySphere locality;
  std::string locality_source;  ///< "given", "target" (the recognized target), "obstacles"
  core::Status status;          ///< ok; not_found when no view registered
};

/// The target the model is built around: a database model by name, or a point (world frame of
/// the model), or nothing (the sphere around the obstacles' centroid, no target flagged).
struct TargetChoice {
  std::string model;                    ///< database object name
  std::optional<Eigen::Vector3d> point;  ///< world frame
};

/// Builds one WorkspaceModel from a sequence of views. Not thread-safe; one per sequence. The
/// renderer (for masking) is created on first use when a database is given.
class WSM_SCENE_EXPORT ModelBuilder {
 public:
  /// `database` may be empty (no recognition, no masking). Throws std::invalid_argument for
  /// invalid parameters, or a target model that is not in the database.
  ModelBuilder(recognize::ObjectDatabase database, const TargetChoice& target, const PipelineParams& params = {});
  ~ModelBuilder();
  ModelBuilder(ModelBuilder&&) noexcept;
  ModelBuilder& operator=(ModelBuilder&&) noexcept;

  /// One cycle on `view` (see the top of this file). A view that does not register is
  /// reported and contributes nothing else. Throws std::invalid_argument naming the view for a
  /// view without a camera when it needs one (stereo, masking, the octree), a cloud that is
  /// not organized with an image, or sizes that do not match.
  ViewReport add_view(PipelineView view);

  /// Builds the octree on every view added and returns the model: the registrar's planes with
  /// their bounds, the fused objects with their database meshes and access directions, then the
  /// unknown clusters' bounding volumes (PipelineParams::unknown_objects), the target flagged,
  /// the octree, the locality sphere, the views with their poses, and every element's
  /// provenance. Call once, after the last view.
  [[nodiscard]] WorkspaceModel finish(FinishReport* report = nullptr);

  [[nodiscard]] const PipelineParams& params() const;
  [[nodiscard]] std::size_t view_count() const;
  /// An even subsample (at most 200 000) of the obstacle points of every view, world frame: the
  /// points the octree was built from, for display.
  [[nodiscard]] const std::vector<Eigen::Vector3f>& obstacle_sample() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::scene
