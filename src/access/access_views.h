// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The views of one accessibility analysis (seed 000 §4.1): the environment uploaded once, one
// orthographic render per direction (the environment's nearest depth, the target's nearest and
// farthest), the target's visibility test m = n, and the gripper's footprints, rendered once
// and shifted to every grasp tested in any view. The sampled and the planned grasps both test
// their gripper against these images.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "access/environment.h"
#include "wsm/access/accessibility.h"
#include "wsm/core/image.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::access::detail {

constexpr float kInf = std::numeric_limits<float>::infinity();

inline float finite_or_inf(float v) { return std::isfinite(v) ? v : kInf; }

/// One gripper footprint in the orthographic image: every pixel the gripper covers, relative
/// to the pixel corner under its origin, with how far its deepest surface lies ahead of the
/// origin (≤ 0: the fingertips are the origin, the rest of the hand trails behind them).
struct Footprint {
  struct Px {
    int du, dv;
    float lead;  // far depth − origin depth
  };
  std::vector<Px> px;
};

/// The square orthographic view of one direction. Pixel (u, v) has its centre at camera
/// x = (u + 0.5 − W/2)·pixel, y likewise; the image is even-sized, so integer shifts of a
/// pixel-corner position are exact.
struct DirectionView {
  render::View view;
  int size = 0;
  double pixel = 0;
  [[nodiscard]] Eigen::Vector3d camera_point(double u_corner, double v_corner, double depth) const {
    return {(u_corner - 0.5 * size) * pixel, (v_corner - 0.5 * size) * pixel, depth};
  }
};

/// The camera axes of a sampled direction: z along the view (−d), x along the target's own
/// axis that is most orthogonal to d, so that a box's faces line up with the pixel grid and its
/// closing axes are the image's rows and columns.
[[nodiscard]] Eigen::Matrix3d camera_axes(const Eigen::Vector3d& d, const Eigen::Matrix3d& R_world_object);

/// The gripper turned by `roll_rad` about the view axis, in the camera frame: roll 0 closes
/// along image y (the gripper's axes are the camera's), −π/2 along image x. Multiples of π/2
/// are exact.
[[nodiscard]] Eigen::Matrix3d gripper_roll(double roll_rad);

/// The analysis' shared state. Built once per analyze_access call; not copyable (it owns the
/// uploads).
class AccessViews {
 public:
  /// Uploads the environment (planes as slabs, the other objects, the octree's obstacle faces)
  /// and the target, and sets result.locality (the model's radius, or estimated, grown to hold
  /// the target and the hand) and result.obstacle_cells. Throws std::invalid_argument naming
  /// `where` for another object with an inconsistent mesh or a non-finite pose.
  AccessViews(render::Renderer& renderer, const scene::WorkspaceModel& model, std::size_t target_index,
              const AccessParams& params, AccessResult& result, const char* where);
  AccessViews(const AccessViews&) = delete;
  AccessViews& operator=(const AccessViews&) = delete;

  /// Renders the view along dr.direction_world with camera axes R_world_camera (its z = −d)
  /// from the locality sphere's surface, and counts the target's pixels (dr.target_px, leaving
  /// out those touching a support plane) and those not hidden by the environment
  /// (dr.visible_px); dr.accessible = m = n > 0. The images stay until the next call.
  void render(const Eigen::Matrix3d& R_world_camera, DirectionResult& dr);

  [[nodiscard]] const core::ImageF32& env_near() const { return depth_[0]; }
  [[nodiscard]] const core::ImageF32& target_near() const { return depth_[1]; }
  [[nodiscard]] const core::ImageF32& target_far() const { return depth_[2]; }
  [[nodiscard]] const DirectionView& view() const { return dv_; }
  [[nodiscard]] const core::Pose& T_world_camera() const { return dv_.view.T_world_camera; }

  /// The gripper at `roll_rad` (gripper_roll) and jaw opening `opening_m`, cached.
  [[nodiscard]] const Footprint& footprint(double roll_rad, double opening_m);

  /// ad of seed 000 eq. (1): `quality`, times (1 + cos θ) / 2 toward the robot base when set.
  [[nodiscard]] double direction_quality(const Eigen::Vector3d& d_world, double quality) const;
  /// Sets c.T_world_access and c.T_world_removal: c.T_world_grasp moved along d to where the
  /// straight line leaves the locality sphere.
  void set_line_ends(GraspCandidate& c, const Eigen::Vector3d& d_world) const;

  [[nodiscard]] const core::Pose& T_world_object() const { return T_world_object_; }
  [[nodiscard]] const core::Bounds3& target_bounds() const { return bounds_; }
  [[nodiscard]] const Eigen::Vector3d& target_centre() const { return centre_; }

 private:
  render::Renderer& renderer_;
  const AccessParams& params_;
  Uploads uploads_;
  core::Pose T_world_object_;
  core::Bounds3 bounds_;
  Eigen::Vector3d centre_;
  double radius_ = 0;
  octree::LocalitySphere sphere_;
  DirectionView dv_;
  render::OrthographicCamera ortho_;
  double hand_length_ = 0;
  std::vector<const core::Plane*> supports_;
  std::vector<render::Instance> env_;
  std::vector<Quad> cell_faces_;
  render::Instance target_instance_;
  std::vector<core::ImageF32> depth_;
  std::map<std::pair<long, long>, Footprint> footprints_;
};

/// The sampled grasps of seed 000 §4.3 along one direction just rendered: samples_per_axis
/// positions across the target's silhouette per closing axis (image rows and columns), each
/// gripper pushed in along the view until it meets the environment or the target, appended to
/// `out` with direction index `di`. Returns how many.
int sample_grasps(AccessViews& views, int di, const DirectionResult& dr, const AccessParams& params,
                  std::vector<GraspCandidate>& out);

}  // namespace wsm::access::detail
