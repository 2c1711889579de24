// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The self filter ("masking", seed 002 §V-B): the recognized known objects and the robot's
// links are rendered into the depth camera's view (an "artificial measurement"), which masks the
// real one, so that only what they cannot explain is left for the unknown-obstacle octree; and
// the same rendering checks whether the space a recognized object occupies is really taken.
// The idea is that of MoveIt's mesh_filter (self-filtering depth images with padding and a
// shadow label); the thresholds and the free-space check here are wsm's own.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/export.h"

namespace wsm::scene {

/// What explains one depth pixel.
enum class PixelLabel : std::uint8_t {
  invalid = 0,  ///< no measurement (NaN, ±Inf or <= 0)
  kept,         ///< not explained: an unknown obstacle's point (or something occluding a body)
  object,       ///< explained by a known object's model
  robot,        ///< explained by a robot link
  plane,        ///< an inlier of an extracted plane ("planes replace their points")
  shadow,       ///< seen through a body: beyond its farthest surface, where its model says solid
};
inline constexpr int kPixelLabelCount = 6;

/// "invalid", "kept", "object", "robot", "plane", "shadow"; "unknown" for other values.
[[nodiscard]] WSM_SCENE_EXPORT const char* to_string(PixelLabel label);

/// One solid body to mask: a recognized object or a robot link, as a mesh the caller uploaded to
/// the filter's renderer (Renderer::add_mesh) and its pose. Meshes should be closed: the body
/// occupies, along each ray, the interval from where the ray enters its mesh to where it leaves
/// it for the last time.
struct MaskBody {
  enum class Kind : std::uint8_t { object, robot };
  Kind kind = Kind::object;
  std::uint32_t id = 0;  ///< the caller's object index or link index, reported back in BodyCheck
  core::Pose T_world_body = core::Pose::Identity();
  render::MeshId mesh = 0;
};

struct SelfFilterParams {
  /// A measurement z agrees with a body at a pixel when near − tol <= z <= far + tol, where
  /// near / far are the body's nearest and farthest surfaces on the pixel's ray and
  /// tol = tolerance_m + tolerance_per_m2 · near². The quadratic part follows structured-light
  /// and stereo noise, which grows with the square of the range: with the defaults tol is 15 mm
  /// at 1 m, 21 mm at 1.5 m and 30 mm at 2 m: up to 2 m at least 4σ plus half a quantization
  /// step of wsm's Kinect model (σ = 1.9 / 3.5 / 6.1 mm, steps 3.2 / 7.1 / 12.7 mm), with room
  /// nearer for a recognized pose's few millimetres of error. Both must be finite and >= 0.
  double tolerance_m = 0.01;
  double tolerance_per_m2 = 0.005;
  /// Silhouette dilation (MoveIt's padding), pixels, Chebyshev distance (a square window): a
  /// pixel outside every silhouette but within padding_px of one is explained when its
  /// measurement lies within [min near − tol, max far + tol] of the silhouette pixels in its
  /// window, so mixed pixels at depth edges and a pose's sub-pixel misplacement do not become
  /// obstacles. 1 by default: wider padding also takes the support surface next to an object's
  /// base. In [0, 32].
  int padding_px = 1;
  /// Free-space check (seed 002 §V-B: the obstacle detection "checks whether or not the space
  /// occupied by recognized objects is really taken"). Evidence against a body is a pixel
  /// measured more than half-way into it, beyond near + max(tol, (far − near) / 2): the sensor
  /// saw free space where the model is solid. (The see-through pixels beyond far + tol alone
  /// are too weak: a body resting on the table shares its bottom face with it, so seen from
  /// above, the rays through a detection where nothing stands end on the table right at its
  /// far surface; only 27-40 % of such a detection's pixels are see-through at 77° elevation,
  /// 62-91 % at 34°.) A body is inconsistent when at least `inconsistent_min_px` of its pixels
  /// are such evidence and they are at least `inconsistent_share` of its pixels where the
  /// sensor could have seen it (explained + see-through; occluded pixels say nothing).
  /// Measured on simulated RGB-D views at 1 m and 34-77° elevation: correct detections with
  /// 5 mm and 2° of pose error reach a share of at most 0.12 (silhouette borders, grazing
  /// faces), detections moved 15 cm onto free table space at least 0.94. 0.35 is about their
  /// geometric mean; 50 pixels (a 7 × 7 patch, 1.3 cm square at 1 m) keep a barely visible body
  /// from being judged on noise. Share in (0, 1].
  double inconsistent_share = 0.35;
  std::size_t inconsistent_min_px = 50;
};

/// The free-space check of one body, over the pixels where it is the nearest rendered body.
struct BodyCheck {
  MaskBody::Kind kind = MaskBody::Kind::object;
  std::uint32_t id = 0;            ///< MaskBody::id
  std::size_t rendered_px = 0;     ///< pixels where this body is the nearest body
  std::size_t measured_px = 0;     ///< of those, with a valid measurement
  std::size_t explained_px = 0;    ///< measured within [near − tol, far + tol]
  std::size_t occluded_px = 0;     ///< measured before near − tol (something in front of it)
  std::size_t see_through_px = 0;  ///< measured beyond far + tol (labelled shadow, or plane)
  /// Measured beyond near + max(tol, (far − near) / 2), more than half-way into the body; the
  /// see-through pixels are among them.
  std::size_t free_inside_px = 0;
  std::size_t padded_px = 0;  ///< pixels outside the silhouettes explained by this body's padding
  double free_inside_share = 0;  ///< free_inside / (explained + see_through); 0 when both are 0
  bool consistent = true;        ///< false: the sensor sees free space where the model is solid
};

/// Pixels per label.
struct LabelCounts {
  std::size_t invalid = 0, kept = 0, object = 0, robot = 0, plane = 0, shadow = 0;
};

/// Wall times of one filter call, milliseconds.
struct SelfFilterTiming {
  double render_ms = 0;  ///< the bodies' depth span (two depth passes and read-back)
  double label_ms = 0;   ///< labels, padding, free depth and the checks
  double total_ms = 0;   ///< the whole call, with checks and allocation
};

struct SelfFilterResult {
  core::Image<std::uint8_t> labels;  ///< PixelLabel per pixel, the depth's size
  /// Per pixel, the depth (metres along +z) up to which the pixel's ray is known free of
  /// unknown obstacles: the measured depth for kept, plane and shadow pixels (a shadow pixel's
  /// ray passed through the body); the body's farthest surface on that ray for object / robot
  /// pixels inside a silhouette (the body's own volume is explained by its model, so it is not
  /// unknown space); the measured depth for padded pixels (their ray misses the model); NaN for
  /// invalid pixels.
  core::ImageF32 free_depth;
  std::vector<std::uint8_t> keep;  ///< 1 where labels == kept, row-major width · height
  std::vector<BodyCheck> bodies;   ///< one per input body, in input order
  LabelCounts counts;
  SelfFilterTiming timing;
};

/// Masks known bodies out of depth images. Holds a reference to a renderer the caller created
/// (and uploaded the bodies' meshes to) and must keep alive; owns nothing else but scratch
/// memory reused across calls. Not thread-safe, as the renderer.
///
/// Per pixel with a valid measurement z, with the nearest body on the pixel's ray (if any)
/// spanning [near, far] there:
///   z < near − tol          -> kept (something between the camera and the body occludes it)
///   z <= far + tol          -> object / robot, by the body's kind
///   z >  far + tol          -> shadow (see-through; dropped like MoveIt's shadow pixels)
/// pixels on no body's ray -> object / robot when padding explains them, else kept. A plane
/// inlier becomes `plane` unless a body's silhouette explains it (the body is the more specific
/// model); the free-space check counts depths, not labels. The tolerance grows with the
/// body's rendered depth, not the measured one, so that a stray measurement does not widen its
/// own test. Only the nearest body on a ray is tested there (render::Renderer::
/// render_depth_span): a body hidden behind another on the same ray is judged on its visible
/// pixels only, and a measurement behind the front body that a body further back would explain
/// is shadow — dropped all the same.
class WSM_SCENE_EXPORT SelfFilter {
 public:
  /// Throws std::invalid_argument for parameters outside their documented ranges.
  explicit SelfFilter(render::Renderer& renderer, const SelfFilterParams& params = {});

  /// Labels `depth` (metres along +z; NaN, ±Inf or <= 0 = no measurement) seen by `camera` at
  /// `T_world_camera`. `plane_inliers`, when given, holds width · height bytes, 1 for pixels
  /// that are inliers of an extracted plane. No bodies: every valid pixel is kept (or plane) and
  /// free_depth is the depth. Throws std::invalid_argument naming the argument for a camera that
  /// does not validate, a depth that is not 1-channel of the camera's size (so also an empty
  /// one), a pose that is not rigid (within 1e-4) or not finite, a body mesh that is not
  /// uploaded, a body kind out of range, more than 255 bodies, or plane_inliers of another size;
  /// std::runtime_error from the renderer for GL failures.
  [[nodiscard]] SelfFilterResult filter(const core::ImageF32& depth,
                                        const core::PinholeCamera& camera,
                                        const core::Pose& T_world_camera,
                                        std::span<const MaskBody> bodies,
                                        const std::vector<std::uint8_t>* plane_inliers = nullptr);

  [[nodiscard]] const SelfFilterParams& params() const { return params_; }

 private:
  render::Renderer* renderer_;
  SelfFilterParams params_;
  // Padding scratch, reused across calls (no allocation per view).
  std::vector<float> scratch_near_, scratch_far_;
  std::vector<std::uint32_t> scratch_body_;
};

}  // namespace wsm::scene
