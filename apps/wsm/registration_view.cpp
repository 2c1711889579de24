// SPDX-License-Identifier: BSD-3-Clause
#include "registration_view.h"

#include <chrono>
#include <stdexcept>

#include "view_keypoints.h"
#include "wsm/core/depth_to_cloud.h"

namespace wsm::cli {

namespace {

ViewInput with_keypoints(std::string name, core::ImageU8 image, const core::ImageU8& right, double baseline_m,
                         core::Cloud cloud, const std::optional<core::PinholeCamera>& camera, double min_depth_m,
                         double max_depth_m) {
  ViewInput v;
  v.name = std::move(name);
  v.camera = camera;
  features::KeypointSet keys;
  if (!image.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    keys = view_keypoints(image, right, cloud, camera, baseline_m, min_depth_m, max_depth_m);
    v.keypoints_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    v.has_image = true;
  }
  v.image = std::move(image);
  v.prepared = registration::prepare_view(std::move(keys), std::move(cloud), {}, camera);
  return v;
}

}  // namespace

ViewInput frame_view(io::Frame frame, double min_depth_m, double max_depth_m) {
  core::Cloud cloud;
  if (!frame.right.empty()) {
    if (!frame.camera) throw std::invalid_argument("frame " + frame.name + ": a stereo view needs its intrinsics");
    cloud = stereo_view_cloud(frame.color, frame.right, *frame.camera, frame.baseline_m, min_depth_m, max_depth_m);
  } else {
    cloud = frame_to_cloud(frame);
  }
  ViewInput v = with_keypoints(frame.name, std::move(frame.color), frame.right, frame.baseline_m, std::move(cloud),
                               frame.camera, min_depth_m, max_depth_m);
  v.T_world_camera = frame.T_world_camera;
  v.truth = std::move(frame.objects);
  return v;
}

ViewInput load_view_input(const std::string& path, const RgbdOptions& rgbd, std::size_t frame,
                          const std::string& frame_option, double min_depth_m, double max_depth_m) {
  LoadedInput in = load_input_frame(path, rgbd, frame, frame_option);
  if (in.kind == InputKind::dataset || in.kind == InputKind::rgbd) {
    ViewInput v = frame_view(std::move(in.first_frame), min_depth_m, max_depth_m);
    if (in.kind == InputKind::rgbd) v.name = path;
    return v;
  }
  core::Cloud cloud = std::move(in.cloud);
  if (in.kind == InputKind::mesh) {
    cloud.positions = in.mesh.vertices;
    cloud.width = cloud.positions.size();
    cloud.height = 1;
  }
  if (cloud.count_finite() == 0) throw std::invalid_argument(path + " has no finite points");
  if (cloud.is_organized() && cloud.has_colors()) {
    // An organized coloured cloud is an RGB-D view: its image is its colours, its camera the
    // pinhole its points fit.
    core::ImageU8 image = core::color_image(cloud);
    const std::optional<core::PinholeCamera> camera = core::fit_pinhole(cloud);
    return with_keypoints(path, std::move(image), {}, 0, std::move(cloud), camera, min_depth_m, max_depth_m);
  }
  return with_keypoints(path, {}, {}, 0, std::move(cloud), std::nullopt, min_depth_m, max_depth_m);
}

}  // namespace wsm::cli
