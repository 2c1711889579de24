// SPDX-License-Identifier: BSD-3-Clause
#include "view_templates.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wsm/core/parallel.h"

namespace wsm::recognize {
namespace {

constexpr double kPi = std::numbers::pi;

bool full_circle(const segment::ViewRange& r, double step) {
  return r.lon_max_rad - r.lon_min_rad >= 2 * kPi - 0.5 * step;
}

/// Grid values k·step covering [lo, hi] (outward), clamped to [min, max].
std::vector<double> grid_values(double lo, double hi, double step, double min, double max) {
  std::vector<double> out;
  const auto k0 = static_cast<long>(std::floor(lo / step + 1e-9)), k1 = static_cast<long>(std::ceil(hi / step - 1e-9));
  for (long k = k0; k <= k1; ++k) {
    const double x = std::clamp(static_cast<double>(k) * step, min, max);
    if (out.empty() || x > out.back() + 1e-9) out.push_back(x);
  }
  return out;
}

std::vector<double> longitudes(const segment::ViewRange& r, double step) {
  if (full_circle(r, step)) {
    // An even division of the circle near the step.
    const int n = std::max(1, static_cast<int>(std::lround(2 * kPi / step)));
    std::vector<double> out;
    for (int i = 0; i < n; ++i) out.push_back(-kPi + 2 * kPi * i / n);
    return out;
  }
  return grid_values(r.lon_min_rad, r.lon_max_rad, step, -1e9, 1e9);
}

/// Distance exponents k of r = scale_step^k covering [r_min, r_max].
std::pair<long, long> distance_exponents(const segment::ViewRange& r, double scale_step) {
  const double l = std::log(scale_step);
  return {static_cast<long>(std::floor(std::log(r.r_min_m) / l + 1e-9)),
          static_cast<long>(std::ceil(std::log(r.r_max_m) / l - 1e-9))};
}

/// The longest distance from the object origin to a vertex: the image of the model lies within
/// the projection of a sphere of this radius about the origin.
double reach_of(const core::Mesh& mesh) {
  double r = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) r = std::max(r, static_cast<double>(v.norm()));
  return r;
}

bool angle_within(double x, double lo, double hi, double tol) { return x >= lo - tol && x <= hi + tol; }

bool lon_within(double lon, const segment::ViewRange& r, double tol) {
  if (r.lon_max_rad - r.lon_min_rad >= 2 * kPi - 1e-9) return true;
  for (const double shift : {-2 * kPi, 0.0, 2 * kPi}) {
    if (angle_within(lon + shift, r.lon_min_rad, r.lon_max_rad, tol)) return true;
  }
  return false;
}

}  // namespace

segment::ViewRange snapped_range(const segment::ViewRange& range, const ViewGridParams& grid) {
  segment::ViewRange s = range;
  if (full_circle(range, grid.lon_step_rad)) {
    s.lon_min_rad = -kPi, s.lon_max_rad = kPi;
  } else {
    s.lon_min_rad = std::floor(range.lon_min_rad / grid.lon_step_rad + 1e-9) * grid.lon_step_rad;
    s.lon_max_rad = std::ceil(range.lon_max_rad / grid.lon_step_rad - 1e-9) * grid.lon_step_rad;
  }
  s.lat_min_rad = std::max(-kPi / 2, std::floor(range.lat_min_rad / grid.lat_step_rad + 1e-9) * grid.lat_step_rad);
  s.lat_max_rad = std::min(kPi / 2, std::ceil(range.lat_max_rad / grid.lat_step_rad - 1e-9) * grid.lat_step_rad);
  s.roll_min_rad = std::floor(range.roll_min_rad / grid.roll_step_rad + 1e-9) * grid.roll_step_rad;
  s.roll_max_rad = std::ceil(range.roll_max_rad / grid.roll_step_rad - 1e-9) * grid.roll_step_rad;
  const auto [k0, k1] = distance_exponents(range, grid.scale_step);
  s.r_min_m = std::pow(grid.scale_step, static_cast<double>(k0));
  s.r_max_m = std::pow(grid.scale_step, static_cast<double>(k1));
  return s;
}

std::vector<ViewTemplate> generate_views(const segment::ViewRange& range, const core::Mesh& mesh,
                                         const core::PinholeCamera& camera, const ViewGridParams& grid,
                                         render::Renderer& renderer, render::MeshId mesh_id, int threads) {
  const double reach = reach_of(mesh);
  auto [k0, k1] = distance_exponents(range, grid.scale_step);
  // The camera stays outside the model (1.5 reaches from the origin at least).
  const double l = std::log(grid.scale_step);
  k0 = std::max(k0, static_cast<long>(std::ceil(std::log(1.5 * reach) / l)));
  if (k1 < k0) return {};
  // One render per view at the middle distance; its template scaled to the others.
  const double r_mid = std::pow(grid.scale_step, 0.5 * static_cast<double>(k0 + k1));
  const int half_size = std::min(400, static_cast<int>(std::ceil(std::max(camera.fx, camera.fy) * reach /
                                                                 (r_mid - reach) * 1.1)) + 4);
  const int size = 2 * half_size + 1;
  core::PinholeCamera cam = camera;
  cam.cx = cam.cy = half_size;
  cam.width = cam.height = size;
  cam.near_m = std::max(0.01, r_mid - 1.2 * reach);
  cam.far_m = r_mid + 1.2 * reach;

  struct Pending {
    segment::ViewParams view;
    render::RenderResult render;
  };
  std::vector<Pending> pending;
  const std::vector<double> lats = grid_values(range.lat_min_rad, range.lat_max_rad, grid.lat_step_rad, -kPi / 2, kPi / 2);
  const std::vector<double> rolls = grid_values(range.roll_min_rad, range.roll_max_rad, grid.roll_step_rad, -1e9, 1e9);
  const render::Instance instance{.mesh = mesh_id, .T_world_object = core::Pose::Identity(), .label = 1,
                                  .outline = false};
  const render::RenderParams shaded{.background = {0, 0, 0}, .shading = true};
  for (const double lat : lats) {
    for (const double lon : longitudes(range, grid.lon_step_rad)) {
      for (const double roll : rolls) {
        const segment::ViewParams view{.lon_rad = lon, .lat_rad = lat, .roll_rad = roll, .r_m = r_mid};
        const render::View rv{.camera = cam, .T_world_camera = segment::camera_from_view(lon, lat, roll, r_mid)};
        pending.push_back({view, renderer.render(rv, std::span(&instance, 1), shaded)});
      }
    }
  }
  // Templates in parallel (the renderer is single-threaded; the edges are not).
  std::vector<std::vector<ViewTemplate>> per_view(pending.size());
  core::parallel_chunks(pending.size(), threads, [&](std::size_t i) {
    const Pending& pv = pending[i];
    const EdgeTemplate full = make_edge_template(pv.render.color, pv.render.labels, half_size, half_size, grid.templates);
    if (full.features.empty()) return;  // degenerate: too few edges in this view
    // The half level: the same render at half resolution, anchored at half the pixel.
    const core::ImageU8 half_color = half_resolution(pv.render.color);
    core::Image<std::uint32_t> half_labels(size / 2, size / 2, 1);
    for (int v = 0; v < size / 2; ++v) {
      for (int u = 0; u < size / 2; ++u) {
        half_labels.at(u, v) = pv.render.labels.at(2 * u, 2 * v) | pv.render.labels.at(2 * u + 1, 2 * v) |
                               pv.render.labels.at(2 * u, 2 * v + 1) | pv.render.labels.at(2 * u + 1, 2 * v + 1);
      }
    }
    TemplateParams half_params = grid.templates;
    half_params.max_features = std::max(half_params.min_features, grid.templates.max_features / 2);
    const EdgeTemplate half = make_edge_template(half_color, half_labels, half_size / 2.0 - 0.25,
                                                 half_size / 2.0 - 0.25, half_params);
    if (half.features.empty()) return;
    for (long k = k0; k <= k1; ++k) {
      const double r = std::pow(grid.scale_step, static_cast<double>(k));
      const double factor = r_mid / r;
      ViewTemplate t;
      t.view = pv.view;
      t.view.r_m = r;
      t.T_camera_object = segment::camera_from_view(pv.view.lon_rad, pv.view.lat_rad, pv.view.roll_rad, r).inverse();
      t.full = scaled_template(full, factor);
      t.half = scaled_template(half, factor);
      if (static_cast<int>(t.half.features.size()) < grid.templates.min_features / 2) continue;
      per_view[i].push_back(std::move(t));
    }
  });
  std::vector<ViewTemplate> out;
  for (auto& v : per_view) {
    for (auto& t : v) out.push_back(std::move(t));
  }
  return out;
}

ViewSet ViewCache::views_for(int model, const segment::ViewRange& range, const core::PinholeCamera& camera,
                             const ViewGridParams& grid, render::Renderer& renderer, render::MeshId mesh_id,
                             const core::Mesh& mesh, int threads) {
  auto& ranges = models[static_cast<std::size_t>(model)];
  ViewSet set;
  const GeneratedRange* source = nullptr;
  for (const GeneratedRange& g : ranges) {
    if (g.fx == camera.fx && g.fy == camera.fy && g.range.contains(range)) {
      source = &g;
      break;
    }
  }
  if (source == nullptr) {
    GeneratedRange g;
    g.range = snapped_range(range, grid);
    g.fx = camera.fx, g.fy = camera.fy;
    g.templates = std::make_shared<const std::vector<ViewTemplate>>(
        generate_views(g.range, mesh, camera, grid, renderer, mesh_id, threads));
    if (ranges.size() >= kMaxRanges) ranges.erase(ranges.begin());
    ranges.push_back(std::move(g));
    source = &ranges.back();
    set.generated = true;
  }
  set.templates = source->templates;
  // The grid views that the requested range needs: within half a step of it.
  const double r_tol = std::sqrt(grid.scale_step);
  for (std::size_t i = 0; i < set.templates->size(); ++i) {
    const segment::ViewParams& v = (*set.templates)[i].view;
    if (!lon_within(v.lon_rad, range, 0.5 * grid.lon_step_rad + 1e-9)) continue;
    if (!angle_within(v.lat_rad, range.lat_min_rad, range.lat_max_rad, 0.5 * grid.lat_step_rad + 1e-9)) continue;
    if (!angle_within(v.roll_rad, range.roll_min_rad, range.roll_max_rad, 0.5 * grid.roll_step_rad + 1e-9)) continue;
    if (v.r_m < range.r_min_m / r_tol - 1e-9 || v.r_m > range.r_max_m * r_tol + 1e-9) continue;
    set.indices.push_back(static_cast<int>(i));
  }
  return set;
}

std::size_t ViewCache::size() const {
  std::size_t n = 0;
  for (const auto& m : models) {
    for (const GeneratedRange& g : m) n += g.templates->size();
  }
  return n;
}

}  // namespace wsm::recognize
