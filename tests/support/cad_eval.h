// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// CAD matching against the simulator's ground truth, shared by the CAD tests and the evaluation
// benchmark: a view of a textureless scene, its table clusters, and each known object's outcome
// (detected within 3 cm with the right model, and its pose errors).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "recognition_eval.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/recognize/cad_recognizer.h"
#include "wsm/segment/table_scene.h"
#include "wsm/sim/objects.h"

namespace wsm::test {

/// The textureless catalog as an object database without SIFT features (the CAD path needs
/// only the meshes; a real database keeps the few features they have).
inline recognize::ObjectDatabase textureless_database() {
  recognize::ObjectDatabase db;
  for (const sim::ObjectModel& m : sim::textureless_catalog()) {
    recognize::ObjectEntry e;
    e.name = m.name;
    e.mesh = m.mesh;
    db.objects.push_back(std::move(e));
  }
  return db;
}

/// The view's table and the clusters on it (camera frame), as `wsm recognize` finds them.
struct TableClusters {
  segment::TableScene scene;
  std::optional<core::Plane> table;
};

inline TableClusters table_clusters(const EvalView& v) {
  TableClusters out;
  const planes::PlaneExtraction ex = planes::extract_planes(v.cloud, {}, {});
  segment::TableSceneParams tp;
  tp.table.up = v.frame.T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  out.scene = segment::segment_table_scene(v.cloud, ex.planes, tp, &v.frame.camera);
  if (out.scene.table.index >= 0) out.table = ex.planes[static_cast<std::size_t>(out.scene.table.index)].plane;
  return out;
}

struct CadOutcome {
  int objects = 0, detected = 0, false_positives = 0;
  std::vector<double> t_err, upright_err_deg;
  std::vector<std::string> missed;  ///< "model (visible fraction, distance)" of each object not found
};

/// Scores detections of the camera frame against the scene's known objects that are at least
/// half visible with 1000 pixels: correct within 3 cm of the true origin. The rotation error is
/// that of the up axis (the catalog's cans and mugs turn about it without changing shape much,
/// boxes by half turns; the position and the up axis are what a grasp needs).
inline void score_cad(const sim::Scene& scene, const EvalView& v, const std::vector<recognize::Detection>& dets,
                      CadOutcome& out) {
  const core::Pose T_camera_world = v.frame.T_world_camera.inverse();
  std::vector<bool> used(dets.size(), false);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::SceneObject& o = scene.objects[i];
    if (!o.known || v.visible[i] < 0.5 || v.pixels[i] < 1000) continue;
    ++out.objects;
    const core::Pose gt = T_camera_world * o.T_world_object;
    const int before = out.detected;
    for (std::size_t d = 0; d < dets.size(); ++d) {
      if (used[d] || dets[d].model != o.model) continue;
      const double t = (dets[d].T_scene_object.translation() - gt.translation()).norm();
      if (t < 0.03) {
        used[d] = true;
        ++out.detected;
        out.t_err.push_back(t);
        const Eigen::Vector3d za = dets[d].T_scene_object.linear().col(2), zb = gt.linear().col(2);
        out.upright_err_deg.push_back(std::acos(std::clamp(za.dot(zb), -1.0, 1.0)) * 180 / 3.14159265358979);
        break;
      }
    }
    if (out.detected == before) {
      char what[160];
      std::snprintf(what, sizeof what, "%s (visible %.2f, %.2f m)", o.model.c_str(), v.visible[i], gt.translation().norm());
      out.missed.emplace_back(what);
    }
  }
  for (std::size_t d = 0; d < dets.size(); ++d) {
    if (used[d]) continue;
    // A detection of a model that is in the scene but not counted (barely visible) is no false positive.
    bool excused = false;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const core::Pose gt = T_camera_world * scene.objects[i].T_world_object;
      if (scene.objects[i].model == dets[d].model && (dets[d].T_scene_object.translation() - gt.translation()).norm() < 0.03) {
        excused = true;
      }
    }
    out.false_positives += excused ? 0 : 1;
  }
}

}  // namespace wsm::test
