// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A model's view templates over a range of spherical view parameters (seed 003 §IV-B.2), and
// the cache that makes their generation a one-off (seed 003 §V-A). Private to recognize.
//
// Only longitude and latitude change what the camera sees of the model. Roll turns the image
// about the principal point, and distance scales it about the same point (the anchor: the
// object origin sits on the optical axis), so one render per (longitude, latitude) cell and
// distance octave gives the templates of every roll and distance by turning and scaling its
// features. The seed skips generation when an earlier generated search space contains the new
// one; here each grid cell is rendered once and reused by every later search that needs it, a
// finer form of the same containment rule.

#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/recognize/cad_matcher.h"
#include "wsm/recognize/edge_templates.h"
#include "wsm/render/renderer.h"
#include "wsm/segment/view_search_space.h"

namespace wsm::recognize {

/// One view of a model for matching: where the camera is (the object origin on its optical
/// axis) and the edges it sees at full and half resolution, anchored at the origin.
struct ViewTemplate {
  segment::ViewParams view{};
  core::Pose T_camera_object = core::Pose::Identity();
  EdgeTemplate full, half;
};

/// The model's rotational symmetry about its +z axis, in longitude cells of `grid`: the
/// smallest k (dividing the circle's cells) such that turning the model by k cells maps its
/// surface samples onto its surface (99 % of them as close to it as samples of the surface are
/// to each other); the number of cells when there is none. A can: 1; a box: half the circle; a
/// mug: the whole circle.
[[nodiscard]] int longitude_period(const core::Mesh& mesh, const ViewGridParams& grid);

/// `mesh` (uploaded as `mesh_id`) alone, rendered shaded on black at T_camera_object by `camera`
/// over the projection of its bounding box grown by a few pixels (clipped to the image when
/// `clip`), with `anchor`: the pixel of the object origin in the render. `ok` is false when the
/// model is behind the camera, outside the image or larger than 1200 pixels across.
struct ModelRender {
  render::RenderResult image;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
  bool ok = false;
};
[[nodiscard]] ModelRender render_model(render::Renderer& renderer, render::MeshId mesh_id, const core::Mesh& mesh,
                                       const core::PinholeCamera& camera, const core::Pose& T_camera_object,
                                       bool clip);

/// Distances between neighbouring octaves of base renders (templates are scaled at most by
/// its square root, ±18 %, from the render they come from).
inline constexpr double kOctaveRatio = 1.4;

struct ViewCacheStats {
  int rendered = 0;  ///< base views rendered by this call
  int reused = 0;    ///< base views taken from the cache
};

/// Per model, the base renders made so far: (latitude index, longitude index, octave) → the
/// templates of the view at roll 0 and the octave's distance (empty when degenerate).
class ViewCache {
 public:
  explicit ViewCache(std::size_t models = 0) : models_(models) {}
  /// The templates of every grid view of `range` (roll and distance included), rendering the
  /// base views that are not cached yet; longitudes modulo `lon_period` cells.
  [[nodiscard]] std::vector<ViewTemplate> views_for(int model, const segment::ViewRange& range,
                                                    const core::PinholeCamera& camera, const ViewGridParams& grid,
                                                    render::Renderer& renderer, render::MeshId mesh_id,
                                                    const core::Mesh& mesh, int lon_period, int threads,
                                                    ViewCacheStats& stats);
  [[nodiscard]] std::size_t size() const;
  void clear();

 private:
  struct Base {
    EdgeTemplate full, half;
  };
  using Key = std::tuple<int, int, int>;
  struct ModelViews {
    double fx = 0, fy = 0;  ///< the focal lengths the views were rendered for
    std::map<Key, Base> views;
  };
  std::vector<ModelViews> models_;
};

}  // namespace wsm::recognize
