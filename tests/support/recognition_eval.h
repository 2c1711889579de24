// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Recognition against the simulator's ground truth, shared by the recognition tests and the
// evaluation program (benchmarks/recognize): render a view, compute its 3D keypoints the way
// `wsm recognize` does, recognize, and score each known object in view.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/features/keypoints.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/render/renderer.h"
#include "wsm/segment/search_space.h"
#include "wsm/sensing/stereo.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::test {

inline const core::PinholeCamera kEvalCamera{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

/// The simulator's catalog as a database (every scene's known objects), once per process (with
/// `params` of the first call). The test suite builds it once for all its processes (a CTest
/// fixture writes it and sets WSM_TEST_CATALOG_DB); elsewhere it is built here.
inline const recognize::ObjectDatabase& catalog_database(const recognize::BuildParams& params = {}) {
  static const recognize::ObjectDatabase db = [&] {
    if (const char* dir = std::getenv("WSM_TEST_CATALOG_DB")) {
      if (std::filesystem::exists(std::filesystem::path(dir) / "database.json")) return recognize::load_database(dir);
    }
    recognize::ObjectDatabase d;
    for (const sim::ObjectModel& m : sim::known_catalog()) {
      d.objects.push_back(recognize::build_object_entry(m.name, m.mesh, params));
    }
    return d;
  }();
  return db;
}

struct EvalView {
  sim::SensorFrame frame;
  core::Cloud cloud;                ///< organized, camera frame (depth, or dense stereo)
  features::KeypointSet keys;
  double keypoints_ms = 0;          ///< SIFT + lifting / stereo matching (dense stereo excluded)
  std::vector<double> visible;      ///< per scene object: visible pixels / pixels when alone
  std::vector<std::size_t> pixels;  ///< per scene object: visible pixels
};

inline EvalView simulate_eval_view(sim::SceneRenderer& sr, const sim::Scene& scene, const core::Pose& T_world_camera,
                                   sim::SensorKind kind, std::uint64_t seed,
                                   const features::SiftParams& sift = {}) {
  EvalView v;
  sim::Random rng(seed);
  v.frame = sim::simulate_view(sr, kEvalCamera, T_world_camera, {.kind = kind}, rng);
  const auto t0 = std::chrono::steady_clock::now();
  if (kind == sim::SensorKind::stereo) {
    v.cloud = sensing::stereo_to_cloud(v.frame.color, v.frame.right, v.frame.camera, v.frame.baseline_m,
                                       sensing::StereoParams::for_depth_range(v.frame.camera.fx, v.frame.baseline_m, 0.3, 3.0));
    const auto t1 = std::chrono::steady_clock::now();
    v.keys = features::stereo_keypoints(v.frame.color, v.frame.right, v.frame.camera, v.frame.baseline_m, sift, {},
                                        &v.cloud);
    v.keypoints_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  } else {
    v.cloud = core::cloud_from_depth(v.frame.depth, v.frame.camera);
    v.keys = features::rgbd_keypoints(v.frame.color, v.cloud, sift, {.focal_px = v.frame.camera.fx});
    v.keypoints_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  // Visibility: pixels of each object in the scene's label image over its pixels rendered alone
  // by a camera three times as wide and high with the same centre, so that the parts outside the
  // image count as unseen too.
  core::PinholeCamera wide = kEvalCamera;
  wide.width *= 3;
  wide.height *= 3;
  wide.cx += kEvalCamera.width;
  wide.cy += kEvalCamera.height;
  const render::View view{wide, T_world_camera};
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::uint32_t label = scene.objects[i].label();
    const std::size_t seen = static_cast<std::size_t>(std::count(v.frame.labels.data.begin(), v.frame.labels.data.end(), label));
    const render::Instance& inst = sr.instances()[3 + i];  // floor, wall, table, then the objects
    const render::RenderResult alone = sr.renderer().render(view, std::span<const render::Instance>(&inst, 1));
    const std::size_t all = static_cast<std::size_t>(std::count(alone.labels.data.begin(), alone.labels.data.end(), label));
    v.visible.push_back(all > 0 ? static_cast<double>(seen) / static_cast<double>(all) : 0.0);
    v.pixels.push_back(seen);
  }
  return v;
}

/// The search space of a view: keypoints within the tallest object's height above the table.
inline std::vector<std::uint32_t> eval_search_space(const EvalView& v, double height_m) {
  std::vector<Eigen::Vector3f> pos;
  for (const auto& k : v.keys.keypoints) pos.push_back(k.position);
  segment::TableSearchParams p;
  p.table.up = v.frame.T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  p.search.max_height_m = height_m;
  p.search.min_height_m = 0.01;
  return segment::table_search_space(v.cloud, pos, p).space.kept;
}

struct ObjectOutcome {
  std::string model;
  double visible = 0;
  std::size_t pixels = 0;
  double distance_m = 0;       ///< camera to object
  bool detected = false;
  int matches = 0;
  double translation_error_m = 0, rotation_error_deg = 0;
};

struct ViewOutcome {
  std::vector<ObjectOutcome> objects;  ///< the known objects of the scene
  int false_positives = 0;             ///< detections matching no object of their model
};

/// A detection is correct when its model is the object's and its position is within 3 cm of
/// the true one (the pose errors are reported, not thresholded).
inline ViewOutcome score_view(const sim::Scene& scene, const EvalView& v, const recognize::Recognition& r) {
  ViewOutcome out;
  const core::Pose T_camera_world = v.frame.T_world_camera.inverse();
  std::vector<bool> used(r.detections.size(), false);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::SceneObject& o = scene.objects[i];
    if (!o.known) continue;
    ObjectOutcome oc;
    oc.model = o.model;
    oc.visible = v.visible[i];
    oc.pixels = v.pixels[i];
    const core::Pose gt = T_camera_world * o.T_world_object;
    oc.distance_m = gt.translation().norm();
    for (std::size_t d = 0; d < r.detections.size(); ++d) {
      const recognize::Detection& det = r.detections[d];
      if (used[d] || det.model != o.model) continue;
      if (core::translation_error_m(det.T_scene_object, gt) < 0.03) {
        used[d] = true;
        oc.detected = true;
        oc.matches = det.matches;
        oc.translation_error_m = core::translation_error_m(det.T_scene_object, gt);
        oc.rotation_error_deg = core::rotation_error_rad(det.T_scene_object, gt) * 180 / 3.14159265358979;
        break;
      }
    }
    out.objects.push_back(oc);
  }
  for (const bool u : used) out.false_positives += u ? 0 : 1;
  return out;
}

template <typename T>
T median_of(std::vector<T> v) {
  if (v.empty()) return T{};
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace wsm::test
