// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/cad_recognizer.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::recognize {

std::vector<CadSearch> cluster_searches(const std::vector<segment::ObjectCluster>& clusters, const core::Plane& table,
                                        const core::Pose& T_camera_cloud, const core::PinholeCamera& camera,
                                        const segment::ViewSearchParams& params) {
  std::vector<CadSearch> out;
  for (const segment::ObjectCluster& c : clusters) {
    const segment::ViewSearchSpace s = segment::view_search_space(c, table, T_camera_cloud, camera, params);
    if (s.status != core::StatusCode::ok) continue;
    out.push_back({.roi = s.roi, .views = s.views});
  }
  return out;
}

CadSearch whole_image_search(double r_min_m, double r_max_m, double lat_min_rad, double lat_max_rad, double roll_rad) {
  constexpr double kPi = std::numbers::pi;
  CadSearch s;
  s.views = {.lon_min_rad = -kPi, .lon_max_rad = kPi, .lat_min_rad = lat_min_rad, .lat_max_rad = lat_max_rad,
             .roll_min_rad = -roll_rad, .roll_max_rad = roll_rad, .r_min_m = r_min_m, .r_max_m = r_max_m};
  if (!s.views.valid() || !(r_min_m > 0) || !(roll_rad >= 0)) {
    throw std::invalid_argument(core::format_message("wsm::recognize::whole_image_search", "distances [", r_min_m,
                                                     ", ", r_max_m, "], latitudes [", lat_min_rad, ", ", lat_max_rad,
                                                     "], roll ", roll_rad, " do not form a valid view range"));
  }
  return s;
}

std::vector<int> featureless_models(const ObjectDatabase& db, std::size_t min_features) {
  std::vector<int> out;
  for (std::size_t i = 0; i < db.objects.size(); ++i) {
    if (db.objects[i].features.keypoints.size() < min_features) out.push_back(static_cast<int>(i));
  }
  return out;
}

struct CadRecognizer::Impl {
  CadRecognizeParams params;
  std::vector<int> models;
  std::vector<std::string> names;
  std::unique_ptr<CadMatcher> matcher;
};

CadRecognizer::CadRecognizer(const ObjectDatabase& db, std::vector<int> models, const CadRecognizeParams& params)
    : impl_(std::make_unique<Impl>()) {
  if (models.empty()) {
    for (std::size_t i = 0; i < db.objects.size(); ++i) models.push_back(static_cast<int>(i));
  }
  std::vector<core::Mesh> meshes;
  for (const int m : models) {
    if (m < 0 || m >= static_cast<int>(db.objects.size())) {
      throw std::invalid_argument(core::format_message("wsm::recognize::CadRecognizer", "model index ", m,
                                                       " outside the database's ", db.objects.size(), " objects"));
    }
    meshes.push_back(db.objects[static_cast<std::size_t>(m)].mesh);
    impl_->names.push_back(db.objects[static_cast<std::size_t>(m)].name);
  }
  if (!(params.r_min_m > 0 && params.r_max_m >= params.r_min_m) || params.max_per_model < 1) {
    throw std::invalid_argument(core::format_message("wsm::recognize::CadRecognizer", "r_min_m=", params.r_min_m,
                                                     ", r_max_m=", params.r_max_m, ", max_per_model=",
                                                     params.max_per_model, ": need 0 < r_min <= r_max and >= 1"));
  }
  impl_->params = params;
  impl_->models = std::move(models);
  impl_->matcher = std::make_unique<CadMatcher>(std::move(meshes), params.match);
}

CadRecognizer::~CadRecognizer() = default;
CadRecognizer::CadRecognizer(CadRecognizer&&) noexcept = default;
CadRecognizer& CadRecognizer::operator=(CadRecognizer&&) noexcept = default;
const std::vector<int>& CadRecognizer::models() const { return impl_->models; }

CadRecognition CadRecognizer::recognize(const CadSceneInput& scene) {
  CadRecognition out;
  std::vector<CadSearch> searches;
  if (scene.depth != nullptr && scene.clusters != nullptr && scene.table) {
    searches = cluster_searches(*scene.clusters, *scene.table, core::Pose::Identity(), scene.camera, impl_->params.search);
    if (searches.empty()) {
      out.status = core::StatusCode::too_few_points;  // no cluster in view: nothing to search
      return out;
    }
  } else {
    searches.push_back(whole_image_search(impl_->params.r_min_m, impl_->params.r_max_m));
  }
  out.searches = static_cast<int>(searches.size());
  const CadScene cad{.image = scene.image, .depth = scene.depth, .camera = scene.camera};
  for (std::size_t k = 0; k < impl_->models.size(); ++k) {
    CadResult r = impl_->matcher->detect(cad, static_cast<int>(k), searches);
    out.timing.generation_ms += r.timing.generation_ms;
    out.timing.search_ms += r.timing.search_ms;
    out.timing.verify_ms += r.timing.verify_ms;
    out.timing.views_generated += r.timing.views_generated;
    out.timing.views_reused += r.timing.views_reused;
    out.timing.templates_searched += r.timing.templates_searched;
    out.timing.candidates += r.timing.candidates;
    for (CadDetection& d : r.detections) {
      d.model_index = impl_->models[k];
      Detection det;
      det.model = impl_->names[k];
      det.method = "cad";
      det.model_index = impl_->models[k];
      det.T_scene_object = d.T_camera_object;
      det.rmse_m = std::max(0.0, d.rmse_m);
      det.icp_converged = d.refined;
      det.visible_fraction = d.depth_agreement >= 0 ? d.depth_agreement : 1.0;
      det.score = d.score * d.edge_coverage * det.visible_fraction;
      out.detections.push_back(det);
      out.matches.push_back(d);
    }
  }
  // One object per place: where detections of several models overlap (the same cluster seen as
  // a can and as a mug), the best scoring one stays (seed 003 Figs. 10-11: similar silhouettes).
  std::vector<std::size_t> order(out.detections.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return out.detections[a].score > out.detections[b].score;
  });
  std::vector<Detection> kept;
  std::vector<CadDetection> kept_matches;
  std::vector<int> per_model(impl_->models.size(), 0);
  for (const std::size_t i : order) {
    const Detection& d = out.detections[i];
    const CadDetection& m = out.matches[i];
    const bool overlaps = std::any_of(kept_matches.begin(), kept_matches.end(), [&](const CadDetection& o) {
      if (m.depth_agreement >= 0 && o.depth_agreement >= 0) {
        return (d.T_scene_object.translation() - o.T_camera_object.translation()).norm() < impl_->params.same_place_m;
      }
      return std::hypot(m.u - o.u, m.v - o.v) < impl_->params.same_place_px;
    });
    const auto slot = static_cast<std::size_t>(
        std::find(impl_->models.begin(), impl_->models.end(), d.model_index) - impl_->models.begin());
    if (overlaps || per_model[slot] >= impl_->params.max_per_model) continue;
    ++per_model[slot];
    kept.push_back(d);
    kept_matches.push_back(m);
  }
  out.detections = std::move(kept);
  out.matches = std::move(kept_matches);
  out.status = out.detections.empty() ? core::StatusCode::not_found : core::StatusCode::ok;
  return out;
}

}  // namespace wsm::recognize
