// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// CAD-model matching for textureless objects (seed 003 §IV-B.2): views of the model are rendered
// over a search space of spherical view parameters (longitude, latitude, roll, distance; seed 003
// §IV-B.1), their edges become gradient-orientation templates (edge_templates.h), and the
// templates are matched coarse to fine over an image pyramid inside the regions of interest that
// the 3D clusters project to. A match gives a pose (the template's view, turned onto the ray
// through the matched pixel), which depth refines (distance, then ICP) and verifies (edge
// coverage, depth consistency) to reject the degenerate views of seed 003 Figs. 10-11. Views
// generated for one search space are reused for any later one that it contains (seed 003 §V-A).

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/mesh.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/recognize/edge_templates.h"
#include "wsm/recognize/export.h"
#include "wsm/segment/table_scene.h"
#include "wsm/segment/view_search_space.h"

namespace wsm::recognize {

/// The grid of views generated over a search space.
struct ViewGridParams {
  double lon_step_rad = 0.1745;   ///< 10°: neighbouring silhouettes differ by about the spread
  double lat_step_rad = 0.1745;
  double roll_step_rad = 0.1745;
  /// Distances r_k = scale_step^k m; a view is rendered once at the middle distance of the range
  /// and its template scaled to the others (perspective changes little across one range).
  double scale_step = 1.1;
  TemplateParams templates{};
};

struct CadMatchParams {
  ViewGridParams views{};
  /// Orientation spreading at full resolution (pixels); the half-resolution level uses half.
  int spread_px = 4;
  /// Coarse level: half resolution, anchors every 2 pixels (the spread there, 2 px, makes the
  /// score flat over that much); its best candidates go to the full level.
  MatchParams coarse{.min_score = 0.6, .step_px = 2, .max_matches_per_template = 4, .min_distance_px = 4,
                     .threads = 0};
  /// Coarse candidates kept per search, best first: this many per 100 × 100 pixels of its RoI
  /// (at least this many), so that a whole-image search is not left with the clutter's best.
  int max_candidates = 48;
  double min_score = 0.7;         ///< at full resolution, searched ±2 px around the coarse anchor
  /// Template features with their exact orientation within 2 px (the grid view may be 5° off
  /// the object's).
  double min_edge_coverage = 0.5;
  /// With depth, of the model rendered at the refined pose: features with their exact
  /// orientation within 1 px (a box's faces under similar light leave some creases faint).
  double min_refined_coverage = 0.45;
  // With depth (seed 003 §IV: the TOF cloud): distance from the depth under the match, ICP on the
  // points near the model, and the depth consistency check.
  bool icp = true;
  int icp_iterations = 15;
  double icp_max_distance_m = 0.02;
  double depth_tolerance_m = 0.015;
  double min_depth_agreement = 0.6;  ///< of the model's visible samples where depth is measured
  double noise_per_m2 = 0.004;       ///< added to the tolerance per m² of range (sensor noise)
  int max_detections = 2;            ///< per model and search (a cluster holds one object, or two)
  int threads = 0;                   ///< 0: one per hardware thread; the same result at any count
};

/// One place to search: an image region and the view parameters to try there (from a cluster:
/// segment::view_search_space; or the whole image with a broad range).
struct CadSearch {
  segment::Roi roi{};              ///< empty: the whole image
  segment::ViewRange views{};
};

/// The image to search: colour (RGB or grey), optional depth registered with it (metres along the
/// camera's +z, NaN where missing), and the camera.
struct CadScene {
  const core::ImageU8* image = nullptr;
  const core::ImageF32* depth = nullptr;
  core::PinholeCamera camera{};
};

struct CadDetection {
  int model_index = -1;
  int search_index = -1;
  core::Pose T_camera_object = core::Pose::Identity();
  segment::ViewParams view{};       ///< of the template that matched
  int u = 0, v = 0;                 ///< the object origin's pixel, as matched
  double score = 0;                 ///< template score at full resolution, [0, 1]
  double edge_coverage = 0;
  double depth_agreement = -1;      ///< -1 without depth
  double rmse_m = -1;               ///< ICP residual; -1 without depth
  bool refined = false;             ///< ICP ran and converged
};

struct CadTiming {
  double generation_ms = 0, search_ms = 0, verify_ms = 0;
  int views_generated = 0, views_reused = 0, templates_searched = 0, candidates = 0;
};

struct CadResult {
  core::StatusCode status = core::StatusCode::not_found;
  std::vector<CadDetection> detections;  ///< best first
  CadTiming timing;
};

/// Matches CAD models in images. Owns a renderer (needs headless EGL; the constructor throws
/// std::runtime_error without one) and the cache of generated views. Not thread-safe: use one
/// matcher per thread; `detect` itself runs on params.threads.
class WSM_RECOGNIZE_EXPORT CadMatcher {
 public:
  /// `models`: meshes in their object frames (metres, standing on z = 0 for the upright
  /// assumption). Throws std::invalid_argument for an empty or inconsistent mesh or bad params.
  explicit CadMatcher(std::vector<core::Mesh> models, const CadMatchParams& params = {});
  ~CadMatcher();
  CadMatcher(CadMatcher&&) noexcept;
  CadMatcher& operator=(CadMatcher&&) noexcept;

  /// Finds `model` in `scene` within each search. Status ok with detections, not_found, or
  /// too_few_points when every search is empty or degenerate (an RoI outside the image, a model
  /// with no edges from any view of the range). Throws std::invalid_argument for a model index
  /// out of range, a missing image, a depth image of another size or an invalid range.
  [[nodiscard]] CadResult detect(const CadScene& scene, int model, std::span<const CadSearch> searches);

  [[nodiscard]] std::size_t model_count() const;
  /// The model's rotational symmetry about its +z axis, in longitude cells of the view grid:
  /// views repeat every this many cells, so only those are rendered and searched (a can: 1; a
  /// box: half the circle; a mug: all). The yaw of a detection is then known up to it.
  [[nodiscard]] int longitude_period(int model) const;
  [[nodiscard]] const CadMatchParams& params() const;
  /// Generated views held in the cache, over all models.
  [[nodiscard]] std::size_t cached_views() const;
  void clear_cache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::recognize
