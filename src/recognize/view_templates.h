// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Generation and caching of a model's view templates over a range of spherical view
// parameters (seed 003 §IV-B.2 and §V-A). Private to recognize.

#include <memory>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/recognize/cad_matcher.h"
#include "wsm/recognize/edge_templates.h"
#include "wsm/render/renderer.h"
#include "wsm/segment/view_search_space.h"

namespace wsm::recognize {

/// One view of a model: where the camera was (the object origin on its optical axis, at the
/// view's distance) and the edges it saw at full and half resolution, anchored at the origin.
struct ViewTemplate {
  segment::ViewParams view{};
  core::Pose T_camera_object = core::Pose::Identity();
  EdgeTemplate full, half;
};

/// The views of one generated range. The range is the requested one snapped outward to the
/// view grid, so that the ranges of later frames, which move a little, fall inside it.
struct GeneratedRange {
  segment::ViewRange range{};
  double fx = 0, fy = 0;  ///< the camera's focal lengths the templates were made for
  std::shared_ptr<const std::vector<ViewTemplate>> templates;
};

/// The views that one search uses: indices into a generated range's templates.
struct ViewSet {
  std::shared_ptr<const std::vector<ViewTemplate>> templates;
  std::vector<int> indices;
  bool generated = false;  ///< rendered for this search (false: reused from the cache)
};

/// The requested range snapped outward to the grid of `grid`.
[[nodiscard]] segment::ViewRange snapped_range(const segment::ViewRange& range, const ViewGridParams& grid);

/// Renders `mesh` (uploaded as `mesh_id`, in a plain colour) at every grid view of `range` and
/// makes its templates. Views whose edges are too few to match (degenerate) are left out.
[[nodiscard]] std::vector<ViewTemplate> generate_views(const segment::ViewRange& range, const core::Mesh& mesh,
                                                       const core::PinholeCamera& camera, const ViewGridParams& grid,
                                                       render::Renderer& renderer, render::MeshId mesh_id,
                                                       int threads);

/// Per model, the ranges generated so far (at most kMaxRanges, the oldest dropped).
struct ViewCache {
  static constexpr std::size_t kMaxRanges = 32;
  std::vector<std::vector<GeneratedRange>> models;

  /// The views for `range`: from a cached range that contains it (same focal lengths), else
  /// generated over the snapped range and cached.
  [[nodiscard]] ViewSet views_for(int model, const segment::ViewRange& range, const core::PinholeCamera& camera,
                                  const ViewGridParams& grid, render::Renderer& renderer, render::MeshId mesh_id,
                                  const core::Mesh& mesh, int threads);
  [[nodiscard]] std::size_t size() const;
};

}  // namespace wsm::recognize
