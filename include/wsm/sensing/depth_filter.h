// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Depth preprocessing of seed 002 §IV-B ("Obstacle Detection"): time-of-flight depth is noisy,
// so it is smoothed with an edge-preserving filter, and its jump edges carry "pseudo
// measurements" (flying pixels: a pixel whose footprint covers a foreground and a background
// surface reports a depth between the two), which are found and marked before the points feed
// the obstacle model.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// Axial (along +z) depth noise of a sensor, σ(z) = sigma_m + sigma_per_m·z + sigma_per_m2·z²
/// metres: every threshold of the filter scales with it, because time-of-flight and
/// structured-light noise grow with depth.
struct DepthNoiseModel {
  double sigma_m = 0.004;      ///< at z = 0, metres
  double sigma_per_m = 0.002;  ///< growth per metre of depth
  double sigma_per_m2 = 0.0;   ///< growth per square metre of depth

  /// σ at depth `z_m`, metres.
  [[nodiscard]] double sigma_at(double z_m) const {
    return sigma_m + (sigma_per_m + sigma_per_m2 * z_m) * z_m;
  }

  /// A time-of-flight camera: 4 mm + 2 mm per metre (about 1 % of the range at a metre, the
  /// class of the seed's sensor; wsm's simulator draws the same, sim::TofNoise).
  [[nodiscard]] static DepthNoiseModel time_of_flight() { return {0.004, 0.002, 0.0}; }

  /// A Kinect-like structured-light sensor: 1.5 mm + 2.8 mm/m² · z², an upper envelope of the
  /// axial noise fit of Nguyen, Izadi and Lovell (3DIMPVT 2012), 1.2 mm + 1.9 mm/m²·(z − 0.4)²,
  /// plus its disparity quantization (steps of z²/(8·f·b): 3.2 mm at 1 m for f = 525 px,
  /// b = 7.5 cm, σ = step/√12).
  [[nodiscard]] static DepthNoiseModel kinect() { return {0.0015, 0.0, 0.0028}; }
};

/// What becomes of a flying pixel.
enum class FlyingPixelAction {
  remove,  ///< set to NaN (no measurement)
  pseudo,  ///< snapped to the neighbouring surface nearest its depth and marked `pseudo`
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(FlyingPixelAction action);

/// Parameters of filter_depth. The defaults suit wsm's simulated time-of-flight views (VGA,
/// f = 525 px, 0.5 ... 3 m): on them the filter finds 98–99 % of the flying pixels and keeps
/// 99.6–99.8 % of the others (tests/sensing/test_depth_filter.cpp).
struct DepthFilterParams {
  DepthNoiseModel noise = DepthNoiseModel::time_of_flight();
  /// Two neighbours p, q, d pixels apart, are across a jump edge when
  ///   |z_p − z_q| > jump_sigmas · √2 · σ(z) + lateral(d) · tan(max_incidence_rad),
  /// z the nearer depth and lateral(d) = z·‖(du/fx, dv/fy)‖ their spacing on a surface facing
  /// the camera: the first term is the noise of a difference of two measurements, the second
  /// the largest step a surface seen at up to max_incidence_rad from its normal makes between
  /// them, so that slanted planes do not look like jump edges (the classic false positive of
  /// jump-edge filters). > 0.
  double jump_sigmas = 3.0;
  /// In [0, π/2): surfaces steeper than this to the line of sight may lose pixels; 75°.
  double max_incidence_rad = 75 * std::numbers::pi / 180;
  FlyingPixelAction flying = FlyingPixelAction::remove;
  /// Edge-preserving smoothing of the pixels that are not flying: over a (2r + 1)² window,
  /// neighbours weighted as by a bilateral filter (spatial σ `smoothing_sigma_px`, range σ
  /// range_sigmas · σ(z); weight 0 across a jump edge and for flying pixels, so that it never
  /// averages across an edge) are fitted by a plane z = a + b·du + c·dv, and the pixel takes a.
  /// A plain bilateral mean would do as well inside a surface, but it biases slanted surfaces
  /// wherever its window is one-sided: at every jump edge it preserves, at holes and at the
  /// image border (by half the slope per pixel of offset; 2 mm on a 45° plane at 1 m). The
  /// plane fit has the same noise reduction in a full window and no such bias; it falls back
  /// to the weighted mean when the neighbours do not fix a plane (fewer than 3, or in a line).
  bool smooth = true;
  int smoothing_radius_px = 2;      ///< r, 1 ... 7
  double smoothing_sigma_px = 1.5;  ///< > 0
  double range_sigmas = 1.0;        ///< > 0
  int threads = 0;                  ///< 0: one per hardware thread; any count, same result
};

/// What the filter did with a pixel (the values of DepthFilterResult::classes).
enum class DepthClass : std::uint8_t {
  invalid = 0,         ///< no measurement in the input (NaN, ±Inf or ≤ 0)
  kept = 1,            ///< valid and unchanged (no neighbour to smooth with, or smoothing off)
  smoothed = 2,        ///< valid, its depth replaced by the smoothed one
  flying_removed = 3,  ///< a flying pixel, set to NaN
  pseudo = 4,          ///< a flying pixel, snapped to a neighbouring surface (seed 002 §IV-B)
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(DepthClass c);

struct DepthFilterResult {
  core::ImageF32 depth;             ///< filtered depth, metres, NaN = no measurement
  core::ImageU8 classes;            ///< a DepthClass per pixel
  std::size_t input_valid = 0;      ///< finite, positive input depths
  std::size_t flying = 0;           ///< flying pixels found (removed + pseudo)
  std::size_t pseudo = 0;           ///< of those, snapped (FlyingPixelAction::pseudo)
  std::size_t smoothed = 0;         ///< pixels whose depth the smoothing changed
  std::size_t changed = 0;          ///< pixels whose output differs from the input
  double mean_abs_smoothing_m = 0;  ///< mean |change| over the smoothed pixels
};

/// Flying-pixel detection and edge-preserving smoothing of an organized depth image (metres
/// along +z, NaN = missing; NaN, ±Inf and depths ≤ 0 count as missing) taken by `camera`
/// (its fx, fy give the pixels' lateral spacing).
///
/// A pixel is flying when it has a neighbour across a jump edge (see DepthFilterParams) and
/// (a) at least as many of its 8 neighbours are across a jump as on its surface, or
/// (b) its 5 × 5 window holds depths both nearer and farther than it by more than a jump: it
///     lies between two surfaces, the mixed measurement of a time-of-flight pixel; or
/// (c) it touches a pixel found by (a) or (b) and its 5 × 5 window holds a pixel not found by
///     them across a jump from it: the mixed band ends there with the other surface two pixels
///     away, so its footprint reaches across the edge as well, even when its depth happens to
///     lie near one surface.
/// The 5 × 5 windows are two pixels each way because a jump edge mixes the pixels on both of
/// its sides. Then the other pixels are smoothed (DepthFilterParams::smooth).
///
/// Throws std::invalid_argument for an invalid camera, a depth image that is not one channel or
/// not the camera's size, and invalid parameters. Thread-safe; the same result at any thread
/// count.
[[nodiscard]] WSM_SENSING_EXPORT DepthFilterResult
filter_depth(const core::ImageF32& depth, const core::PinholeCamera& camera,
             const DepthFilterParams& params = {});

}  // namespace wsm::sensing
