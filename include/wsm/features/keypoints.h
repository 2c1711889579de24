// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// 3D SIFT keypoints: SIFT on the colour / left image, each keypoint lifted to 3D from depth
// (RGB-D) or from stereo ("stereo-sis SIFT", seed 000 §3.2, §3.5), with a surface normal from
// its 8-neighbourhood (seed 001 Fig. 2).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/features/export.h"

namespace wsm::features {

/// SIFT descriptors have 128 components; OpenCV's are integers 0…255 stored as floats, so
/// wsm keeps them as bytes (4× smaller, lossless).
inline constexpr int kDescriptorSize = 128;

/// One keypoint with its 3D position. Positions and normals are in the frame of the cloud or
/// camera they came from (camera frame for a sensor view, object frame in a database).
struct Keypoint3D {
  Eigen::Vector2f pixel{0, 0};        ///< sub-pixel image position (left image for stereo)
  float scale = 0;                    ///< SIFT scale: diameter of the meaningful neighbourhood, px
  float orientation_rad = 0;          ///< SIFT dominant orientation, image frame
  float response = 0;                 ///< SIFT detector response (contrast)
  Eigen::Vector3f position{0, 0, 0};  ///< metres
  Eigen::Vector3f normal{0, 0, 0};    ///< unit, facing the sensor; NaN when unknown
  float disparity = 0;                ///< stereo only: left − right column, px
  /// The keypoint's size on the surface, m: scale × range / focal length. Scale-invariant, so a
  /// match between a scene and a model keypoint must roughly agree in it; 0 when unknown.
  float metric_scale = 0;
};

/// Keypoints and their descriptors: row i of `descriptors` (kDescriptorSize bytes) belongs to
/// keypoints[i].
struct KeypointSet {
  std::vector<Keypoint3D> keypoints;
  std::vector<std::uint8_t> descriptors;
  [[nodiscard]] std::size_t size() const { return keypoints.size(); }
  [[nodiscard]] bool empty() const { return keypoints.empty(); }
  [[nodiscard]] std::span<const std::uint8_t> descriptor(std::size_t i) const {
    return {descriptors.data() + i * kDescriptorSize, static_cast<std::size_t>(kDescriptorSize)};
  }
  /// Appends keypoint i of `other`.
  void push_back(const KeypointSet& other, std::size_t i);
  /// Throws std::invalid_argument naming `where` unless descriptors hold size() rows.
  void check_consistent(const char* where) const;
};

/// OpenCV SIFT's parameters (Lowe 2004's, but for the contrast threshold).
struct SiftParams {
  int max_features = 0;              ///< keep the strongest N; 0 = all
  int octave_layers = 3;
  /// Half of Lowe's 0.04: printed packaging seen at 0.7-1 m has low-contrast detail; on the
  /// simulator's cluttered scenes detection rose from 0.81 to 0.90 (RGB-D) with 0.02.
  double contrast_threshold = 0.02;
  double edge_threshold = 10;
  double sigma = 1.6;
};

/// SIFT keypoints of an 8-bit grey or RGB image (2D only: positions and normals zero). Pixels
/// where `mask` is 0 are skipped when a mask of the image's size is given. Deterministic. Throws
/// std::invalid_argument for an empty image, a channel count other than 1 or 3, a mask of
/// another size, or bad parameters.
[[nodiscard]] WSM_FEATURES_EXPORT KeypointSet detect_sift(const core::ImageU8& image, const SiftParams& params = {},
                                                          const core::ImageU8* mask = nullptr);

struct DepthLiftParams {
  /// A keypoint is kept when the cloud point at its pixel is valid; else the nearest valid
  /// point within this many pixels whose range is within `max_range_spread_m` of the others.
  int search_radius_px = 1;
  double max_range_spread_m = 0.02;
  int normal_step_px = 2;  ///< neighbour distance of the normal's triangle fan
  double focal_px = 0;     ///< the camera's focal length, for metric scales; 0 leaves them unknown
};

/// RGB-D: gives each keypoint the 3D position and normal of the organized cloud (registered
/// with the image, same size) at its pixel, and its metric scale when params.focal_px > 0;
/// keypoints without valid depth are dropped. Throws std::invalid_argument for an unorganized
/// cloud or bad parameters.
[[nodiscard]] WSM_FEATURES_EXPORT KeypointSet lift_with_depth(const KeypointSet& keypoints, const core::Cloud& cloud,
                                                              const DepthLiftParams& params = {});

/// Stereo-sis SIFT (seed 000 §3.2, §3.5; seed 002 §IV-A step 3).
struct StereoMatchParams {
  double min_depth_m = 0.3;          ///< the disparity range searched, from the depth range
  double max_depth_m = 3.0;
  double max_row_error_px = 1.5;     ///< epipolar constraint on a rectified pair
  double max_scale_ratio = 1.5;      ///< the same feature has about the same scale in both images
  double max_orientation_diff_rad = 0.5;
  double ratio = 0.8;                ///< Lowe's ratio test among the candidates on the line
  /// Largest descriptor distance (L2; OpenCV's SIFT descriptors have norm 512) of a match: a
  /// lone candidate on the line passes the ratio test however unlike it is. On simulated
  /// stereo, correct matches have a median distance of about 100 and wrong ones about 330.
  double max_descriptor_distance = 250;
  bool mutual = true;                ///< the right keypoint's best left candidate must be this one
  /// Disparity consistency: with a dense disparity (or depth) given, the sparse disparity must
  /// agree with it within this many pixels; 0 disables.
  double max_dense_disparity_diff_px = 2.0;
  int normal_step_px = 2;
};

/// Matches left keypoints to right keypoints along the epipolar line of a rectified pair (the
/// right camera at +baseline along the left camera's x) and triangulates them in the left camera
/// frame: z = fx·b/d. `dense` (optional, the left view's organized cloud from dense stereo)
/// checks disparity consistency and gives normals; without it normals are NaN. Throws
/// std::invalid_argument for inconsistent sets, baseline <= 0 or bad parameters.
[[nodiscard]] WSM_FEATURES_EXPORT KeypointSet match_stereo(const KeypointSet& left, const KeypointSet& right,
                                                           const core::PinholeCamera& camera, double baseline_m,
                                                           const StereoMatchParams& params = {},
                                                           const core::Cloud* dense = nullptr);

/// RGB-D keypoints: SIFT on `color`, lifted with the registered organized `cloud` (metric
/// scales when lift.focal_px > 0).
[[nodiscard]] WSM_FEATURES_EXPORT KeypointSet rgbd_keypoints(const core::ImageU8& color, const core::Cloud& cloud,
                                                             const SiftParams& sift = {},
                                                             const DepthLiftParams& lift = {});

/// Stereo-sis keypoints: SIFT on both images of a rectified pair (concurrently), matched and
/// triangulated by match_stereo.
[[nodiscard]] WSM_FEATURES_EXPORT KeypointSet stereo_keypoints(const core::ImageU8& left, const core::ImageU8& right,
                                                               const core::PinholeCamera& camera, double baseline_m,
                                                               const SiftParams& sift = {},
                                                               const StereoMatchParams& match = {},
                                                               const core::Cloud* dense = nullptr);

/// Squared Euclidean distance of two descriptors.
[[nodiscard]] WSM_FEATURES_EXPORT std::uint32_t descriptor_distance2(std::span<const std::uint8_t> a,
                                                                     std::span<const std::uint8_t> b);

}  // namespace wsm::features
