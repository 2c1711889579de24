// SPDX-License-Identifier: BSD-3-Clause
#include "plane_options.h"

#include <stdexcept>

#include "wsm/planes/normals.h"

namespace wsm::cli {

void PlaneOptions::add_to(CLI::App& cmd) {
  cmd.add_option("INPUT", input, "A .pcd/.ply cloud, a dataset folder (its first frame), e.g. a `wsm sim` output");
  rgbd.add_to(cmd);
  cmd.add_flag("--world", world, "Work in the world frame (inputs with a camera pose, e.g. `wsm sim` views)");
  cmd.add_option("--threshold", params.inlier_threshold_m, "Inlier distance to a plane, metres (tau of eq. 1)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--max-planes", params.max_planes, "Planes to extract at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd.add_option("--min-inliers", params.min_inliers, "Points a plane needs")->capture_default_str();
  cmd.add_option("--seed", params.seed, "Random seed (same seed, same planes)")->capture_default_str();
  cmd.add_option("--threads", params.threads, "Threads, 0 = all cores (results do not depend on it)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

PlaneRun run_planes(const PlaneOptions& o, core::StageTimer& timer) {
  PlaneRun run;
  {
    auto stage = timer.scope("load");
    run.input = load_input(o.input, o.rgbd);
  }
  if (run.input.kind == InputKind::mesh) {
    throw std::invalid_argument(o.input + ": is a mesh; planes and segment need a point cloud, an RGB-D pair or a dataset");
  }
  run.cloud = std::move(run.input.cloud);
  if (o.world) {
    if (run.input.kind != InputKind::dataset || !run.input.first_frame.T_world_camera) {
      throw std::invalid_argument(o.input + ": has no camera pose; drop --world to work in the camera frame");
    }
    run.cloud = core::transformed(run.cloud, *run.input.first_frame.T_world_camera);
    run.in_world = true;
  }
  std::vector<Eigen::Vector3f> normals;
  if (!run.cloud.is_organized() && o.params.use_normals) {
    auto stage = timer.scope("normals");
    normals = planes::knn_normals(run.cloud, {.threads = o.params.threads});
  }
  auto stage = timer.scope("planes");
  run.extraction = planes::extract_planes(run.cloud, normals, o.params);
  return run;
}

}  // namespace wsm::cli
