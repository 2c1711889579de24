// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/export.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"

namespace wsm::sim {

enum class SensorKind { rgbd, stereo, tof };

/// Kinect-like structured-light depth (documented model):
/// - axial noise σ(z) = sigma_base_m + sigma_quad_per_m2 · (z − 0.4 m)², the fit of Nguyen,
///   Izadi and Lovell (3DIMPVT 2012) for incidence below 60°;
/// - quantization in disparity: d = f·b / z rounded to `disparity_step_px`, z = f·b / d, which
///   gives depth steps of z² · step / (f·b) (3.2 mm at 1 m for f = 525 px, b = 7.5 cm, 1/8 px);
/// - missing depth where the surface is seen at more than `max_incidence_rad` from its normal;
/// - missing depth in the projector's shadow: right of every depth edge that jumps away by more
///   than `edge_jump_m`, a band f·b·(1/z_near − 1/z_far) pixels wide (the projector sits b to
///   the camera's +x);
/// - colour: Gaussian noise of `color_sigma` grey levels per channel.
struct RgbdNoise {
  double sigma_base_m = 0.0012;
  double sigma_quad_per_m2 = 0.0019;
  double baseline_m = 0.075;
  double disparity_step_px = 0.125;
  double max_incidence_rad = 1.309;  // 75 degrees
  double edge_jump_m = 0.03;
  double color_sigma = 2.0;
};

/// Time-of-flight: Gaussian noise σ = sigma_m + sigma_per_m · z, and "flying pixels" on jump
/// edges (seed 002 §IV-B): a pixel whose 3 × 3 neighbourhood spans more than `edge_jump_m`
/// gets a depth mixed between its nearest and farthest neighbour, as a ToF pixel integrating
/// light from both surfaces reports.
struct TofNoise {
  double sigma_m = 0.004;
  double sigma_per_m = 0.002;
  double edge_jump_m = 0.05;
  double color_sigma = 2.0;
};

struct SensorParams {
  SensorKind kind = SensorKind::rgbd;
  bool noise = true;          ///< false: exact rendered depth and colour
  RgbdNoise rgbd{};
  TofNoise tof{};
  double stereo_baseline_m = 0.12;  ///< right camera at +baseline along the left camera's x
};

/// One simulated view. Stereo views have `right` and no depth; the others have depth.
struct SensorFrame {
  core::PinholeCamera camera;
  core::Pose T_world_camera = core::Pose::Identity();
  core::ImageU8 color;                ///< RGB (the left image for stereo)
  core::ImageU8 right;                ///< stereo only
  double baseline_m = 0;              ///< stereo only
  core::ImageF32 depth;               ///< metres, NaN = missing (rgbd, tof)
  core::ImageF32 true_depth;          ///< noise-free rendered depth (ground truth)
  core::Image<std::uint32_t> labels;  ///< ground-truth instance labels (see scene.h)
};

/// A scene uploaded into a renderer once, for rendering many views.
class WSM_SIM_EXPORT SceneRenderer {
 public:
  SceneRenderer(render::Renderer& renderer, const Scene& scene);
  [[nodiscard]] render::RenderResult render(const render::View& view, bool shading = true);
  [[nodiscard]] const std::vector<render::Instance>& instances() const { return instances_; }
  [[nodiscard]] render::Renderer& renderer() { return renderer_; }

 private:
  render::Renderer& renderer_;
  std::vector<render::Instance> instances_;
};

/// Renders one view of the scene and applies the sensor model.
[[nodiscard]] WSM_SIM_EXPORT SensorFrame simulate_view(SceneRenderer& scene, const core::PinholeCamera& camera,
                                                       const core::Pose& T_world_camera,
                                                       const SensorParams& params, Random& rng);

/// The structured-light model above applied to exact depth. Throws std::invalid_argument for
/// a size mismatch or non-positive parameters.
[[nodiscard]] WSM_SIM_EXPORT core::ImageF32 apply_rgbd_noise(const core::ImageF32& depth,
                                                             const core::PinholeCamera& camera,
                                                             const RgbdNoise& noise, Random& rng);

/// The time-of-flight model above applied to exact depth.
[[nodiscard]] WSM_SIM_EXPORT core::ImageF32 apply_tof_noise(const core::ImageF32& depth, const TofNoise& noise,
                                                            Random& rng);

/// Noisy time-of-flight depth with the ground truth of its flying pixels.
struct TofNoiseOutput {
  core::ImageF32 depth;  ///< as apply_tof_noise returns it (the same draws for the same rng)
  core::ImageU8 flying;  ///< 1 where `depth` holds a flying pixel's depth, else 0 (size of depth)
  std::size_t flying_count = 0;  ///< pixels set in `flying`
};

/// apply_tof_noise, also marking the flying pixels it made (the truth for jump-edge filters).
[[nodiscard]] WSM_SIM_EXPORT TofNoiseOutput apply_tof_noise_with_flying(const core::ImageF32& depth,
                                                                        const TofNoise& noise, Random& rng);

/// Camera poses for `count` views of `target` from `distance_m`, looking at it with world +z
/// up, `elevation_rad` above the horizontal, azimuths spread evenly over `spread_rad` centred
/// on the direction from the target toward `toward` (seed 000 §3.4: views around the target's
/// locality sphere). Throws std::invalid_argument for count < 1 or distance <= 0.
[[nodiscard]] WSM_SIM_EXPORT std::vector<core::Pose> views_around(const Eigen::Vector3d& target, int count,
                                                                  double distance_m, double elevation_rad,
                                                                  double spread_rad, const Eigen::Vector3d& toward);

/// A camera at `eye` looking at `target` with world +z up (now in core; kept here for callers).
using core::look_at;

/// The views `wsm sim` renders: `count` cameras (640 × 480, f = 525 px) `distance_m` from a
/// point 5 cm above the scene's target (the table's centre when it has no object), 50° up,
/// spread over 120° of azimuth on the room side of the table (toward −y, away from the wall),
/// with the sensor's noise drawn from `seed`. The same seed gives the same views.
[[nodiscard]] WSM_SIM_EXPORT std::vector<SensorFrame> target_views(SceneRenderer& scene, const Scene& description,
                                                                   int count, const SensorParams& params,
                                                                   double distance_m, std::uint64_t seed);

}  // namespace wsm::sim
