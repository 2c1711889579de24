// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// 6D recognition of known objects from 3D SIFT keypoints (seeds 000 §3.2, 001 §IV, 002 §IV-A):
// kd-tree matching with a ratio test -> 3D triangle constraint -> Horn -> ICP with outlier
// rejection -> depth verification -> substitution of the object's points.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/features/keypoints.h"
#include "wsm/recognize/export.h"
#include "wsm/recognize/object_database.h"

namespace wsm::recognize {

struct RecognizeParams {
  // Matching: a randomized kd-forest over all models' descriptors (FLANN's structure).
  double ratio = 0.8;              ///< Lowe's ratio test, second neighbour from another point
  double max_descriptor_distance = 300;  ///< L2 (descriptors have norm 512)
  int kd_trees = 2;
  int kd_checks = 128;             ///< descriptors scored per query: speed against exactness
  /// A match's scene and model keypoints must agree in metric scale (SIFT scale × range / focal
  /// length, the feature's size on the surface) within this factor, when both are known; 0
  /// disables. Chance matches have unrelated scales. On simulated scenes 98 % of the true verified
  /// matches lie within [0.78, 1.55] (RGB-D and stereo alike).
  double max_scale_ratio = 1.7;
  // 3D triangle constraint (seed 000 §3.2).
  bool triangle_constraint = true; ///< false: the ablation — every ratio-test match is used
  double length_tolerance_m = 0.006;   ///< two matched pairs agree when their lengths differ by
  double length_tolerance_rel = 0.04;  ///< at most this + this × the model length
  double min_triangle_height_m = 0.01; ///< thinner (near-collinear) triangles are skipped
  double inlier_distance_m = 0.01;     ///< a match fits a pose when it lands within this
  /// Added to the tolerances per squared metre of range: stereo and structured-light depth
  /// noise grows with the square of the distance (4 mm at 1 m, 16 mm at 2 m).
  double noise_per_m2 = 0.004;
  /// Verified matches for a detection. The seed accepts 3; seed 002 found 6 needed for accuracy.
  /// With 4, flat kitchen cupboards in 7-Scenes took a cereal box's pose (4 chance matches); with
  /// 5 none of the 100 frames does, and simulated detection stays 0.98 (RGB-D) / 0.92 (stereo).
  int min_matches = 5;
  /// Matches of one model kept for verification, the nearest in descriptor space first (the
  /// pairwise compatibility is n² bytes).
  std::size_t max_matches_per_model = 2000;
  // Pose refinement (seed 002 §IV-A).
  bool icp = true;
  int icp_iterations = 10;
  double icp_max_distance_m = 0.02;  ///< pairs farther are never used
  int icp_max_points = 600;          ///< scene points near the model, subsampled to this
  // Depth verification against the scene's organized cloud (when it is given).
  double depth_tolerance_m = 0.015;
  double min_visible_fraction = 0.6;  ///< model surface seen where the scene says it is
  // Substitution: scene points within this of a placed model's surface are "explained" (on a
  // grid of half this size: points up to about 2.5 × this away may count too).
  double explain_distance_m = 0.01;
  int threads = 0;                 ///< 0: one per hardware thread; the result is the same at any count
  std::uint64_t seed = 1;          ///< the kd-forest's random split choices
};

struct Detection {
  std::string model;
  std::string method = "sift";  ///< "sift" (features), or "cad" (edges of the model, CadRecognizer)
  int model_index = -1;
  core::Pose T_scene_object = core::Pose::Identity();  ///< frame of the keypoints / cloud
  int matches = 0;             ///< verified feature matches (inliers of the final pose)
  double feature_rmse_m = 0;   ///< of the verified matches at the final pose
  double rmse_m = 0;           ///< ICP residual of the scene points kept (feature RMSE without ICP)
  int icp_points = 0;
  int icp_iterations = 0;
  bool icp_converged = false;
  double visible_fraction = 1; ///< depth verification (1 when no organized cloud was given)
  double score = 0;            ///< matches × visible fraction
  /// Pose covariance from the final pairs (pose_covariance: rotation about their centroid, rad; then m).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<std::uint32_t> keypoints;  ///< scene keypoint indices of the verified matches
  std::vector<std::uint32_t> features;   ///< the model feature each of them matched
};

struct RecognitionStats {
  std::size_t keypoints = 0;         ///< scene keypoints searched
  std::size_t matches = 0;           ///< after the ratio test, all models
  std::size_t verified = 0;          ///< matches kept by the triangle constraint
  std::size_t hypotheses = 0;        ///< poses tried
  std::size_t rejected_by_depth = 0;
  double match_ms = 0, verify_ms = 0, pose_ms = 0;
};

struct Recognition {
  core::Status status;               ///< ok (detections found), not_found, too_few_points
  std::vector<Detection> detections; ///< best score first
  RecognitionStats stats;
  /// Per cloud point (when a cloud was given): 1 when a detection's model explains it
  /// (substitution: later stages skip these points).
  std::vector<std::uint8_t> explained;
};

/// The scene a recognizer searches.
struct SceneInput {
  const features::KeypointSet* keypoints = nullptr;  ///< 3D, in the scene frame
  /// Keypoint indices to search (the reduced search space); null searches all, and an empty
  /// list nothing (status too_few_points).
  const std::vector<std::uint32_t>* search = nullptr;
  /// Scene points for ICP, depth verification and substitution (organized for depth
  /// verification, with `camera`), in the keypoints' frame; optional.
  const core::Cloud* cloud = nullptr;
  std::optional<core::PinholeCamera> camera{};
};

/// A database prepared for recognition: descriptor kd-trees, surface samples of each model for
/// ICP. Thread-compatible: `recognize` is const and may run from several threads at once.
class WSM_RECOGNIZE_EXPORT Recognizer {
 public:
  /// Throws std::invalid_argument for an inconsistent entry. Models without features are kept
  /// (never detected) and listed by `featureless()`.
  explicit Recognizer(ObjectDatabase db, const RecognizeParams& params = {});
  ~Recognizer();
  Recognizer(Recognizer&&) noexcept;
  Recognizer& operator=(Recognizer&&) noexcept;

  [[nodiscard]] Recognition recognize(const SceneInput& scene) const;
  [[nodiscard]] const ObjectDatabase& database() const;
  [[nodiscard]] const RecognizeParams& params() const;
  [[nodiscard]] std::vector<std::string> featureless() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::recognize
