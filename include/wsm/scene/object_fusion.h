// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Known objects across views (issue 7's fusion): a detection of a model near an object already
// in the model is the same object seen again, and refines its pose; others are new objects.

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsm/core/pose.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/scene/export.h"

namespace wsm::scene {

struct FusedObject {
  std::string model;
  int model_index = -1;
  core::Pose T_world_object = core::Pose::Identity();
  int views = 0;           ///< detections merged into it
  double weight = 0;       ///< Σ verified matches of those detections
  double best_score = 0;
  // Running sums of the weighted mean (translation; sign-aligned quaternion).
  Eigen::Vector3d sum_translation = Eigen::Vector3d::Zero();
  Eigen::Vector4d sum_quaternion = Eigen::Vector4d::Zero();
};

struct ObjectFusionParams {
  /// A detection of the same model whose origin lies within this of an object is that object.
  double merge_distance_m = 0.05;
  /// Its orientation joins the mean when within this of the object's; farther (a symmetric
  /// object's free rotation, a flipped pose) only its position does.
  double merge_angle_rad = 0.35;
};

/// Merges the detections of one view (camera frame) taken at T_world_camera into `objects`: each
/// detection joins the nearest object of its model within merge_distance_m, or starts a new one.
/// The pose is the mean weighted by verified matches (translation; orientation by the
/// normalised sign-aligned quaternion sum, Markley et al. 2007's approximation for close
/// rotations).
WSM_SCENE_EXPORT void merge_detections(std::vector<FusedObject>& objects, std::span<const recognize::Detection> detections,
                                       const core::Pose& T_world_camera, const ObjectFusionParams& params = {});

}  // namespace wsm::scene
