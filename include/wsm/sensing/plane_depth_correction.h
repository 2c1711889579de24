// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Online plane-based depth correction of seed 002 §V-A ("Calibration"): time-of-flight depth is
// often shifted and tilted in depth, so planar surfaces the scene model knows (the table, walls,
// the floor) are found in the depth image, and the deviations between where their pixels are
// measured and where the known planes put them define a depth correction in each pixel, applied
// to later frames.

#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/plane.h"
#include "wsm/core/status.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// The depth error model: a pixel (u, v) that sees depth z reports
///   z_measured = z + dz(u, v, z),   dz = Σ_k c_k·m_k(x̂, ŷ) + s·z,
/// with x̂ = 2u/(width − 1) − 1 and ŷ = 2v/(height − 1) − 1 in [−1, 1] (0 for a single column or
/// row) and the monomials m_k up to `degree` in the order 1; x̂, ŷ; x̂², x̂ŷ, ŷ² (1, 3 or 6
/// coefficients): an offset, a tilt and a bowl of the depth over the image plus an error that
/// grows with depth (a scale error, e.g. of the modulation frequency). The identity model (all
/// zero) corrects nothing.
struct WSM_SENSING_EXPORT DepthCorrectionModel {
  int width = 0, height = 0;         ///< the image size the pixel coordinates are normalized over
  int degree = 0;                    ///< 0 ... 2
  std::vector<double> coefficients;  ///< c_k, metres
  double scale = 0;                  ///< s (0 when the fit dropped it)

  /// dz at pixel (u, v) for true depth `z_m`, metres.
  [[nodiscard]] double offset_at(double u, double v, double z_m) const;
  /// The true depth of a measured depth: the inverse of the model,
  /// z = (z_measured − Σ c_k·m_k) / (1 + s).
  [[nodiscard]] double correct(double u, double v, double z_measured_m) const;
};

/// How fit_depth_correction selects and weights the known planes' pixels.
struct DepthCorrectionParams {
  int degree = 1;         ///< of the pixel polynomial, 0 ... 2
  bool fit_scale = true;  ///< fit s (dropped when the data cannot tell it from the offset)
  /// A pixel is a candidate of a known plane when its measured depth lies within
  /// select_tolerance_m + select_tolerance_per_m · z of the depth the plane predicts there (the
  /// ray's intersection with the plane): the band must hold the uncorrected error, and objects
  /// on the plane that fall inside it are rejected by the robust fit.
  double select_tolerance_m = 0.05;
  double select_tolerance_per_m = 0.03;
  /// Rays that meet a plane at more than this angle from its normal are not used (the predicted
  /// depth is ill-conditioned there, and a plane parallel to the rays gives none). [0, π/2).
  double max_incidence_rad = 80 * std::numbers::pi / 180;
  /// Bounded planes (core::Plane::has_bounds) take only pixels whose ray meets them inside
  /// their hull.
  bool use_bounds = true;
  /// The scale term is dropped when the depths of the selected pixels vary by less than this
  /// (the RMS of their depth left after fitting it by the pixel polynomial): a plane seen at
  /// one depth cannot tell a scale error from an offset. Metres, > 0.
  double min_depth_spread_m = 0.05;
  /// Pixels that fit the final model within this many robust σ (1.4826 · median absolute
  /// residual) are the planes' inliers. > 0.
  double inlier_sigmas = 3.0;
  int max_iterations = 30;       ///< of iteratively reweighted least squares, ≥ 1
  std::size_t min_pixels = 100;  ///< fewer selected pixels: status too_few_points
};

/// One camera frame to fit from: its depth and the known planes in its camera's coordinates.
struct PlaneDepthFrame {
  core::ImageF32 depth;             ///< metres along +z, NaN = missing
  std::vector<core::Plane> planes;  ///< camera frame (n·x + d = 0)
};

/// The pixels one known plane of one frame gave.
struct PlaneSupport {
  std::size_t frame = 0, plane = 0;  ///< indices into the frames and their planes
  std::size_t candidates = 0;        ///< pixels within the selection band
  std::size_t inliers = 0;           ///< of those, fitting the final model
  double rms_before_m = 0;           ///< RMS of measured − plane depth over the inliers
  double rms_after_m = 0;            ///< the same after the correction
};

struct DepthCorrectionFit {
  DepthCorrectionModel model;  ///< the identity unless the status is ok or not_converged
  /// ok; too_few_points (fewer than min_pixels selected, or too few to fit the model);
  /// not_found (the selected pixels scatter over the selection band instead of fitting the
  /// planes within noise: robust σ above a quarter of the band, e.g. planes in the wrong frame);
  /// not_converged (the IRLS stopped at max_iterations; the model is its last iterate).
  core::Status status;
  bool scale_fitted = false;       ///< false: s was not asked for or was dropped (see `notes`)
  int degree = 0;                  ///< degree used (lower than asked when the pixels cannot fix it)
  std::vector<std::string> notes;  ///< why terms were dropped, planes that gave no pixels
  std::vector<PlaneSupport> planes;
  std::size_t candidates = 0, inliers = 0;
  double depth_spread_m = 0;  ///< see DepthCorrectionParams::min_depth_spread_m
  double rms_before_m = 0;    ///< over all inliers
  double rms_after_m = 0;
  double median_abs_correction_m = 0;  ///< |dz| over the valid pixels of the fit frames
  double max_abs_correction_m = 0;
  int iterations = 0;
};

/// Fits the depth error model to the pixels of known planes in one or several frames taken by
/// `camera` (seed 002 §V-A). Each valid pixel goes to the plane whose predicted depth is
/// nearest its measurement, if within the selection band; the model is fitted to measured −
/// predicted depth by IRLS (Huber weights, then Tukey's biweight, with a scale from the median
/// absolute residual), so that objects standing on a plane and flying pixels do not pull it.
/// Terms the pixels cannot determine are left out and said so in `notes`: the scale when the
/// depths do not spread (one plane at one depth), polynomial terms when the pixels do not
/// spread over the image. Throws std::invalid_argument for an invalid camera, no frames, a
/// depth image that is not one channel or not the camera's size, a plane with a non-unit or
/// non-finite normal or offset, and invalid parameters. Thread-safe.
[[nodiscard]] WSM_SENSING_EXPORT DepthCorrectionFit
fit_depth_correction(std::span<const PlaneDepthFrame> frames, const core::PinholeCamera& camera,
                     const DepthCorrectionParams& params = {});

/// A depth image with the correction applied, and its size.
struct CorrectedDepth {
  core::ImageF32 depth;                ///< NaN where the input is missing or the result not > 0
  double median_abs_correction_m = 0;  ///< |z_measured − z_corrected| over the valid pixels
  double max_abs_correction_m = 0;
};

/// Corrects every valid pixel of `depth` (NaN, ±Inf and ≤ 0 are missing) with
/// DepthCorrectionModel::correct. Throws std::invalid_argument when the depth image is not one
/// channel or not the model's size, or the model is malformed (degree outside 0 ... 2, a
/// coefficient count that does not match it, non-finite values, 1 + s ≤ 0).
[[nodiscard]] WSM_SENSING_EXPORT CorrectedDepth
apply_depth_correction(const core::ImageF32& depth, const DepthCorrectionModel& model);

}  // namespace wsm::sensing
