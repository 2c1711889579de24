// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Registration of a sequence of views into one model (seeds 000 §3.4, 001 §VI): each new view
// is registered to the growing model — the keypoints and points of the latest views and the
// planes of all of them, in the world frame — not only to the previous view, which limits drift;
// the model's planes are then updated incrementally with the view (seed 001 §III).

#include <optional>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/features/keypoints.h"
#include "wsm/planes/update_planes.h"
#include "wsm/registration/export.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {

struct ModelRegistrarParams {
  RegisterParams registration{};
  /// The model's keypoints and points of the latest this many registered views are matched
  /// (the planes of all views are kept): enough overlap for a camera circling a target, and a
  /// bounded cost per view.
  int model_views = 4;
  std::size_t points_per_view = 15000;  ///< an even subsample of each view kept for ICP
  planes::PlaneUpdateParams planes{};
};

/// One view's registration into the model.
struct ModelStep {
  RegistrationResult result;      ///< T_target_source is T_world_view
  core::Pose T_world_view = core::Pose::Identity();
  bool registered = false;        ///< status ok or not_converged; false: not added (T_world_view is the start pose)
  std::size_t planes_refined = 0; ///< model planes this view refined
  std::size_t planes_added = 0;
};

class WSM_REGISTRATION_EXPORT ModelRegistrar {
 public:
  explicit ModelRegistrar(const ModelRegistrarParams& params = {});

  /// Registers `view` (in its camera frame) into the model and adds it. The first view fixes
  /// the world frame: at `guess` (e.g. T_world_camera from the arm's kinematics) when given,
  /// else at the identity. Later views start from `guess` when given, else from the pose of the
  /// latest registered view. A view that does not register is left out of the model.
  ModelStep add(const RegistrationView& view, const std::optional<core::Pose>& guess = std::nullopt);

  [[nodiscard]] const std::vector<planes::TrackedPlane>& planes() const { return planes_; }
  /// T_world_view of every view given to add, registered or not.
  [[nodiscard]] const std::vector<core::Pose>& poses() const { return poses_; }
  [[nodiscard]] std::size_t keypoint_count() const { return keypoints_.size(); }

 private:
  /// Adds a registered view to the model; records the plane update in `step`.
  void insert(const RegistrationView& view, const core::Pose& T_world_view, int index, ModelStep& step);

  ModelRegistrarParams params_;
  features::KeypointSet keypoints_;       ///< world frame
  std::vector<int> keypoint_view_;        ///< the view each came from
  std::vector<std::uint8_t> keypoint_planar_;  ///< on a plane of its view
  std::vector<planes::TrackedPlane> planes_;  ///< world frame
  std::vector<core::Cloud> view_points_;  ///< per view: world-frame subsample with normals
  std::vector<core::Pose> poses_;
  std::optional<core::Pose> last_registered_;
  /// The latest registered view with a depth view: the model's free-space reference.
  core::Cloud reference_cloud_;
  std::optional<DepthReference> reference_;
  int views_ = 0;
};

}  // namespace wsm::registration
