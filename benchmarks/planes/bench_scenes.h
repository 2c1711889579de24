// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The inputs of the plane and segmentation benchmarks, shared by wsm's and the peers': the PCL
// mug and milk scenes (real, 640 x 480) from ../shared/data when present, and a synthetic VGA
// view of a cluttered table from wsm's simulator (RGB-D noise on) with its ground-truth table
// plane. Each is made once per process.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <string>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/pcd.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/table_region.h"
#include "wsm/segment/table_scene.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::bench {

struct BenchScene {
  core::Cloud cloud;                 ///< sensor frame
  std::optional<core::Plane> table;  ///< ground truth, sensor frame (synthetic scene only)
  int planes = 0;                    ///< planes wsm extracts here: the peers extract as many
  std::vector<std::uint32_t> candidates;  ///< wsm's points above the table: every clusterer gets these
};

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_BENCH_DATA_DIR;
}

/// "mug", "milk" (empty clouds when the data are absent) or "sim".
inline const BenchScene& scene(const std::string& name) {
  static std::map<std::string, BenchScene> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  BenchScene s;
  if (name == "sim") {
    const sim::Scene scene = sim::generate_scene({.seed = 2});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    sim::Random rng(2);
    const core::PinholeCamera cam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
    const Eigen::Vector3d t = scene.target().T_world_object.translation();
    const core::Pose T_world_camera = sim::views_around(t, 1, 0.9, 0.9, 0, t - Eigen::Vector3d(0, 1, 0)).front();
    s.cloud = core::cloud_from_depth(sim::simulate_view(sr, cam, T_world_camera, {}, rng).depth, cam);
    core::Plane table;
    table.normal = T_world_camera.linear().transpose() * scene.table_plane.normal;
    table.offset = scene.table_plane.offset + scene.table_plane.normal.dot(T_world_camera.translation());
    s.table = table;
  } else {
    const auto path = data_dir() / "pcl_table_scenes" /
                      (name == "mug" ? "table_scene_mug_stereo_textured.pcd" : "milk_cartoon_all_small_clorox.pcd");
    if (std::filesystem::exists(path)) s.cloud = io::read_pcd(path);
  }
  if (!s.cloud.empty()) {
    const planes::PlaneExtraction r = planes::extract_planes(s.cloud, {});
    s.planes = static_cast<int>(r.planes.size());
    const segment::TableScene t = segment::segment_table_scene(s.cloud, r.planes);
    // All points above the table (the clusterers' input), not only those of kept clusters.
    if (t.table.index >= 0) {
      const core::Plane& tp = r.planes[static_cast<std::size_t>(t.table.index)].plane;
      const segment::TableRegion region(tp, 0.01, 0.5);
      for (std::uint32_t i = 0; i < s.cloud.size(); ++i) {
        if (s.cloud.positions[i].allFinite() && region.contains(s.cloud.positions[i].cast<double>())) s.candidates.push_back(i);
      }
    }
  }
  return cache.emplace(name, std::move(s)).first->second;
}

inline const char* const kSceneNames[] = {"mug", "milk", "sim"};

/// The scene a benchmark's first argument names (0 mug, 1 milk, 2 sim), or null after
/// marking the benchmark skipped when its data are absent.
inline const BenchScene* scene_or_skip(benchmark::State& state) {
  const BenchScene& s = scene(kSceneNames[state.range(0)]);
  if (s.cloud.empty()) {
    state.SkipWithError("shared data absent (set WSM_DATA_DIR)");
    return nullptr;
  }
  return &s;
}

/// Angle (degrees) and offset (millimetres) between a found plane and the ground truth.
inline std::pair<double, double> plane_error(const Eigen::Vector3d& n, double d, const core::Plane& truth) {
  const double sign = n.dot(truth.normal) < 0 ? -1.0 : 1.0;
  const double angle = std::acos(std::min(1.0, sign * n.normalized().dot(truth.normal))) * 180 / std::numbers::pi;
  return {angle, 1e3 * std::abs(sign * d / n.norm() - truth.offset)};
}

/// Counters table_err_deg and table_err_mm of the found plane (n, d) nearest the ground-truth
/// table among those within 2 degrees of it (synthetic scene only).
inline void table_error_counters(benchmark::State& state, const BenchScene& s,
                                 const std::vector<std::pair<Eigen::Vector3d, double>>& found) {
  if (!s.table) return;
  double best_angle = 180, best_mm = 1e9;
  for (const auto& [n, d] : found) {
    const auto [angle, mm] = plane_error(n, d, *s.table);
    if (angle < 2 && mm < best_mm) best_angle = angle, best_mm = mm;
  }
  state.counters["table_err_deg"] = best_angle;
  state.counters["table_err_mm"] = best_mm;
}

}  // namespace wsm::bench
