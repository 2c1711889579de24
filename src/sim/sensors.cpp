// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::sim {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void add_color_noise(core::ImageU8& img, double sigma, Random& rng) {
  if (sigma <= 0) return;
  for (auto& v : img.data) v = static_cast<std::uint8_t>(std::clamp(std::lround(v + rng.normal(0, sigma)), 0L, 255L));
}

}  // namespace

SceneRenderer::SceneRenderer(render::Renderer& renderer, const Scene& scene) : renderer_(renderer) {
  instances_.push_back({renderer_.add_mesh(scene.floor), core::Pose::Identity(), kFloorLabel});
  instances_.push_back({renderer_.add_mesh(scene.wall), core::Pose::Identity(), kWallLabel});
  instances_.push_back({renderer_.add_mesh(scene.table), core::Pose::Identity(), kTableLabel});
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    instances_.push_back({renderer_.add_mesh(scene.models[i].mesh), scene.objects[i].T_world_object, scene.objects[i].label()});
  }
}

render::RenderResult SceneRenderer::render(const render::View& view, bool shading) {
  return renderer_.render(view, instances_, {.background = {0, 0, 0}, .shading = shading});
}

core::ImageF32 apply_rgbd_noise(const core::ImageF32& depth, const core::PinholeCamera& cam, const RgbdNoise& n,
                                Random& rng) {
  cam.validate("wsm::sim::apply_rgbd_noise");
  if (depth.width != cam.width || depth.height != cam.height || depth.channels != 1 || !(n.baseline_m > 0) ||
      !(n.disparity_step_px > 0) || n.sigma_base_m < 0 || n.sigma_quad_per_m2 < 0) {
    throw std::invalid_argument(core::format_message("wsm::sim::apply_rgbd_noise", "depth ", depth.width, "x",
                                                     depth.height, " must match the camera and parameters be > 0"));
  }
  const int w = depth.width, h = depth.height;
  const double fb = cam.fx * n.baseline_m;
  core::ImageF32 out(w, h, 1, kNaN);
  const double cos_max = std::cos(n.max_incidence_rad);
  auto point = [&](int u, int v) { return cam.back_project(u, v, depth.at(u, v)); };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double z = depth.at(u, v);
      if (!std::isfinite(z)) continue;
      // Incidence angle from the local surface normal: differences to a horizontal and a
      // vertical neighbour on the same surface (forward where possible, else backward).
      auto same = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < w && y < h && std::isfinite(depth.at(x, y)) &&
               std::abs(depth.at(x, y) - z) < n.edge_jump_m;
      };
      const int du = same(u + 1, v) ? 1 : (same(u - 1, v) ? -1 : 0);
      const int dv = same(u, v + 1) ? 1 : (same(u, v - 1) ? -1 : 0);
      if (du != 0 && dv != 0) {
        const Eigen::Vector3d p = point(u, v);
        const Eigen::Vector3d nrm = (point(u + du, v) - p).cross(point(u, v + dv) - p);
        if (nrm.norm() > 0 && std::abs(nrm.normalized().dot(p.normalized())) < cos_max) continue;
      }
      const double sigma = n.sigma_base_m + n.sigma_quad_per_m2 * (z - 0.4) * (z - 0.4);
      const double noisy = z + rng.normal(0, sigma);
      if (noisy <= 0) continue;
      const double d = std::round(fb / noisy / n.disparity_step_px) * n.disparity_step_px;
      if (d <= 0) continue;
      out.at(u, v) = static_cast<float>(fb / d);
    }
  }
  // Projector shadow right of depth edges that step away from the camera.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u + 1 < w; ++u) {
      const double zn = depth.at(u, v), zf = depth.at(u + 1, v);
      if (!std::isfinite(zn) || !std::isfinite(zf) || zf - zn <= n.edge_jump_m) continue;
      const int band = static_cast<int>(std::ceil(fb * (1.0 / zn - 1.0 / zf)));
      for (int k = 1; k <= band && u + k < w; ++k) out.at(u + k, v) = kNaN;
    }
  }
  return out;
}

core::ImageF32 apply_tof_noise(const core::ImageF32& depth, const TofNoise& n, Random& rng) {
  return apply_tof_noise_with_flying(depth, n, rng).depth;
}

TofNoiseOutput apply_tof_noise_with_flying(const core::ImageF32& depth, const TofNoise& n, Random& rng) {
  if (depth.channels != 1 || n.sigma_m < 0 || n.sigma_per_m < 0 || !(n.edge_jump_m > 0)) {
    throw std::invalid_argument("[wsm::sim::apply_tof_noise] needs 1-channel depth and non-negative noise");
  }
  const int w = depth.width, h = depth.height;
  TofNoiseOutput result{core::ImageF32(w, h, 1, kNaN), core::ImageU8(w, h, 1, 0), 0};
  core::ImageF32& out = result.depth;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float z = depth.at(u, v);
      if (!std::isfinite(z)) continue;
      float lo = z, hi = z;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int x = u + du, y = v + dv;
          if (x < 0 || y < 0 || x >= w || y >= h || !std::isfinite(depth.at(x, y))) continue;
          lo = std::min(lo, depth.at(x, y));
          hi = std::max(hi, depth.at(x, y));
        }
      }
      double value = z;
      const bool flying = hi - lo > n.edge_jump_m;
      if (flying) value = lo + rng.uniform() * (hi - lo);
      value += rng.normal(0, n.sigma_m + n.sigma_per_m * value);
      if (value <= 0) continue;
      out.at(u, v) = static_cast<float>(value);
      if (flying) {
        result.flying.at(u, v) = 1;
        ++result.flying_count;
      }
    }
  }
  return result;
}

SensorFrame simulate_view(SceneRenderer& scene, const core::PinholeCamera& camera, const core::Pose& T_world_camera,
                          const SensorParams& p, Random& rng) {
  SensorFrame f;
  f.camera = camera;
  f.T_world_camera = T_world_camera;
  render::RenderResult r = scene.render(render::View{camera, T_world_camera});
  f.true_depth = r.depth;
  f.labels = std::move(r.labels);
  f.color = std::move(r.color);
  const double color_sigma = p.kind == SensorKind::tof ? p.tof.color_sigma : p.rgbd.color_sigma;
  if (p.noise) add_color_noise(f.color, color_sigma, rng);
  switch (p.kind) {
    case SensorKind::rgbd:
      f.depth = p.noise ? apply_rgbd_noise(r.depth, camera, p.rgbd, rng) : r.depth;
      break;
    case SensorKind::tof:
      f.depth = p.noise ? apply_tof_noise(r.depth, p.tof, rng) : r.depth;
      break;
    case SensorKind::stereo: {
      if (!(p.stereo_baseline_m > 0)) throw std::invalid_argument("[wsm::sim::simulate_view] stereo baseline must be > 0");
      core::Pose T_left_right = core::Pose::Identity();
      T_left_right.translation() = Eigen::Vector3d(p.stereo_baseline_m, 0, 0);
      f.right = scene.render(render::View{camera, T_world_camera * T_left_right}).color;
      if (p.noise) add_color_noise(f.right, p.rgbd.color_sigma, rng);
      f.baseline_m = p.stereo_baseline_m;
      break;
    }
  }
  return f;
}

std::vector<core::Pose> views_around(const Eigen::Vector3d& target, int count, double distance_m,
                                     double elevation_rad, double spread_rad, const Eigen::Vector3d& toward) {
  if (count < 1 || !(distance_m > 0)) {
    throw std::invalid_argument(core::format_message("wsm::sim::views_around", "count=", count, " distance_m=",
                                                     distance_m, " must be >= 1 and > 0"));
  }
  Eigen::Vector3d dir = toward - target;
  dir.z() = 0;
  const double base = dir.norm() > 1e-9 ? std::atan2(dir.y(), dir.x()) : 0.0;
  std::vector<core::Pose> poses;
  for (int i = 0; i < count; ++i) {
    const double az = base + (count == 1 ? 0.0 : spread_rad * (static_cast<double>(i) / (count - 1) - 0.5));
    const Eigen::Vector3d eye = target + distance_m * Eigen::Vector3d(std::cos(elevation_rad) * std::cos(az),
                                                                      std::cos(elevation_rad) * std::sin(az),
                                                                      std::sin(elevation_rad));
    poses.push_back(look_at(eye, target));
  }
  return poses;
}

std::vector<SensorFrame> target_views(SceneRenderer& scene, const Scene& description, int count,
                                      const SensorParams& params, double distance_m, std::uint64_t seed) {
  const core::PinholeCamera camera{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
  const Eigen::Vector3d target = description.objects.empty()
                                     ? Eigen::Vector3d(0, 0, description.table_height_m)
                                     : Eigen::Vector3d(description.target().T_world_object.translation());
  const auto poses = views_around(target + Eigen::Vector3d(0, 0, 0.05), count, distance_m, 50 * M_PI / 180,
                                  120 * M_PI / 180, target - Eigen::Vector3d(0, 1, 0));
  Random rng(seed ^ 0x5eed5eedULL);
  std::vector<SensorFrame> frames;
  for (const auto& T : poses) frames.push_back(simulate_view(scene, camera, T, params, rng));
  return frames;
}

}  // namespace wsm::sim
