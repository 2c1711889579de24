// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/registration/model_registrar.h"

#include <algorithm>
#include <stdexcept>

#include "wsm/core/organized_normals.h"

namespace wsm::registration {

namespace {

// An even subsample of the view's finite points with their normals (organized neighbourhood,
// when the cloud is organized), in the world frame.
core::Cloud world_sample(const core::Cloud& cloud, const core::Pose& T, std::size_t max_points) {
  core::Cloud s;
  const std::size_t finite = cloud.count_finite();
  const std::size_t stride = std::max<std::size_t>(1, (finite + max_points - 1) / std::max<std::size_t>(1, max_points));
  const bool normals = cloud.has_normals() || cloud.is_organized();
  for (std::size_t i = 0, k = 0; i < cloud.size(); ++i) {
    if (!cloud.is_finite(i) || k++ % stride != 0) continue;
    Eigen::Vector3f n = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    if (cloud.has_normals()) {
      n = cloud.normals[i];
    } else if (cloud.is_organized()) {
      n = core::organized_normal(cloud, static_cast<int>(i % cloud.width), static_cast<int>(i / cloud.width));
    }
    if (normals && !n.allFinite()) continue;
    s.positions.push_back(cloud.positions[i]);
    if (normals) s.normals.push_back(n);
  }
  s.width = s.positions.size();
  s.height = 1;
  return core::transformed(s, T);
}

}  // namespace

ModelRegistrar::ModelRegistrar(const ModelRegistrarParams& params) : params_(params) {
  if (params.model_views < 1 || params.points_per_view < 10) {
    throw std::invalid_argument("wsm::registration::ModelRegistrar: model_views must be >= 1, points_per_view >= 10");
  }
}

void ModelRegistrar::insert(const RegistrationView& view, const core::Pose& T_world_view, int index, ModelStep& step) {
  if (view.keypoints != nullptr) {
    const std::vector<std::uint32_t> planar =
        keypoints_on_planes(*view.keypoints, view.planes, params_.registration.features);
    std::vector<std::uint8_t> on_plane(view.keypoints->size(), 0);
    for (const std::uint32_t i : planar) on_plane[i] = 1;
    const Eigen::Matrix3f R = T_world_view.linear().cast<float>();
    const Eigen::Vector3f t = T_world_view.translation().cast<float>();
    for (std::size_t i = 0; i < view.keypoints->size(); ++i) {
      if (!view.keypoints->keypoints[i].position.allFinite()) continue;
      keypoints_.push_back(*view.keypoints, i);
      features::Keypoint3D& k = keypoints_.keypoints.back();
      k.position = R * k.position + t;
      if (k.normal.allFinite()) k.normal = R * k.normal;
      keypoint_view_.push_back(index);
      keypoint_planar_.push_back(on_plane[i]);
    }
  }
  if (view.depth && view.depth->cloud != nullptr) {
    reference_cloud_ = *view.depth->cloud;
    reference_ = DepthReference{&reference_cloud_, view.depth->camera, T_world_view * view.depth->T_target_camera};
  }
  if (view.cloud != nullptr) {
    view_points_.push_back(world_sample(*view.cloud, T_world_view, params_.points_per_view));
    const core::Cloud world = core::transformed(*view.cloud, T_world_view);
    planes::PlaneUpdateParams pp = params_.planes;
    pp.view = index;
    planes::PlaneUpdate up = planes::update_planes(planes_, world, {}, pp);
    if (up.status == core::StatusCode::ok) {
      planes_ = std::move(up.planes);
      step.planes_refined = up.refined;
      step.planes_added = up.added;
    }
  } else {
    view_points_.emplace_back();
  }
}

ModelStep ModelRegistrar::add(const RegistrationView& view, const std::optional<core::Pose>& guess) {
  ModelStep step;
  const int index = views_++;
  if (!last_registered_) {
    // The first view fixes the world frame.
    step.T_world_view = guess.value_or(core::Pose::Identity());
    step.registered = true;
    step.result.status = core::StatusCode::ok;
    step.result.T_target_source = step.T_world_view;
    step.result.converged = true;
    insert(view, step.T_world_view, index, step);
    poses_.push_back(step.T_world_view);
    last_registered_ = step.T_world_view;
    return step;
  }
  // The model as a target view: keypoints and points of the latest views, all planes.
  const int oldest = index - params_.model_views;
  features::KeypointSet keys;
  std::vector<std::uint32_t> planar;
  for (std::size_t i = 0; i < keypoints_.size(); ++i) {
    if (keypoint_view_[i] < oldest) continue;
    if (keypoint_planar_[i] != 0) planar.push_back(static_cast<std::uint32_t>(keys.size()));
    keys.push_back(keypoints_, i);
  }
  core::Cloud points;
  for (std::size_t v = view_points_.size() > static_cast<std::size_t>(params_.model_views)
                           ? view_points_.size() - static_cast<std::size_t>(params_.model_views)
                           : 0;
       v < view_points_.size(); ++v) {
    points.positions.insert(points.positions.end(), view_points_[v].positions.begin(), view_points_[v].positions.end());
    points.normals.insert(points.normals.end(), view_points_[v].normals.begin(), view_points_[v].normals.end());
  }
  if (points.normals.size() != points.positions.size()) points.normals.clear();
  points.width = points.positions.size();
  points.height = 1;
  std::vector<planes::ExtractedPlane> model_planes;
  for (const planes::TrackedPlane& p : planes_) model_planes.push_back({p.plane, {}, p.rmse_m, 0});
  RegistrationView target{&keys, &points, model_planes, &planar, reference_};
  RegisterParams rp = params_.registration;
  // Without keypoints in the model or the view, only ICP can register.
  if (rp.method != Method::icp && (view.keypoints == nullptr || keys.empty())) rp.method = Method::icp;
  if (rp.method == Method::icp && (view.cloud == nullptr || points.empty())) {
    step.result.status = core::StatusCode::too_few_points;
    step.T_world_view = guess.value_or(*last_registered_);
    poses_.push_back(step.T_world_view);
    return step;
  }
  const core::Pose start = guess.value_or(*last_registered_);
  step.result = register_views(target, view, rp, start);
  // ICP at its iteration limit still gives its best pose (not_converged); only views with no
  // transform at all (not_found, too_few_points) are left out.
  step.registered = step.result.status == core::StatusCode::ok || step.result.status == core::StatusCode::not_converged;
  step.T_world_view = step.registered ? step.result.T_target_source : start;
  if (step.registered) {
    insert(view, step.T_world_view, index, step);
    last_registered_ = step.T_world_view;
  }
  poses_.push_back(step.T_world_view);
  return step;
}

}  // namespace wsm::registration
