// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private to the sim module's calibration targets: the printed plate, rendering through a
// distorted lens (render_board_view and the data sets' depth cameras).

#include <span>

#include "wsm/core/image.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/calibration_target.h"

namespace wsm::sim::detail {

/// Print colours: matte paper is neither black nor white (toner ≈ 8 %, paper ≈ 92 % reflectance).
inline constexpr std::uint8_t kBlack = 20, kWhite = 235;

/// A plate whose printed face z = 0 spans [x0, x1] × [y0, y1] of its frame (seen from −z, texture
/// row 0 at y0, column 0 at x0) and whose body fills 0 ≤ z ≤ thickness_m, printed with `print`
/// (RGB; its texels map onto the face exactly, so that edges on texel boundaries stay there), and
/// plain white sides and back.
[[nodiscard]] core::Mesh make_plate(const core::ImageU8& print, double x0, double y0, double x1,
                                    double y1, double thickness_m);

/// The inverse plumb_bob model with the fold radius found once, for the many pixels of a render.
class Undistorter {
 public:
  explicit Undistorter(const LensDistortion& d);
  /// As sim::undistort.
  [[nodiscard]] std::optional<Eigen::Vector2d> operator()(const Eigen::Vector2d& xy_d) const;

 private:
  LensDistortion d_;
  bool identity_ = true;
  double max_r2_ = 0;  // r² of the first fold of the radial model (infinity when none)
};

/// Throws std::invalid_argument naming `where` unless every coefficient is finite.
void validate_distortion(const LensDistortion& d, const char* where);

/// A board's print, all white: (squares_x + 2·margin) × (squares_y + 2·margin) squares of
/// `px_per_square` texels, RGB. Throws std::invalid_argument naming `where` when it would
/// exceed 8000 texels a side.
[[nodiscard]] core::ImageU8 blank_print(int squares_x, int squares_y, int margin, int px_per_square,
                                        const char* where);

struct DistortedRender {
  core::ImageF32 grey;  ///< 0 ... 255, each pixel the mean of supersample² samples over its area
  core::ImageF32
      depth;  ///< metres along +z at each pixel centre (the nearest render pixel); NaN = none
};

/// The instances seen from T_world_camera through `camera` (see render_board_view): a pinhole
/// render at `supersample`× over the ideal rays the distorted image needs, resampled. `depth`
/// only when `with_depth`. Throws std::invalid_argument for a bad camera or supersample, or a
/// distortion that does not invert over the image.
[[nodiscard]] DistortedRender render_distorted(render::Renderer& renderer,
                                               std::span<const render::Instance> instances,
                                               const DistortedCamera& camera,
                                               const core::Pose& T_world_camera, int supersample,
                                               core::Rgb8 background, bool with_depth,
                                               const char* where);

/// Grey levels + Gaussian noise of `sigma`, rounded and clamped, into `channels` (1 or 3) equal
/// channels.
[[nodiscard]] core::ImageU8 to_u8(const core::ImageF32& grey, double sigma, int channels,
                                  Random& rng);

}  // namespace wsm::sim::detail
