// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/render/export.h"
#include "wsm/render/view.h"

namespace wsm::render {

/// A mesh uploaded to a Renderer.
using MeshId = std::uint32_t;

/// One placed copy of an uploaded mesh. `label` identifies it in label images (0 is the
/// background, so use labels > 0).
struct Instance {
  MeshId mesh = 0;
  core::Pose T_world_object = core::Pose::Identity();
  std::uint32_t label = 1;
  /// Whether a visibility pass with `line_pass` draws this instance's edges too. Off for
  /// geometry that is already grown by the boundary offset (boxes enlarged by half a pixel's
  /// diagonal cover every pixel they touch), which saves the edges' cost.
  bool outline = true;
};

struct RenderParams {
  core::Rgb8 background{0, 0, 0};
  /// Lambert shading with a light at the camera (|n·view|); off renders the albedo (vertex
  /// colour or texture) unlit.
  bool shading = false;
};

/// What one render produces, each width × height of the view, rows top to bottom.
struct RenderResult {
  core::ImageU8 color;                 ///< RGB
  core::ImageF32 depth;                ///< metres along the camera's +z; NaN where nothing was hit
  core::Image<std::uint32_t> labels;   ///< instance label of the nearest surface; 0 = background
};

/// Per pixel, the nearest instance along the pixel's ray and the depth interval that this same
/// instance occupies on the ray (see Renderer::render_depth_span). Each width × height, rows top
/// to bottom; NaN depths and label 0 where no instance is hit.
struct DepthSpan {
  core::ImageF32 near_depth;          ///< metres along +z: where the ray enters the nearest instance
  core::ImageF32 far_depth;           ///< where the ray leaves that instance for the last time
  core::Image<std::uint32_t> labels;  ///< label of the nearest instance; 0 = background
};

struct VisibilityParams {
  /// Also rasterize every triangle's edges as lines, for the occluders and the queried
  /// targets: seed 000 §4.2's boundary offset, so that thin obstacles lying between pixel
  /// centres still cover pixels.
  bool line_pass = false;
};

/// One group of instances of Renderer::render_depth_groups: its nearest or its farthest depth.
struct DepthGroup {
  std::span<const Instance> instances;
  bool farthest = false;
};

/// Headless OpenGL 4.5 renderer (EGL surfaceless, or the EGL device platform). Owns one
/// context. Not thread-safe: use each Renderer from one thread at a time; several Renderers
/// may live in one process. Every error (no EGL display, no context, GL errors, shader
/// compilation) throws std::runtime_error naming the EGL/GL error; bad arguments throw
/// std::invalid_argument.
class WSM_RENDER_EXPORT Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// "surfaceless" or "device" and the GL renderer string (e.g. "llvmpipe ...").
  [[nodiscard]] std::string description() const;

  /// Uploads a mesh (vertices, triangles, per-vertex colours or a texture). Throws
  /// std::invalid_argument for an empty or inconsistent mesh.
  [[nodiscard]] MeshId add_mesh(const core::Mesh& mesh);
  /// Frees an uploaded mesh; its id is not reused. Unknown ids throw std::invalid_argument.
  void remove_mesh(MeshId id);

  /// Renders colour, metric depth and labels of `instances` seen from `view`.
  [[nodiscard]] RenderResult render(const View& view, std::span<const Instance> instances,
                                    const RenderParams& params = {});

  /// The nearest surface per pixel and the farthest surface of the same instance along that
  /// pixel's ray: the interval [near, far] a solid body occupies on the ray (a masking filter's
  /// "artificial view", seed 002 §V-B). Two depth-only passes: the first keeps the nearest
  /// fragment (depth test LESS) and writes the instance's index into the stencil; the second
  /// clears depth to 0, tests GREATER and lets each instance draw only where the stencil holds
  /// its own index, so an instance lying behind another on the same ray never extends the
  /// front one's interval. Face culling stays off, so the far surface is the last back face
  /// (for a non-convex mesh the interval spans its concavities, e.g. a mug's handle opening
  /// seen edge-on). Surfaces beyond the view's far_m or before its near_m are clipped as in
  /// `render`. Skips colour. At most 255 instances (an 8-bit stencil); more, or an unknown
  /// mesh or non-finite pose, throw std::invalid_argument.
  [[nodiscard]] DepthSpan render_depth_span(const View& view, std::span<const Instance> instances);

  /// Per pixel and for each of 1 to 4 groups, the nearest depth of the group's surfaces (or,
  /// for a group marked `farthest`, the farthest), NaN where the group has none: one pass that
  /// min-blends into the four channels of a float image, with no depth test, and one
  /// read-back. For visibility tests that compare a target's depth interval with its
  /// environment's nearest surface (seed 000 §4.1) at the cost of one render. Unlike
  /// render_depth_span the farthest depth is the whole group's, not that of the instance
  /// nearest on the ray. `params.line_pass` adds the edges of outlined instances. Throws
  /// std::invalid_argument for no group or more than four, an unknown mesh or a non-finite pose.
  [[nodiscard]] std::vector<core::ImageF32> render_depth_groups(const View& view, std::span<const DepthGroup> groups,
                                                                const VisibilityParams& params = {});
  /// The same into `out` (resized to the groups; images of the right size are overwritten in
  /// place), for callers that render many views: no fresh memory per render.
  void render_depth_groups(const View& view, std::span<const DepthGroup> groups, std::vector<core::ImageF32>& out,
                           const VisibilityParams& params = {});

  /// True when `id` names an uploaded mesh (not removed).
  [[nodiscard]] bool has_mesh(MeshId id) const;

  /// Rasterizes the depth of `occluders` seen from `view` once, for the queries that follow
  /// (seed 000 §4.1: render the environment, then count the target's visible pixels).
  void set_occluders(const View& view, std::span<const Instance> occluders,
                     const VisibilityParams& params = {});

  /// Number of pixels of `target` not hidden by the occluders set last (n in seed 000 §4.1).
  /// Each pixel counts once however many of the target's triangles cover it. Throws
  /// std::logic_error when no occluders were set.
  [[nodiscard]] std::uint64_t count_visible(const Instance& target);

  /// Number of pixels `target` covers alone in the same view (m in seed 000 §4.1); m = n
  /// means fully visible.
  [[nodiscard]] std::uint64_t count_unoccluded(const Instance& target);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::render
