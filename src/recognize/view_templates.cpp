// SPDX-License-Identifier: BSD-3-Clause
#include "view_templates.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "model_samples.h"
#include "wsm/core/parallel.h"

namespace wsm::recognize {
namespace {

constexpr double kPi = std::numbers::pi;

/// Grid indices k (value k · step) whose cells cover [lo, hi]: every value of the range lies
/// within half a step of a grid value.
std::vector<long> covering(double lo, double hi, double step) {
  std::vector<long> out;
  for (long k = std::lround(lo / step); k <= std::lround(hi / step); ++k) out.push_back(k);
  return out;
}

/// The longitude grid: n cells dividing the circle evenly, near the requested step.
int longitude_cells(double step) { return std::max(1, static_cast<int>(std::lround(2 * kPi / step))); }

/// The longest distance from the object origin to a vertex: the model's image lies within the
/// projection of a sphere of this radius about the origin.
double reach_of(const core::Mesh& mesh) {
  double r = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) r = std::max(r, static_cast<double>(v.norm()));
  return r;
}

/// The octave of base renders for distance r: the nearest kOctaveRatio^o that keeps the camera
/// 1.5 reaches from the origin.
int octave_of(double r, double reach) {
  const double l = std::log(kOctaveRatio);
  auto o = static_cast<int>(std::lround(std::log(r) / l));
  while (std::pow(kOctaveRatio, o) < 1.5 * reach) ++o;
  return o;
}

}  // namespace

ModelRender render_model(render::Renderer& renderer, render::MeshId mesh_id, const core::Mesh& mesh,
                         const core::PinholeCamera& camera, const core::Pose& T_camera_object, bool clip) {
  ModelRender out;
  const core::Bounds3 bounds = mesh.bounds();
  double u0 = 1e18, u1 = -1e18, v0 = 1e18, v1 = -1e18, z_min = 1e18, z_max = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? bounds.max.x() : bounds.min.x(), (c & 2) ? bounds.max.y() : bounds.min.y(),
                                 (c & 4) ? bounds.max.z() : bounds.min.z());
    const Eigen::Vector3d x = T_camera_object * corner;
    if (!(x.z() > 0.01)) return out;
    const double u = camera.fx * x.x() / x.z() + camera.cx, v = camera.fy * x.y() / x.z() + camera.cy;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    z_min = std::min(z_min, x.z()), z_max = std::max(z_max, x.z());
  }
  const Eigen::Vector3d o = T_camera_object.translation();
  if (!(o.z() > 0)) return out;
  // The silhouette's gradients reach a pixel or two outside it.
  constexpr int kMargin = 4, kMaxSide = 1200;
  int x0 = static_cast<int>(std::floor(u0)) - kMargin, x1 = static_cast<int>(std::ceil(u1)) + kMargin;
  int y0 = static_cast<int>(std::floor(v0)) - kMargin, y1 = static_cast<int>(std::ceil(v1)) + kMargin;
  if (clip) {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, camera.width - 1), y1 = std::min(y1, camera.height - 1);
  }
  if (x1 <= x0 || y1 <= y0 || x1 - x0 > kMaxSide || y1 - y0 > kMaxSide) return out;
  core::PinholeCamera cam = camera;
  cam.cx -= x0, cam.cy -= y0;
  cam.width = x1 - x0 + 1, cam.height = y1 - y0 + 1;
  cam.near_m = std::max(0.01, 0.9 * z_min), cam.far_m = 1.1 * z_max + 0.01;
  const render::Instance instance{.mesh = mesh_id, .T_world_object = core::Pose::Identity(), .label = 1,
                                  .outline = false};
  out.image = renderer.render({.camera = cam, .T_world_camera = T_camera_object.inverse()}, std::span(&instance, 1),
                              {.background = {0, 0, 0}, .shading = true});
  out.anchor = {camera.fx * o.x() / o.z() + cam.cx, camera.fy * o.y() / o.z() + cam.cy};
  out.ok = true;
  return out;
}

int longitude_period(const core::Mesh& mesh, const ViewGridParams& grid) {
  const int n = longitude_cells(grid.lon_step_rad);
  // Dense samples (a few millimetres apart on household objects), so that a 10° turn of a
  // box's corners or a mug's handle stands out against the sampling's own spacing.
  const ModelSamples samples = sample_model(mesh, 20000);
  const std::vector<Eigen::Vector3f>& pts = samples.samples->points;
  if (pts.size() < 20) return n;
  // Half the samples against the other half: the distances a symmetric turn gives, since the
  // turned samples land between the unturned ones as samples of the same surface do.
  SamplePoints others;
  std::vector<Eigen::Vector3f> probe;
  for (std::size_t i = 0; i < pts.size(); ++i) (i % 2 == 0 ? probe : others.points).push_back(pts[i]);
  SampleTree tree(3, others, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  // The 99th percentile: a mug's handle is a few percent of its surface.
  const auto p99 = [&](const Eigen::Matrix3f& R) {
    std::vector<float> d(probe.size());
    for (std::size_t i = 0; i < probe.size(); ++i) {
      const Eigen::Vector3f x = R * probe[i];
      std::uint32_t k = 0;
      float d2 = 0;
      nanoflann::KNNResultSet<float, std::uint32_t> rs(1);
      rs.init(&k, &d2);
      tree.findNeighbors(rs, x.data(), nanoflann::SearchParams(8));
      d[i] = std::sqrt(d2);
    }
    const std::size_t q = d.size() * 99 / 100;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(q), d.end());
    return d[q];
  };
  const float baseline = p99(Eigen::Matrix3f::Identity());
  for (int k = 1; k < n; ++k) {
    if (n % k != 0) continue;  // the period divides the circle of cells
    const Eigen::Matrix3f R =
        Eigen::AngleAxisf(static_cast<float>(2 * kPi * k / n), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    if (p99(R) <= 1.5f * baseline + 0.001f) return k;
  }
  return n;
}

std::vector<ViewTemplate> ViewCache::views_for(int model, const segment::ViewRange& range,
                                               const core::PinholeCamera& camera, const ViewGridParams& grid,
                                               render::Renderer& renderer, render::MeshId mesh_id,
                                               const core::Mesh& mesh, int lon_period, int threads,
                                               ViewCacheStats& stats) {
  ModelViews& mv = models_[static_cast<std::size_t>(model)];
  if (mv.fx != camera.fx || mv.fy != camera.fy) {  // templates are in pixels of one focal length
    mv.views.clear();
    mv.fx = camera.fx, mv.fy = camera.fy;
  }
  const double reach = reach_of(mesh);
  // The grid of the range.
  const int lon_n = longitude_cells(grid.lon_step_rad);
  const double lon_step = 2 * kPi / lon_n;
  // A model that turns into itself about +z every `period` cells looks the same from longitude
  // k and k + period: only the first period is rendered and searched.
  const int period = std::clamp(lon_period, 1, lon_n);
  std::set<int> lon_set;
  if (range.lon_max_rad - range.lon_min_rad >= 2 * kPi - 0.5 * lon_step) {
    for (int k = 0; k < lon_n; ++k) lon_set.insert(k % period);
  } else {
    for (const long k : covering(range.lon_min_rad, range.lon_max_rad, lon_step)) {
      lon_set.insert(static_cast<int>(((k % lon_n) + lon_n) % lon_n) % period);
    }
  }
  const std::vector<int> lons(lon_set.begin(), lon_set.end());
  std::vector<long> lats;
  const auto lat_limit = static_cast<long>(std::floor(kPi / 2 / grid.lat_step_rad + 1e-9));
  for (const long k : covering(range.lat_min_rad, range.lat_max_rad, grid.lat_step_rad)) {
    if (std::abs(k) <= lat_limit) lats.push_back(k);
  }
  std::vector<double> rolls;
  if (range.roll_max_rad - range.roll_min_rad >= 2 * kPi - 0.5 * grid.roll_step_rad) {
    const int n = longitude_cells(grid.roll_step_rad);
    for (int k = 0; k < n; ++k) rolls.push_back(-kPi + 2 * kPi * k / n);
  } else {
    for (const long k : covering(range.roll_min_rad, range.roll_max_rad, grid.roll_step_rad)) {
      rolls.push_back(static_cast<double>(k) * grid.roll_step_rad);
    }
  }
  std::vector<double> distances;
  const double ls = std::log(grid.scale_step);
  for (long k = std::lround(std::log(range.r_min_m) / ls); k <= std::lround(std::log(range.r_max_m) / ls); ++k) {
    const double r = std::pow(grid.scale_step, static_cast<double>(k));
    if (r >= 1.5 * reach) distances.push_back(r);
  }

  // The base views this range needs that are not rendered yet.
  std::set<Key> needed;
  for (const long lat : lats) {
    for (const int lon : lons) {
      for (const double r : distances) needed.insert({static_cast<int>(lat), lon, octave_of(r, reach)});
    }
  }
  std::vector<Key> missing;
  for (const Key& k : needed) {
    if (mv.views.count(k) == 0) missing.push_back(k);
  }
  stats.rendered += static_cast<int>(missing.size());
  stats.reused += static_cast<int>(needed.size() - missing.size());
  if (!missing.empty()) {
    // Render one after another (one GL context), make the templates in parallel.
    // The camera with the object origin on its axis at pixel (0, 0); the render covers the
    // model's box around it.
    core::PinholeCamera axis_camera = camera;
    axis_camera.cx = axis_camera.cy = 0;
    std::vector<ModelRender> renders(missing.size());
    for (std::size_t i = 0; i < missing.size(); ++i) {
      const auto [lat_k, lon_k, octave] = missing[i];
      const double r = std::pow(kOctaveRatio, octave);
      const core::Pose T_object_camera =
          segment::camera_from_view(lon_k * lon_step, lat_k * grid.lat_step_rad, 0.0, r);
      renders[i] = render_model(renderer, mesh_id, mesh, axis_camera, T_object_camera.inverse(), false);
    }
    std::vector<Base> bases(missing.size());
    core::parallel_chunks(missing.size(), threads, [&](std::size_t i) {
      if (!renders[i].ok) return;  // too close to render whole: degenerate
      const Eigen::Vector2d a = renders[i].anchor;
      const render::RenderResult& rr = renders[i].image;
      bases[i].full = make_edge_template(rr.color, rr.labels, a.x(), a.y(), grid.templates);
      if (bases[i].full.features.empty()) return;  // degenerate: too few edges from here
      // The half level: the same render at half resolution; full pixel x is half pixel (x − 0.5) / 2.
      const core::ImageU8 half_color = half_resolution(rr.color);
      core::Image<std::uint32_t> half_labels(half_color.width, half_color.height, 1);
      for (int v = 0; v < half_labels.height; ++v) {
        for (int u = 0; u < half_labels.width; ++u) {
          half_labels.at(u, v) = rr.labels.at(2 * u, 2 * v) | rr.labels.at(2 * u + 1, 2 * v) |
                                 rr.labels.at(2 * u, 2 * v + 1) | rr.labels.at(2 * u + 1, 2 * v + 1);
        }
      }
      TemplateParams half_params = grid.templates;
      half_params.max_features = std::max(half_params.min_features, grid.templates.max_features / 2);
      bases[i].half = make_edge_template(half_color, half_labels, (a.x() - 0.5) / 2, (a.y() - 0.5) / 2, half_params);
      if (bases[i].half.features.empty()) bases[i].full = {};
    });
    for (std::size_t i = 0; i < missing.size(); ++i) mv.views[missing[i]] = std::move(bases[i]);
  }

  // Every view of the range: a base view turned by the roll and scaled to the distance.
  std::vector<ViewTemplate> out;
  for (const long lat_k : lats) {
    for (const int lon_k : lons) {
      for (const double r : distances) {
        const int octave = octave_of(r, reach);
        const Base& base = mv.views.at({static_cast<int>(lat_k), lon_k, octave});
        if (base.full.features.empty()) continue;
        const double factor = std::pow(kOctaveRatio, octave) / r;
        for (const double roll : rolls) {
          ViewTemplate t;
          t.view = {.lon_rad = lon_k * lon_step, .lat_rad = static_cast<double>(lat_k) * grid.lat_step_rad, .roll_rad = roll, .r_m = r};
          t.T_camera_object = segment::camera_from_view(t.view.lon_rad, t.view.lat_rad, roll, r).inverse();
          // Rolling the camera by γ turns the image by −γ about the principal point.
          t.full = transformed_template(base.full, -roll, factor);
          t.half = transformed_template(base.half, -roll, factor);
          if (static_cast<int>(t.half.features.size()) < std::max(4, grid.templates.min_features / 2)) continue;
          out.push_back(std::move(t));
        }
      }
    }
  }
  return out;
}

std::size_t ViewCache::size() const {
  std::size_t n = 0;
  for (const ModelViews& m : models_) n += m.views.size();
  return n;
}

void ViewCache::clear() {
  for (ModelViews& m : models_) m.views.clear();
}

}  // namespace wsm::recognize
