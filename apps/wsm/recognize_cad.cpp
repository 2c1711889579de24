// SPDX-License-Identifier: BSD-3-Clause
#include "recognize_cad.h"

#include <cmath>
#include <limits>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/table_scene.h"

namespace wsm::cli {

CadRun run_cad(const recognize::ObjectDatabase& db, const std::vector<int>& models, const core::ImageU8& image,
               const core::Cloud& cloud, const core::PinholeCamera& camera,
               const std::optional<core::Pose>& T_world_camera, const CadOptions& options, core::StageTimer& timer) {
  CadRun run;
  const bool has_depth = cloud.is_organized() && static_cast<int>(cloud.width) == image.width &&
                         static_cast<int>(cloud.height) == image.height;
  core::ImageF32 depth;
  std::vector<segment::ObjectCluster> clusters;
  std::optional<core::Plane> table;
  if (has_depth) {
    auto stage = timer.scope("cad_clusters");
    depth = core::depth_from_cloud(cloud);
    if (!options.whole_image) {
      const core::Cloud in_camera = core::transformed(cloud, cloud.T_cloud_sensor.inverse());
      const planes::PlaneExtraction ex = planes::extract_planes(in_camera, {}, {});
      segment::TableSceneParams tp;
      tp.threads = options.threads;
      if (T_world_camera) tp.table.up = T_world_camera->linear().transpose() * Eigen::Vector3d::UnitZ();
      const segment::TableScene ts = segment::segment_table_scene(in_camera, ex.planes, tp, &camera);
      if (ts.table.index >= 0) {
        table = ex.planes[static_cast<std::size_t>(ts.table.index)].plane;
        clusters = ts.clusters;
      }
    }
  }
  recognize::CadRecognizeParams params;
  params.r_min_m = options.min_distance_m;
  params.r_max_m = options.max_distance_m;
  params.match.threads = options.threads;
  recognize::CadRecognizer rec(db, models, params);
  const bool by_clusters = has_depth && table.has_value() && !options.whole_image;
  {
    auto stage = timer.scope("cad_match");
    run.result = rec.recognize({.image = &image, .depth = has_depth ? &depth : nullptr, .camera = camera,
                                .clusters = by_clusters ? &clusters : nullptr, .table = by_clusters ? table : std::nullopt});
  }
  nlohmann::json names = nlohmann::json::array();
  for (const int m : models) names.push_back(db.objects[static_cast<std::size_t>(m)].name);
  const recognize::CadTiming& t = run.result.timing;
  run.summary = {{"models", names},
                 {"search", by_clusters ? "clusters" : "whole_image"},
                 {"clusters", clusters.size()},
                 {"searches", run.result.searches},
                 {"status", std::string(core::to_string(run.result.status))},
                 {"views_rendered", t.views_generated},
                 {"views_reused", t.views_reused},
                 {"templates_searched", t.templates_searched},
                 {"generation_ms", t.generation_ms},
                 {"search_ms", t.search_ms},
                 {"verify_ms", t.verify_ms}};
  return run;
}

}  // namespace wsm::cli
