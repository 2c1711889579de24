// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Verification of feature matches by the 3D triangle constraint (seed 000 §3.2), producing pose
// hypotheses (one per object instance). Used by recognition (model to scene) and registration (view to view).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/features/export.h"

namespace wsm::features {

struct MatchPoint {
  Eigen::Vector3d model;  ///< feature position, object frame
  Eigen::Vector3d scene;  ///< keypoint position, scene frame
  double range = 0;       ///< distance of the scene point from the sensor (its noise grows with it)
};

struct VerifyParams {
  double length_tolerance_m = 0.006;
  double length_tolerance_rel = 0.04;
  double noise_per_m2 = 0.004;  ///< tolerance added per squared metre of range (stereo/structured light)
  double min_triangle_height_m = 0.01;
  double inlier_distance_m = 0.01;
  int min_matches = 4;
  int max_triangles_per_seed = 24;  ///< triangles tried around one seed match
};

struct Hypothesis {
  core::Pose T_scene_object = core::Pose::Identity();
  std::vector<std::uint32_t> inliers;  ///< indices into the MatchPoint list
  double rmse_m = 0;
};

/// The triangle constraint's test of one side: the distance between the two matches' model
/// points and between their scene points agree within length_tolerance_m + length_tolerance_rel ×
/// the model length + the range noise of both ends (a rigid motion keeps lengths).
[[nodiscard]] WSM_FEATURES_EXPORT bool lengths_agree(const MatchPoint& a, const MatchPoint& b, const VerifyParams& p);

/// Smallest height of the triangle (a, b, c): 2·area / longest side. Near-collinear triples have
/// a tiny height and give no stable rotation.
[[nodiscard]] WSM_FEATURES_EXPORT double triangle_min_height(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                             const Eigen::Vector3d& c);

/// Horn's pose (model → scene) of matches[idx]; empty as core::horn_pose is.
[[nodiscard]] WSM_FEATURES_EXPORT std::optional<core::Pose> fit_matches(const std::vector<MatchPoint>& matches,
                                                                        const std::vector<std::uint32_t>& idx);

/// RMS distance of T·model from scene over matches[idx] (0 for none).
[[nodiscard]] WSM_FEATURES_EXPORT double matches_rmse(const std::vector<MatchPoint>& matches,
                                                      const std::vector<std::uint32_t>& idx, const core::Pose& T);

/// The seed's pool procedure, made efficient: matches are tested in the given order (best
/// descriptor distance first). A match seeds triangles with two of its compatible partners
/// (pairs whose scene and model lengths agree), mutually compatible and not near-collinear;
/// the triangle's Horn pose collects the pool's matches that land within the inlier distance;
/// the best triangle's inliers (at least min_matches), refit, become one hypothesis and leave
/// the pool. A seed with no such triangle leaves the pool alone. Compatibility is computed once
/// (n²/2 length checks), never n-choose-3 triangles.
[[nodiscard]] WSM_FEATURES_EXPORT std::vector<Hypothesis> verify_by_triangles(const std::vector<MatchPoint>& matches,
                                                          const std::vector<std::uint32_t>& order,
                                                          const VerifyParams& params, std::size_t* tried = nullptr);

/// The ablation without the constraint: one pose from all matches by Horn, then pairs farther
/// than twice the mean distance dropped and the pose re-estimated (seed 002 §IV-A), until no
/// pair is dropped.
[[nodiscard]] WSM_FEATURES_EXPORT std::vector<Hypothesis> fit_all_matches(const std::vector<MatchPoint>& matches,
                                                      const VerifyParams& params);

/// Matches within the inlier distance (plus range noise) of `T`.
[[nodiscard]] WSM_FEATURES_EXPORT std::vector<std::uint32_t> inliers_of(const std::vector<MatchPoint>& matches, const core::Pose& T,
                                                    const VerifyParams& params, const std::vector<bool>* alive = nullptr);

}  // namespace wsm::features
