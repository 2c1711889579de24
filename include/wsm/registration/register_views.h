// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SIFT + plane registration of two views (seeds 000 §3.4, 001 §VI), with the ICP baselines of
// icp.h as alternative or refinement.
//
// The seed's steps: (i) reduce the target's keypoints S_{t−1} to S'_{t−1}, those on its
// extracted planes within a bound; (ii) match S'_{t−1} with the source's S_t; (iii) compute the
// transform from the matched pairs with Horn's quaternion method. wsm makes (iii) robust: RANSAC
// over 3-match samples screened by the 3D triangle constraint (seed 000 §3.2), then a joint
// Gauss-Newton refinement of the keypoint pairs and of the source's plane points against the
// target's planes (point-to-plane terms); when too few keypoints lie on planes, or the planar set
// gives no consistent transform, all keypoints are used.

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/features/keypoints.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/registration/export.h"
#include "wsm/registration/icp.h"
#include "wsm/registration/result.h"

namespace wsm::registration {

/// A depth view of a target: its organized cloud (its camera's frame, pixel (u, v) = camera
/// pixel), the camera, and the camera's pose in the target's frame. Feature hypotheses are
/// tested against it for free space: a true transform puts no source point where this camera saw
/// through to a surface behind it.
struct DepthReference {
  const core::Cloud* cloud = nullptr;
  core::PinholeCamera camera{};
  core::Pose T_target_camera = core::Pose::Identity();
};

/// One view as registration sees it, all in the view's own frame. Nothing is copied: the
/// pointed-to data must outlive the call.
struct RegistrationView {
  const features::KeypointSet* keypoints = nullptr;   ///< 3D keypoints (features)
  const core::Cloud* cloud = nullptr;                 ///< the view's points (ICP; plane points)
  std::span<const planes::ExtractedPlane> planes{};   ///< extracted from `cloud` (inliers index it)
  /// Target only: the keypoints known to lie on its planes (a model that keeps them across
  /// views); null computes them with keypoints_on_planes.
  const std::vector<std::uint32_t>* planar_keypoints = nullptr;
  /// Target only: a depth view for the free-space test; without one, hypotheses are compared by
  /// the share of source points near target points.
  std::optional<DepthReference> depth{};
};

/// A view with the data it owns: what `prepare_view` gives.
struct PreparedView {
  features::KeypointSet keypoints;
  core::Cloud cloud;
  std::vector<planes::ExtractedPlane> planes;
  std::optional<core::PinholeCamera> camera;  ///< of an organized cloud
  double planes_ms = 0;
  [[nodiscard]] RegistrationView view() const {
    RegistrationView v{&keypoints, &cloud, planes, nullptr, std::nullopt};
    if (camera && cloud.is_organized()) v.depth = DepthReference{&cloud, *camera, core::Pose::Identity()};
    return v;
  }
};

/// Extracts the planes of `cloud` (its keypoints, when organized, seed stage 1 of the
/// extraction, seed 001 §III) and keeps all three together, with the camera of an organized
/// cloud (`camera`, or else the pinhole its points fit). Planes are optional to registration: a
/// view without any still registers by all its keypoints.
[[nodiscard]] WSM_REGISTRATION_EXPORT PreparedView prepare_view(features::KeypointSet keypoints, core::Cloud cloud,
                                                                const planes::PlaneExtractionParams& params = {},
                                                                const std::optional<core::PinholeCamera>& camera = std::nullopt);

enum class Method { features, icp, features_icp };

/// "features", "icp", "features+icp"; nullopt for anything else.
[[nodiscard]] WSM_REGISTRATION_EXPORT std::optional<Method> parse_method(std::string_view name);
[[nodiscard]] WSM_REGISTRATION_EXPORT std::string_view to_string(Method method);

struct FeatureRegistrationParams {
  // (i) The reduced set S'_{t−1}.
  bool use_planes = true;             ///< false: the seed's "SIFT" variant, all keypoints
  double plane_distance_m = 0.01;     ///< a keypoint lies on a plane within this (+ range noise)
  std::size_t min_planar_keypoints = 30;  ///< fewer on planes: all keypoints are used
  // (ii) Matching: a kd-forest over the source's descriptors.
  double ratio = 0.8;                 ///< Lowe's ratio test
  double max_descriptor_distance = 300;  ///< L2 (descriptors have norm 512)
  int kd_trees = 2;
  int kd_checks = 64;
  /// Each source keypoint keeps only its nearest target keypoint among the matches (one-to-one;
  /// repeated texture otherwise gives many targets one source).
  bool one_to_one = true;
  /// With an initial guess: matches whose source keypoint it places farther than this from the
  /// target keypoint are dropped (0 keeps all). Generous: a guess from arm kinematics is a few
  /// centimetres off, a constant-pose guess along a sequence tens of centimetres.
  double guess_gate_m = 0.0;
  // (iii) RANSAC over triangles.
  double length_tolerance_m = 0.006;  ///< the triangle constraint: two pairs' lengths agree within
  double length_tolerance_rel = 0.03; ///< this + this × the length
  double noise_per_m2 = 0.004;        ///< tolerances grow with the square of the range
  double min_triangle_height_m = 0.02;  ///< thinner samples are rejected
  double inlier_distance_m = 0.015;   ///< a pair fits a pose when it lands within this (+ noise)
  std::size_t min_inliers = 8;        ///< fewer: not_found
  int max_iterations = 2000;
  double confidence = 0.999;
  std::uint64_t seed = 1;
  /// With the views' points given, a hypothesis with fewer inliers replaces the one with most
  /// when it puts a share of the source points (off their planes) on the target's points at
  /// least overlap_ratio times as large, and overlap_margin larger. Repeated texture (a tiled
  /// cloth) gives a transform shifted by a tile more matches than the true one; such shifts put
  /// 0-20 % of the points on the target, the true transforms 13-80 % (simulated tables), while
  /// on real views the hypotheses near the truth differ by less than 1.3 × (7-Scenes 20-30 frames
  /// apart, where a margin alone chose a 26-inlier pose over a 230-inlier one).
  double overlap_ratio = 1.5;
  double overlap_margin = 0.03;
  /// With a depth view of the target (RegistrationView::depth): a hypothesis with fewer inliers
  /// (at least min_alternative_inliers and a tenth of the best's) replaces the one with most
  /// when the share of source points off their planes that the target's camera saw through is
  /// at most half as large and lower by free_space_margin. True transforms: 0-5 % on RGB-D
  /// (simulated tables, 7-Scenes 20-30 frames apart), 13-33 % on dense stereo (its fattened
  /// object edges float in front of the background); tile shifts 25-100 %; a 10 cm-off 7-Scenes
  /// pose 14 %.
  double free_space_margin = 0.05;
  std::size_t min_alternative_inliers = 12;
  // Refinement.
  bool refine_with_planes = true;
  double plane_angle_rad = 0.17;      ///< plane pairs: normals within this after the RANSAC pose
  /// and the source plane's centroid within this of the target plane (a split table's pieces,
  /// a step of 3 cm, must not be paired).
  double plane_offset_m = 0.015;
  std::size_t plane_samples = 400;    ///< source plane points used per plane
  /// Each plane counts as this many keypoint pairs in the refinement (its points are correlated:
  /// a plane constrains three degrees of freedom however many points it has). Kept low because
  /// a real sensor's planes are biased per view: on 7-Scenes (Kinect) the same counter tilts by
  /// up to 1.5° between frames 10 apart; at weight 50 the median error of 7-Scenes pairs rose
  /// from 0.2-0.5 cm (keypoints alone) to 0.3-0.9 cm, at 10 it stays at 0.2-0.6 cm.
  double plane_weight = 10;
  int refine_iterations = 5;
};

struct RegisterParams {
  Method method = Method::features_icp;
  FeatureRegistrationParams features{};
  IcpParams icp{};
  /// The ICP that refines a feature result starts close: it may reject pairs much sooner.
  double refine_icp_max_correspondence_m = 0.02;
};

/// Registers `source` onto `target`: the result's T_target_source maps source coordinates into
/// the target's. `initial` (e.g. from arm kinematics) is used when given, never required: as
/// ICP's start, and, for features, as a gate on matches (guess_gate_m) and a fallback when the
/// features find nothing. Throws std::invalid_argument when the method needs an input the view
/// lacks (features: keypoints; ICP: cloud) or for inconsistent keypoint sets.
[[nodiscard]] WSM_REGISTRATION_EXPORT RegistrationResult register_views(
    const RegistrationView& target, const RegistrationView& source, const RegisterParams& params = {},
    const std::optional<core::Pose>& initial = std::nullopt);

/// The feature + plane registration alone (steps i-iii and refinement). Status too_few_points
/// when a view has fewer keypoints than min_inliers, not_found when no transform has that many.
[[nodiscard]] WSM_REGISTRATION_EXPORT RegistrationResult register_features(
    const RegistrationView& target, const RegistrationView& source, const FeatureRegistrationParams& params = {},
    const std::optional<core::Pose>& initial = std::nullopt);

/// Indices of the target keypoints within plane_distance_m (+ noise_per_m2 × range²) of one of
/// `planes` (step i).
[[nodiscard]] WSM_REGISTRATION_EXPORT std::vector<std::uint32_t> keypoints_on_planes(
    const features::KeypointSet& keypoints, std::span<const planes::ExtractedPlane> planes,
    const FeatureRegistrationParams& params);

}  // namespace wsm::registration
