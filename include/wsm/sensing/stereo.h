// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Dense stereo: a rectified pair -> disparity (semi-global block matching) -> depth -> an
// organized, coloured cloud in the left camera's frame.

#include <string_view>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// Which semi-global matching variant aggregates the costs (OpenCV's StereoSGBM modes).
enum class StereoMode {
  sgbm,       ///< 5 path directions, one pass, one thread
  sgbm_3way,  ///< 3 directions per pass, in parallel stripes: the fastest
  hh,         ///< the full 8 directions of Hirschmüller (2008), two passes, most memory
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(StereoMode mode);

/// Parameters of semi-global block matching (Hirschmüller, "Stereo Processing by Semiglobal
/// Matching and Mutual Information", PAMI 2008, as OpenCV's StereoSGBM implements it: block
/// costs of Birchfield-Tomasi pixel dissimilarities, smoothness penalties P1 / P2 along the
/// paths, a winner-take-all with sub-pixel parabola fit).
///
/// The defaults were chosen on the two references of the tests (tests/sensing): the Middlebury
/// 2003 "cones" pair at quarter size (disparities 0 ... 55 px) and `wsm sim` stereo views (VGA,
/// f = 525 px, b = 12 cm). Set the disparity range from the scene's depths with
/// `for_depth_range`; the default range 0 ... 63 px suits the cones pair.
struct StereoParams {
  /// Smallest disparity searched, pixels (may be negative for converging cameras).
  int min_disparity_px = 0;
  /// Number of disparities searched: [min_disparity_px, min_disparity_px + num_disparities);
  /// a positive multiple of 16. Every disparity searched lies within ±2047 px (the matcher's
  /// 16-bit fixed-point output).
  int num_disparities = 64;
  /// Side of the matched block, pixels: odd, 1 ... 11 (OpenCV recommends 3 ... 11).
  int block_size_px = 5;
  /// Penalty for a disparity change of 1 px between neighbours; 0: 8 · channels · block²
  /// (the value OpenCV's documentation recommends).
  int p1 = 0;
  /// Penalty for larger disparity changes, > p1; 0: 32 · channels · block² (as recommended).
  int p2 = 0;
  /// The best cost must beat the second best (more than 1 px away) by this percentage, else the
  /// pixel is invalid. 5 ... 15 is usual.
  int uniqueness_ratio_percent = 10;
  /// Connected regions of similar disparity smaller than this many pixels are speckles and
  /// removed; 0 disables the filter.
  int speckle_window_px = 100;
  /// Largest disparity step inside one speckle region, pixels (integer, ≥ 1).
  int speckle_range_px = 2;
  /// Left-right consistency: the disparity of a left pixel and the disparity the right image's
  /// winner-take-all gives its match may differ by at most this many (integer) pixels, else the
  /// pixel is invalid (an occlusion or a mismatch). ≥ 1: OpenCV's matcher always checks.
  int disp12_max_diff_px = 1;
  /// Clip of the x-derivative prefilter, 1 ... 63 (OpenCV raises values below 15 to 15).
  int pre_filter_cap = 63;
  StereoMode mode = StereoMode::sgbm_3way;
  /// Also match the columns at the left border: SGBM leaves the leftmost min_disparity_px +
  /// num_disparities columns invalid, because a disparity up to the maximum cannot be tested
  /// there. With this set, both images are padded on the left so that those columns get the
  /// disparities that fit (the pixel's match lies inside the right image).
  bool match_left_border = true;
  /// Invalidate pixels whose best disparity is the smallest or the largest one searched: their
  /// cost minimum lies at the end of the range, most often because the true disparity is
  /// beyond it (on the cones pair, every such pixel is wrong).
  bool reject_range_ends = true;

  /// The defaults with the disparity range covering depths [z_min_m, z_max_m] of a rectified
  /// pair with focal length `fx_px` and baseline `baseline_m`: d = fx · b / z, so the range is
  /// [floor(fx·b/z_max), ceil(fx·b/z_min)] rounded up to a multiple of 16 disparities.
  /// z_max_m may be infinite (minimum disparity 0). Throws std::invalid_argument unless fx_px
  /// and baseline_m are finite and > 0 and 0 < z_min_m < z_max_m, and when z_min_m needs
  /// disparities beyond 2047 px.
  [[nodiscard]] static StereoParams for_depth_range(double fx_px, double baseline_m,
                                                    double z_min_m, double z_max_m);
};

/// Dense disparity of the left image of a rectified pair: pixel (u, v) of the left image
/// matches (u − d, v) of the right one. Inputs are grey (1 channel) or RGB (3 channels), both the
/// same size and channel count. Sub-pixel values (1/16 px steps), NaN where no disparity
/// passed the checks. Throws std::invalid_argument for empty or mismatched images or invalid
/// parameters. Thread-safe (no shared state); `sgbm_3way` runs its stripes on OpenCV's thread
/// pool, with the same result at any thread count.
[[nodiscard]] WSM_SENSING_EXPORT core::ImageF32 compute_disparity(const core::ImageU8& left,
                                                                  const core::ImageU8& right,
                                                                  const StereoParams& params = {});

/// Metric depth along +z from disparity: z = fx · b / d; NaN where d is NaN or ≤ 0. Throws
/// std::invalid_argument when the image is not 1-channel or fx_px / baseline_m are not finite
/// and > 0.
[[nodiscard]] WSM_SENSING_EXPORT core::ImageF32 disparity_to_depth(const core::ImageF32& disparity,
                                                                   double fx_px, double baseline_m);

/// The organized cloud (camera.width × camera.height) in the left camera's frame of a disparity
/// image of the left camera, coloured from the left image (grey repeated in R, G, B):
/// disparity_to_depth with camera.fx, then core::cloud_from_rgbd (depths outside
/// [camera.near_m, camera.far_m] are invalid, NaN). Throws std::invalid_argument for an invalid
/// camera or baseline, and when the images' sizes differ from the camera's.
[[nodiscard]] WSM_SENSING_EXPORT core::Cloud disparity_to_cloud(const core::ImageF32& disparity,
                                                                const core::ImageU8& left,
                                                                const core::PinholeCamera& camera,
                                                                double baseline_m);

/// The organized cloud of a rectified pair: compute_disparity, then disparity_to_cloud.
/// `camera` is the left camera, the size of the images; the right camera sits `baseline_m`
/// along its +x. Throws std::invalid_argument as those functions do.
[[nodiscard]] WSM_SENSING_EXPORT core::Cloud stereo_to_cloud(const core::ImageU8& left,
                                                             const core::ImageU8& right,
                                                             const core::PinholeCamera& camera,
                                                             double baseline_m,
                                                             const StereoParams& params = {});

}  // namespace wsm::sensing
