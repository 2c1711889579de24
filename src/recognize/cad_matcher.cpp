// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/cad_matcher.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "model_samples.h"
#include "pose_refinement.h"
#include "view_templates.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/render/renderer.h"

namespace wsm::recognize {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void check_params(const CadMatchParams& p) {
  const auto require = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok) {
      throw std::invalid_argument(core::format_message("wsm::recognize::CadMatcher", "CadMatchParams::", name, "=",
                                                       value, ": must be ", rule));
    }
  };
  const ViewGridParams& g = p.views;
  require(g.lon_step_rad > 0.01 && g.lon_step_rad <= std::numbers::pi, "views.lon_step_rad", g.lon_step_rad,
          "in (0.01, pi]");
  require(g.lat_step_rad > 0.01 && g.lat_step_rad <= std::numbers::pi, "views.lat_step_rad", g.lat_step_rad,
          "in (0.01, pi]");
  require(g.roll_step_rad > 0.01 && g.roll_step_rad <= std::numbers::pi, "views.roll_step_rad", g.roll_step_rad,
          "in (0.01, pi]");
  require(g.scale_step > 1.01 && g.scale_step < 2, "views.scale_step", g.scale_step, "in (1.01, 2)");
  require(p.spread_px >= 0 && p.spread_px <= 16, "spread_px", p.spread_px, "in [0, 16]");
  require(p.max_candidates >= 1, "max_candidates", p.max_candidates, ">= 1");
  require(p.min_score >= 0 && p.min_score <= 1, "min_score", p.min_score, "in [0, 1]");
  require(p.min_edge_coverage >= 0 && p.min_edge_coverage <= 1, "min_edge_coverage", p.min_edge_coverage,
          "in [0, 1]");
  require(p.min_refined_coverage >= 0 && p.min_refined_coverage <= 1, "min_refined_coverage", p.min_refined_coverage,
          "in [0, 1]");
  require(p.icp_iterations >= 0, "icp_iterations", p.icp_iterations, ">= 0");
  require(p.icp_max_distance_m > 0, "icp_max_distance_m", p.icp_max_distance_m, "> 0");
  require(p.depth_tolerance_m > 0, "depth_tolerance_m", p.depth_tolerance_m, "> 0");
  require(p.min_depth_agreement >= 0 && p.min_depth_agreement <= 1, "min_depth_agreement", p.min_depth_agreement,
          "in [0, 1]");
  require(p.noise_per_m2 >= 0, "noise_per_m2", p.noise_per_m2, ">= 0");
  require(p.max_detections >= 1, "max_detections", p.max_detections, ">= 1");
  require(p.threads >= 0, "threads", p.threads, ">= 0");
}

core::ImageU8 crop(const core::ImageU8& image, const segment::Roi& r) {
  core::ImageU8 out(r.width, r.height, image.channels);
  for (int v = 0; v < r.height; ++v) {
    std::copy_n(&image.at(r.x, r.y + v), static_cast<std::size_t>(r.width * image.channels), &out.at(0, v));
  }
  return out;
}

segment::Roi clip(const segment::Roi& r, int width, int height) {
  const int x0 = std::max(0, r.x), y0 = std::max(0, r.y);
  const int x1 = std::min(width, r.x + r.width), y1 = std::min(height, r.y + r.height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

/// Orientations and response maps of one level of the pyramid over a crop of the image.
struct Level {
  OrientationMap orientations;
  ResponseMaps responses;
};

Level make_level(const core::ImageU8& image, const GradientParams& gradient, int spread) {
  Level l;
  l.orientations = image_orientations(image, gradient);
  l.responses = response_maps(spread_orientations(l.orientations, spread));
  return l;
}

/// The pose of a template matched with its anchor (the object origin) at pixel (u, v): the
/// template's view, whose origin lies on the optical axis, turned onto the ray through the pixel.
core::Pose pose_at(const ViewTemplate& t, const core::PinholeCamera& cam, double u, double v) {
  const Eigen::Vector3d ray = Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0).normalized();
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray);
  core::Pose T = core::Pose::Identity();
  T.linear() = turn.toRotationMatrix() * t.T_camera_object.linear();
  T.translation() = turn * t.T_camera_object.translation();
  return T;
}

/// A template of a view rendered with the object origin on the optical axis, as it appears when
/// the same view is turned onto the ray through pixel (u, v) — the pose that pose_at gives. Off
/// the axis the image is the on-axis one under the homography K·R·K⁻¹ (R: the turn), which
/// stretches objects toward the image corners by up to 1/cos² of the ray's angle (15 % at 23°):
/// without it, templates match off-axis objects at the wrong distance. `level` is the pixel size
/// of the template's level (1 full resolution, 2 half). Orientations follow the edge tangent.
EdgeTemplate warped_to_pixel(const EdgeTemplate& tmpl, const core::PinholeCamera& cam, double u, double v,
                             double level) {
  const Eigen::Vector3d ray = Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0).normalized();
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray).toRotationMatrix();
  const auto warp = [&](double dx, double dy) {  // full-resolution offset from the principal point
    const Eigen::Vector3d d = R * Eigen::Vector3d(dx / cam.fx, dy / cam.fy, 1.0);
    return Eigen::Vector2d(cam.fx * d.x() / d.z() + cam.cx - u, cam.fy * d.y() / d.z() + cam.cy - v);
  };
  constexpr double kBin = std::numbers::pi / kOrientationBins;
  EdgeTemplate out;
  out.features.reserve(tmpl.features.size());
  for (const TemplateFeature& f : tmpl.features) {
    const double theta = f.bin * kBin;  // gradient direction; the edge runs across it
    const double ex = -std::sin(theta), ey = std::cos(theta);
    const Eigen::Vector2d p = warp(f.dx * level, f.dy * level);
    const Eigen::Vector2d q = warp(f.dx * level + 2 * ex, f.dy * level + 2 * ey);
    const Eigen::Vector2d e = q - p;
    double g = std::atan2(-e.x(), e.y());  // the gradient: the tangent turned by −90°
    if (g < 0) g += std::numbers::pi;
    out.add({.dx = static_cast<std::int16_t>(std::lround(p.x() / level)),
             .dy = static_cast<std::int16_t>(std::lround(p.y() / level)),
             .bin = static_cast<std::uint8_t>(std::lround(g / kBin) % kOrientationBins)});
  }
  return out;
}

struct Candidate {
  int view = -1;
  int u = 0, v = 0;  ///< image pixel of the anchor, full resolution
  double score = 0;
};


/// With depth: the distance along the ray from the depth under the model (the template's scale
/// grid leaves up to half a step of error, 5 % of the range), then ICP on the scene points
/// around the model, then the depth check of seed 002 §V (where the scene is seen behind the
/// model's surface, the model cannot be there). False when the detection fails the check.
bool refine_with_depth(const core::Cloud& cloud, const core::PinholeCamera& cam, const ModelSamples& ms,
                       const CadMatchParams& p, CadDetection& d) {
  const std::vector<Eigen::Vector3f>& pts = ms.samples->points;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 600);
  for (int pass = 0; pass < 2; ++pass) {
    const core::Pose& T = d.T_camera_object;
    std::vector<double> diffs;
    for (std::size_t i = 0; i < pts.size(); i += stride) {
      const Eigen::Vector3d x = T * pts[i].cast<double>();
      if (!(x.z() > 0) || (T.linear() * ms.normals[i].cast<double>()).dot(x) >= 0) continue;  // back face
      const long u = std::lround(cam.fx * x.x() / x.z() + cam.cx), v = std::lround(cam.fy * x.y() / x.z() + cam.cy);
      if (u < 0 || v < 0 || u >= static_cast<long>(cloud.width) || v >= static_cast<long>(cloud.height)) continue;
      const Eigen::Vector3f& s = cloud.positions[cloud.index(static_cast<std::size_t>(u), static_cast<std::size_t>(v))];
      if (!s.allFinite()) continue;
      const double diff = s.z() - x.z();
      if (std::fabs(diff) < 0.2 * x.z()) diffs.push_back(diff);
    }
    if (diffs.size() < 20) return false;  // no depth where the model would be
    std::nth_element(diffs.begin(), diffs.begin() + static_cast<long>(diffs.size() / 2), diffs.end());
    const double median = diffs[diffs.size() / 2];
    const Eigen::Vector3d ray = T.translation().normalized();
    d.T_camera_object.translation() += ray * (median / ray.z());
  }
  // A wrong place is usually plain from the depth alone: skip its ICP.
  if (check_depth(cloud, cam, ms, d.T_camera_object, 2 * p.depth_tolerance_m, p.noise_per_m2).fraction() <
      0.8 * p.min_depth_agreement) {
    return false;
  }
  if (p.icp && p.icp_iterations > 0) {
    // Scene points within the model's bounding sphere (grown by the ICP distance), from the
    // pixels its projection can cover.
    const Eigen::Vector3d c = d.T_camera_object * ms.centre;
    const double reach = ms.radius + p.icp_max_distance_m;
    const double radius_px = std::max(cam.fx, cam.fy) * reach / std::max(0.05, c.z() - reach);
    const auto cu = static_cast<long>(std::lround(cam.fx * c.x() / c.z() + cam.cx));
    const auto cv = static_cast<long>(std::lround(cam.fy * c.y() / c.z() + cam.cy));
    const auto rp = static_cast<long>(std::ceil(radius_px));
    std::vector<Eigen::Vector3f> near;
    for (long v = std::max(0L, cv - rp); v <= std::min(static_cast<long>(cloud.height) - 1, cv + rp); ++v) {
      for (long u = std::max(0L, cu - rp); u <= std::min(static_cast<long>(cloud.width) - 1, cu + rp); ++u) {
        const Eigen::Vector3f& s = cloud.positions[cloud.index(static_cast<std::size_t>(u), static_cast<std::size_t>(v))];
        if ((s.cast<double>() - c).squaredNorm() <= reach * reach) near.push_back(s);  // false for NaN
      }
    }
    constexpr std::size_t kMaxPoints = 800;
    if (near.size() > kMaxPoints) {
      std::vector<Eigen::Vector3f> sub;
      const double step = static_cast<double>(near.size()) / kMaxPoints;
      for (std::size_t i = 0; i < kMaxPoints; ++i) sub.push_back(near[static_cast<std::size_t>(static_cast<double>(i) * step)]);
      near = std::move(sub);
    }
    const IcpResult r = icp(near, ms, d.T_camera_object, Eigen::Vector3d::Zero(),
                            {.iterations = p.icp_iterations, .max_distance_m = p.icp_max_distance_m});
    if (r.points >= 10) {
      d.T_camera_object = r.T;
      d.rmse_m = r.rmse;
      d.refined = r.converged;
    }
  }
  const DepthCheck check = check_depth(cloud, cam, ms, d.T_camera_object, p.depth_tolerance_m, p.noise_per_m2);
  d.depth_agreement = check.fraction();
  return check.consistent >= 20 && d.depth_agreement >= p.min_depth_agreement;
}

}  // namespace

struct CadMatcher::Impl {
  CadMatchParams params;
  std::vector<core::Mesh> meshes;
  std::vector<ModelSamples> samples;
  render::Renderer renderer;
  std::vector<render::MeshId> mesh_ids;
  ViewCache cache;
  std::vector<int> lon_periods;  ///< per model, its symmetry about +z in longitude cells
};

CadMatcher::CadMatcher(std::vector<core::Mesh> models, const CadMatchParams& params) : impl_(std::make_unique<Impl>()) {
  check_params(params);
  impl_->params = params;
  for (const core::Mesh& m : models) {
    if (m.empty() || m.triangles.empty()) {
      throw std::invalid_argument("[wsm::recognize::CadMatcher] a model mesh is empty (no triangles)");
    }
    m.check_consistent("wsm::recognize::CadMatcher");
    impl_->samples.push_back(sample_model(m));
    impl_->lon_periods.push_back(recognize::longitude_period(m, params.views));
    // Rendered in one plain colour: the templates hold the model's shape (silhouette and
    // creases under the camera's light), not its print, which textureless objects lack.
    core::Mesh plain;
    plain.vertices = m.vertices;
    plain.triangles = m.triangles;
    plain.colors.assign(m.vertices.size(), core::Rgb8{230, 230, 230});
    plain.compute_vertex_normals();
    impl_->mesh_ids.push_back(impl_->renderer.add_mesh(plain));
  }
  impl_->meshes = std::move(models);
  impl_->cache = ViewCache(impl_->meshes.size());
}

CadMatcher::~CadMatcher() = default;
CadMatcher::CadMatcher(CadMatcher&&) noexcept = default;
CadMatcher& CadMatcher::operator=(CadMatcher&&) noexcept = default;

std::size_t CadMatcher::model_count() const { return impl_->meshes.size(); }
int CadMatcher::longitude_period(int model) const { return impl_->lon_periods.at(static_cast<std::size_t>(model)); }
const CadMatchParams& CadMatcher::params() const { return impl_->params; }
std::size_t CadMatcher::cached_views() const { return impl_->cache.size(); }
void CadMatcher::clear_cache() { impl_->cache.clear(); }

CadResult CadMatcher::detect(const CadScene& scene, int model, std::span<const CadSearch> searches) {
  const CadMatchParams& p = impl_->params;
  if (model < 0 || model >= static_cast<int>(impl_->meshes.size())) {
    throw std::invalid_argument(core::format_message("wsm::recognize::CadMatcher::detect", "model ", model,
                                                     " outside the ", impl_->meshes.size(), " models"));
  }
  if (scene.image == nullptr || scene.image->empty()) {
    throw std::invalid_argument("[wsm::recognize::CadMatcher::detect] no image to search");
  }
  scene.camera.validate("wsm::recognize::CadMatcher::detect");
  const core::ImageU8& image = *scene.image;
  if (image.width != scene.camera.width || image.height != scene.camera.height) {
    throw std::invalid_argument(core::format_message("wsm::recognize::CadMatcher::detect", "image ", image.width, "x",
                                                     image.height, " differs from the camera's ", scene.camera.width,
                                                     "x", scene.camera.height));
  }
  std::optional<core::Cloud> cloud;
  if (scene.depth != nullptr) {
    if (scene.depth->width != image.width || scene.depth->height != image.height) {
      throw std::invalid_argument(core::format_message("wsm::recognize::CadMatcher::detect", "depth ",
                                                       scene.depth->width, "x", scene.depth->height,
                                                       " differs from the image's ", image.width, "x", image.height));
    }
    cloud = core::cloud_from_depth(*scene.depth, scene.camera);
  }
  for (const CadSearch& s : searches) {
    if (!s.views.valid()) {
      throw std::invalid_argument("[wsm::recognize::CadMatcher::detect] a search's view range is invalid "
                                  "(min > max, a distance <= 0 or a non-finite bound)");
    }
  }
  CadResult result;
  const ModelSamples& ms = impl_->samples[static_cast<std::size_t>(model)];
  int usable_searches = 0;
  for (std::size_t si = 0; si < searches.size(); ++si) {
    const CadSearch& search = searches[si];
    const segment::Roi roi = clip(search.roi.empty() ? segment::Roi{0, 0, image.width, image.height} : search.roi,
                                  image.width, image.height);
    if (roi.empty()) continue;
    // Views: base renders from the cache where an earlier search generated them (seed 003 §V-A).
    auto t0 = Clock::now();
    ViewCacheStats stats;
    const std::vector<ViewTemplate> views =
        impl_->cache.views_for(model, search.views, scene.camera, p.views, impl_->renderer,
                               impl_->mesh_ids[static_cast<std::size_t>(model)],
                               impl_->meshes[static_cast<std::size_t>(model)],
                               impl_->lon_periods[static_cast<std::size_t>(model)], p.threads, stats);
    result.timing.generation_ms += ms_since(t0);
    result.timing.views_generated += stats.rendered;
    result.timing.views_reused += stats.reused;
    if (views.empty()) continue;
    ++usable_searches;

    t0 = Clock::now();
    // The crop that holds every template anchored anywhere in the RoI.
    int reach = 0;
    // Templates as they appear at the RoI's centre (the warp changes little across one RoI;
    // each candidate is warped to its own pixel at full resolution below).
    const double centre_u = roi.x + 0.5 * (roi.width - 1), centre_v = roi.y + 0.5 * (roi.height - 1);
    std::vector<EdgeTemplate> coarse_templates(views.size());
    core::parallel_chunks((views.size() + 63) / 64, p.threads, [&](std::size_t chunk) {
      for (std::size_t i = chunk * 64; i < std::min(views.size(), (chunk + 1) * 64); ++i) {
        coarse_templates[i] = warped_to_pixel(views[i].half, scene.camera, centre_u, centre_v, 2.0);
      }
    });
    for (const ViewTemplate& v : views) {
      const EdgeTemplate& t = v.full;
      reach = std::max({reach, -t.min_dx, t.max_dx, -t.min_dy, t.max_dy});
    }
    reach += p.spread_px + 2;
    const segment::Roi area = clip({roi.x - reach, roi.y - reach, roi.width + 2 * reach, roi.height + 2 * reach},
                                   image.width, image.height);
    // Even offsets, so that the half level's pixels line up with the full level's.
    const segment::Roi box = clip({area.x - area.x % 2, area.y - area.y % 2, area.width + area.x % 2 + 1,
                                   area.height + area.y % 2 + 1}, image.width, image.height);
    const core::ImageU8 full_image = crop(image, box);
    const Level full = make_level(full_image, p.views.templates.gradient, p.spread_px);
    const Level half = make_level(half_resolution(full_image), p.views.templates.gradient, std::max(1, p.spread_px / 2));

    MatchParams coarse = p.coarse;
    coarse.threads = p.threads;
    const segment::Roi half_roi{(roi.x - box.x) / 2, (roi.y - box.y) / 2, (roi.width + 1) / 2, (roi.height + 1) / 2};
    std::vector<TemplateMatch> matches = match_templates(half.responses, coarse_templates, half_roi, coarse);
    result.timing.templates_searched += static_cast<int>(coarse_templates.size());
    const auto budget = static_cast<std::size_t>(
        p.max_candidates * std::max(1.0, static_cast<double>(roi.width) * roi.height / 1e4));
    if (matches.size() > budget) matches.resize(budget);
    // Full resolution: the best anchor within ±4 px of the coarse one (its anchors are 4 full
    // pixels apart).
    std::vector<Candidate> candidates(matches.size());
    core::parallel_chunks(matches.size(), p.threads, [&](std::size_t k) {
      const TemplateMatch& m = matches[k];
      const int view = m.template_index;
      const EdgeTemplate t = warped_to_pixel(views[static_cast<std::size_t>(view)].full, scene.camera,
                                             2 * m.u + box.x, 2 * m.v + box.y, 1.0);
      Candidate best{.view = view, .u = 0, .v = 0, .score = -1};
      for (int dv = -4; dv <= 4; ++dv) {
        for (int du = -4; du <= 4; ++du) {
          const int u = 2 * m.u + du, v = 2 * m.v + dv;
          const double s = template_score(full.responses, t, u, v);
          if (s > best.score) best = {.view = view, .u = u + box.x, .v = v + box.y, .score = s};
        }
      }
      candidates[k] = best;
    });
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    result.timing.candidates += static_cast<int>(candidates.size());
    result.timing.search_ms += ms_since(t0);

    // Verification, best first; a candidate at an accepted detection's place is the same object,
    // and a place that failed kMaxTries times is not tried again with further views (each try
    // costs an ICP and a render).
    t0 = Clock::now();
    std::vector<CadDetection> found;
    const double same_place_px = std::max(4.0, p.coarse.min_distance_px * 2);
    constexpr int kMaxTries = 3;
    struct Place {
      int u, v, tries;
    };
    std::vector<Place> tried;
    for (const Candidate& c : candidates) {
      if (c.score < p.min_score) break;
      const bool taken = std::any_of(found.begin(), found.end(), [&](const CadDetection& d) {
        return std::hypot(d.u - c.u, d.v - c.v) < same_place_px;
      });
      if (taken) continue;
      auto place = std::find_if(tried.begin(), tried.end(), [&](const Place& q) {
        return std::hypot(q.u - c.u, q.v - c.v) < same_place_px;
      });
      if (place == tried.end()) {
        tried.push_back({c.u, c.v, 0});
        place = tried.end() - 1;
      }
      if (place->tries >= kMaxTries) continue;
      ++place->tries;
      const ViewTemplate& t = views[static_cast<std::size_t>(c.view)];
      CadDetection d;
      d.model_index = model;
      d.search_index = static_cast<int>(si);
      d.view = t.view;
      d.u = c.u, d.v = c.v;
      d.score = c.score;
      // Within 2 px: the nearest grid view is up to half a step (5°) off the object's.
      d.edge_coverage =
          edge_coverage(full.orientations, warped_to_pixel(t.full, scene.camera, c.u, c.v, 1.0), c.u - box.x, c.v - box.y, 2);
      if (d.edge_coverage < p.min_edge_coverage) continue;
      d.T_camera_object = pose_at(t, scene.camera, c.u, c.v);
      if (cloud) {
        if (!refine_with_depth(*cloud, scene.camera, ms, p, d)) continue;
        // Depth fixed the distance, and with it the size the model must have in the image (a
        // smaller model of the same shape nearer the camera matched the silhouette, but not at
        // the measured depth), and ICP the turn between grid views (10° of yaw moves a box's
        // edges by several pixels). Render the model at the refined pose and score its edges
        // there, exactly.
        const ModelRender mr = render_model(impl_->renderer, impl_->mesh_ids[static_cast<std::size_t>(model)],
                                            impl_->meshes[static_cast<std::size_t>(model)], scene.camera,
                                            d.T_camera_object, true);
        if (!mr.ok) continue;
        const EdgeTemplate at_pose =
            make_edge_template(mr.image.color, mr.image.labels, mr.anchor.x(), mr.anchor.y(), p.views.templates);
        if (at_pose.features.empty()) continue;
        // The origin's image pixel: the render's anchor plus the render's offset in the image.
        const auto origin_px = scene.camera.project(d.T_camera_object.translation());
        if (!origin_px) continue;
        const int pu = static_cast<int>(std::lround(origin_px->x())) - box.x;
        const int pv = static_cast<int>(std::lround(origin_px->y())) - box.y;
        d.score = template_score(full.responses, at_pose, pu, pv);
        d.edge_coverage = edge_coverage(full.orientations, at_pose, pu, pv, 1);
        if (d.score < p.min_score || d.edge_coverage < p.min_refined_coverage) continue;
      }
      found.push_back(d);
      if (static_cast<int>(found.size()) >= p.max_detections) break;
    }
    result.timing.verify_ms += ms_since(t0);
    result.detections.insert(result.detections.end(), found.begin(), found.end());
  }
  const auto rank = [](const CadDetection& d) {
    return d.score * d.edge_coverage * (d.depth_agreement >= 0 ? d.depth_agreement : 1.0);
  };
  std::stable_sort(result.detections.begin(), result.detections.end(),
                   [&](const CadDetection& a, const CadDetection& b) { return rank(a) > rank(b); });
  if (!result.detections.empty()) {
    result.status = core::StatusCode::ok;
  } else {
    result.status = usable_searches == 0 ? core::StatusCode::too_few_points : core::StatusCode::not_found;
  }
  return result;
}

}  // namespace wsm::recognize
