// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// CAD matching behind the recognition API (seed 003 §IV): the database's models with too few
// SIFT features for the keypoint recognizer are found by their edges instead, searched inside
// the image regions of the object clusters on the table (or the whole image when there is no
// depth), and reported as the same Detection the SIFT path gives, so that both paths' results
// merge.

#include <memory>
#include <optional>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/recognize/cad_matcher.h"
#include "wsm/recognize/export.h"
#include "wsm/recognize/object_database.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/segment/table_scene.h"
#include "wsm/segment/view_search_space.h"

namespace wsm::recognize {

/// Fewer SIFT features than this: a model is matched by its CAD edges under `--method auto`.
/// The sim catalog's printed models have 5,700-7,800 features, its textureless ones 17-232.
inline constexpr std::size_t kMinSiftFeatures = 500;

/// One search per cluster (seed 003 §IV-B.1): its RoI and view range, from the cluster's box
/// in the cloud's frame, the table plane (same frame, normal up) and the camera at
/// T_camera_cloud. Clusters that project outside the image are skipped.
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<CadSearch> cluster_searches(
    const std::vector<segment::ObjectCluster>& clusters, const core::Plane& table, const core::Pose& T_camera_cloud,
    const core::PinholeCamera& camera, const segment::ViewSearchParams& params = {});

/// The whole image, for views without depth (no clusters): every longitude, latitudes from
/// lat_min to lat_max (a camera looking down on upright objects: 0 to 80°), roll within
/// ±roll_rad, distances [r_min_m, r_max_m]. Throws std::invalid_argument for an invalid range.
[[nodiscard]] WSM_RECOGNIZE_EXPORT CadSearch whole_image_search(double r_min_m, double r_max_m,
                                                                double lat_min_rad = 0.0, double lat_max_rad = 1.4,
                                                                double roll_rad = 0.35);

struct CadRecognizeParams {
  CadMatchParams match{};
  segment::ViewSearchParams search{};
  /// Views without depth: the whole image over these distances.
  double r_min_m = 0.4, r_max_m = 1.5;
  /// Of a model's detections only the best `max_per_model` are reported.
  int max_per_model = 1;
  /// Detections of different models this close are one object, and the best scoring one is
  /// kept: object origins within same_place_m (with depth), or their pixels within
  /// same_place_px (without).
  double same_place_m = 0.04;
  double same_place_px = 20;
};

/// The scene of one view for CadRecognizer. Depth (with the table's clusters) restricts the
/// search to the clusters' regions; without depth, or with `whole_image`, the whole image is
/// searched.
struct CadSceneInput {
  const core::ImageU8* image = nullptr;
  const core::ImageF32* depth = nullptr;  ///< registered with the image, metres along +z
  core::PinholeCamera camera{};
  /// The clusters on the table, in the camera frame (segment::segment_table_scene of the depth's
  /// cloud), and the table plane; without them the whole image is searched.
  const std::vector<segment::ObjectCluster>* clusters = nullptr;
  std::optional<core::Plane> table{};
};

struct CadRecognition {
  core::StatusCode status = core::StatusCode::not_found;
  std::vector<Detection> detections;  ///< camera frame; `method` "cad"
  std::vector<CadDetection> matches;  ///< the matcher's view of the same detections
  CadTiming timing;
  int searches = 0;                   ///< regions searched per model
};

/// CAD matching of the database's models `models` (indices; all when empty). Owns a CadMatcher
/// (a renderer, and the cache of views, kept across calls: consecutive frames reuse views).
class WSM_RECOGNIZE_EXPORT CadRecognizer {
 public:
  CadRecognizer(const ObjectDatabase& db, std::vector<int> models, const CadRecognizeParams& params = {});
  ~CadRecognizer();
  CadRecognizer(CadRecognizer&&) noexcept;
  CadRecognizer& operator=(CadRecognizer&&) noexcept;

  [[nodiscard]] CadRecognition recognize(const CadSceneInput& scene);
  [[nodiscard]] const std::vector<int>& models() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The database's models that the SIFT recognizer cannot find reliably: fewer than
/// `min_features` features.
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<int> featureless_models(const ObjectDatabase& db,
                                                                       std::size_t min_features = kMinSiftFeatures);

}  // namespace wsm::recognize
