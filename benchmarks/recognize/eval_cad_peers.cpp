// SPDX-License-Identifier: BSD-3-Clause
// CAD matching of textureless objects side by side with OpenCV's peers (seed 003 §IV-B), on the
// same simulated textureless tables with known poses (tests/support/cad_eval.h):
//  - LINE and LINEMOD (cv::linemod; Hinterstoisser et al., PAMI 2012): templates of colour
//    gradients (and depth normals) rendered from the CAD models with wsm's renderer;
//  - point pair features (cv::ppf_match_3d; Drost et al., CVPR 2010) on the depth cloud of the
//    table's clusters, with and without OpenCV's ICP;
//  - wsm's CadRecognizer on the same views.
// Prints one table: detection rate, false positives, median errors, median time per image and
// training time. Not a Google Benchmark (prints the table).
//   eval_cad_peers [--scenes N] [--lon-step DEG] [--lat-step DEG] [--distances D1,D2,..]
//                  [--ppf-sampling REL] [--no-linemod] [--no-ppf] [--no-wsm]
// Defaults: 6 scenes (seeds 1-6); templates from latitudes 20-70 deg and every longitude in
// 10 deg steps at 0.6, 0.8 and 1.0 m; PPF relativeSamplingStep 0.04.
// WSM_DEBUG=1 also prints each peer's pose per model (linemod's best match, PPF's chosen poses)
// next to the true positions.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/linemod.hpp>
#include <opencv2/surface_matching.hpp>
#include <opencv2/surface_matching/ppf_helpers.hpp>

#include "support/cad_eval.h"

using namespace wsm;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr double kDeg = std::numbers::pi / 180;

// The view of test_cad_matcher.cpp: the scene's target from `distance`, 0.75 rad up, azimuth by seed.
core::Pose view_of(const sim::Scene& scene, std::uint64_t seed, double distance) {
  const Eigen::Vector3d t = scene.target().T_world_object.translation();
  const double az = -1.5708 + 0.6 * (static_cast<double>(seed % 5) - 2) / 2;
  return sim::views_around(t, 1, distance, 0.75, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

// ---------------------------------------------------------------------------------------------
// Images to OpenCV.

cv::Mat to_mat_rgb(const core::ImageU8& im) {
  cv::Mat out(im.height, im.width, CV_8UC3);
  std::memcpy(out.data, im.data.data(), im.data.size());
  return out;
}

// Depth in millimetres (CV_16U, 0 = none), what linemod's DepthNormal modality reads.
cv::Mat to_depth_mm(const core::ImageF32& d) {
  cv::Mat out(d.height, d.width, CV_16U, cv::Scalar(0));
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) {
      const float z = d.at(u, v);
      if (std::isfinite(z) && z > 0) out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min(65535.0f, std::round(z * 1000)));
    }
  }
  return out;
}

// Distance from the camera centre of the point at depth z through pixel (u, v).
double range_of(const core::PinholeCamera& cam, double u, double v, double z) {
  return z * std::sqrt(1 + std::pow((u - cam.cx) / cam.fx, 2) + std::pow((v - cam.cy) / cam.fy, 2));
}

// ---------------------------------------------------------------------------------------------
// LINE / LINEMOD.

// One training view: a template of the model seen with its origin on the optical axis.
struct TemplateView {
  core::Pose T_camera_object = core::Pose::Identity();
  Eigen::Vector2d anchor_px = Eigen::Vector2d::Zero();  ///< origin's pixel minus the template box's top-left
  std::vector<Eigen::Vector2i> depth_px;                ///< mask-interior samples, relative to the box's top-left
  std::vector<double> range_m;                          ///< their ranges in the training render
};

struct LinemodPeer {
  std::string name;
  bool depth = false;  ///< LINEMOD (gradients + depth normals) rather than LINE
  cv::Ptr<cv::linemod::Detector> detector;
  std::map<std::string, std::vector<TemplateView>> views;  ///< per class (model name), by template id
  double add_s = 0;
  int templates = 0, failed = 0;
};

struct TrainViews {
  double lat_min_deg = 20, lat_max_deg = 70, lat_step_deg = 10, lon_step_deg = 10;
  std::vector<double> distances_m{0.6, 0.8, 1.0};
};

// The training camera: the scene camera's focal length, tall enough for the tallest box seen
// from 0.6 m with its bottom centre on the axis (the object lies above the principal point).
const core::PinholeCamera kTrainCamera{525, 525, 319.5, 439.5, 640, 640, 0.1, 10.0};

// Renders every model over the views and adds a template per view to each peer. Returns the
// rendering time (shared by the peers) in seconds; `clipped` counts views touching the border.
double train_linemod(const std::vector<sim::ObjectModel>& models, const TrainViews& tv, std::vector<LinemodPeer*> peers,
                     int& views_per_model, int& clipped) {
  render::Renderer renderer;
  double render_s = 0;
  clipped = 0;
  views_per_model = 0;
  const cv::Mat erode_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7));
  for (const sim::ObjectModel& m : models) {
    const render::MeshId id = renderer.add_mesh(m.mesh);
    const render::Instance inst{.mesh = id, .T_world_object = core::Pose::Identity(), .label = 1, .outline = false};
    int views = 0;
    for (const double d : tv.distances_m) {
      for (double lat = tv.lat_min_deg; lat <= tv.lat_max_deg + 1e-9; lat += tv.lat_step_deg) {
        for (double lon = 0; lon < 360 - 1e-9; lon += tv.lon_step_deg) {
          ++views;
          const Eigen::Vector3d eye = d * Eigen::Vector3d(std::cos(lat * kDeg) * std::cos(lon * kDeg),
                                                          std::cos(lat * kDeg) * std::sin(lon * kDeg), std::sin(lat * kDeg));
          const core::Pose T_object_camera = core::look_at(eye, Eigen::Vector3d::Zero());
          auto t0 = Clock::now();
          const render::RenderResult rr = renderer.render({.camera = kTrainCamera, .T_world_camera = T_object_camera},
                                                          std::span(&inst, 1), {.background = {0, 0, 0}, .shading = true});
          render_s += ms_since(t0) / 1e3;
          // The label mask, its box, and a crop of it with a margin (linemod reads the whole
          // source image; the object's box is all that it keeps).
          cv::Mat mask(rr.labels.height, rr.labels.width, CV_8U, cv::Scalar(0));
          for (int v = 0; v < rr.labels.height; ++v) {
            for (int u = 0; u < rr.labels.width; ++u) mask.at<std::uint8_t>(v, u) = rr.labels.at(u, v) ? 255 : 0;
          }
          const cv::Rect box = cv::boundingRect(mask);
          if (box.empty()) continue;
          if (box.x == 0 || box.y == 0 || box.br().x == mask.cols || box.br().y == mask.rows) ++clipped;
          const int margin = 16;
          const cv::Rect crop = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
                                cv::Rect(0, 0, mask.cols, mask.rows);
          const cv::Mat color = to_mat_rgb(rr.color)(crop).clone();
          const cv::Mat depth = to_depth_mm(rr.depth)(crop).clone();
          const cv::Mat crop_mask = mask(crop).clone();
          cv::Mat interior;
          cv::erode(crop_mask, interior, erode_kernel);
          const int area = cv::countNonZero(interior);
          const int stride = std::max(2, static_cast<int>(std::ceil(std::sqrt(area / 128.0))));
          for (LinemodPeer* p : peers) {
            std::vector<cv::Mat> sources{color};
            if (p->depth) sources.push_back(depth);
            cv::Rect bb;
            t0 = Clock::now();
            const int tid = p->detector->addTemplate(sources, m.name, crop_mask, &bb);
            p->add_s += ms_since(t0) / 1e3;
            if (tid < 0) {
              ++p->failed;
              continue;
            }
            std::vector<TemplateView>& list = p->views[m.name];
            if (static_cast<std::size_t>(tid) != list.size()) throw std::logic_error("linemod template ids not consecutive");
            TemplateView tv_out;
            tv_out.T_camera_object = T_object_camera.inverse();
            tv_out.anchor_px = Eigen::Vector2d(kTrainCamera.cx - crop.x - bb.x, kTrainCamera.cy - crop.y - bb.y);
            for (int y = 0; y < interior.rows; y += stride) {
              for (int x = 0; x < interior.cols; x += stride) {
                if (!interior.at<std::uint8_t>(y, x)) continue;
                const float z = rr.depth.at(x + crop.x, y + crop.y);
                if (!std::isfinite(z)) continue;
                tv_out.depth_px.emplace_back(x - bb.x, y - bb.y);
                tv_out.range_m.push_back(range_of(kTrainCamera, x + crop.x, y + crop.y, z));
              }
            }
            list.push_back(std::move(tv_out));
            ++p->templates;
          }
        }
      }
    }
    views_per_model = views;
  }
  return render_s;
}

// A linemod match as a pose: the template's pose turned onto the ray through the matched anchor
// pixel (the smallest rotation taking the optical axis onto it, so the object is seen from the
// same direction as in training), at the template's distance or, with depth, at the template's
// distance plus the median difference of the scene's and the training render's ranges over the
// template's mask-interior samples (a rotation about the camera centre keeps ranges).
struct LinemodPose {
  core::Pose template_distance = core::Pose::Identity();
  core::Pose scene_distance = core::Pose::Identity();
  bool has_scene_distance = false;
};

LinemodPose linemod_pose(const TemplateView& tv, const cv::linemod::Match& m, const core::PinholeCamera& cam,
                         const core::ImageF32& depth) {
  const Eigen::Vector2d anchor = Eigen::Vector2d(m.x, m.y) + tv.anchor_px;
  const Eigen::Vector3d ray = cam.back_project(anchor.x(), anchor.y(), 1.0).normalized();
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray).toRotationMatrix();
  const double d_t = tv.T_camera_object.translation().norm();
  LinemodPose out;
  out.template_distance.linear() = R * tv.T_camera_object.linear();
  out.template_distance.translation() = d_t * ray;
  std::vector<double> diff;
  for (std::size_t i = 0; i < tv.depth_px.size(); ++i) {
    const int u = m.x + tv.depth_px[i].x(), v = m.y + tv.depth_px[i].y();
    if (u < 0 || v < 0 || u >= depth.width || v >= depth.height) continue;
    const float z = depth.at(u, v);
    if (!std::isfinite(z)) continue;
    diff.push_back(range_of(cam, u, v, z) - tv.range_m[i]);
  }
  out.scene_distance = out.template_distance;
  if (!diff.empty()) {
    out.scene_distance.translation() = (d_t + test::median_of(diff)) * ray;
    out.has_scene_distance = true;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Point pair features.

struct PpfModel {
  std::unique_ptr<cv::ppf_match_3d::PPF3DDetector> detector;
  cv::Mat cloud;  ///< N×6 (x y z nx ny nz), object frame, metres
  double diameter_m = 0, step_m = 0;
};

// Points spread over the mesh's surface by area, with the triangles' outward normals.
cv::Mat sample_mesh(const core::Mesh& mesh, int n, std::uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  cv::Mat out(n, 6, CV_32F);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), uni(rng) * total) -
                                                   cumulative.begin());
    const auto& t = mesh.triangles[std::min(k, mesh.triangles.size() - 1)];
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    double r1 = uni(rng), r2 = uni(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Eigen::Vector3d p = a + r1 * (b - a) + r2 * (c - a);
    const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
    float* row = out.ptr<float>(i);
    for (int j = 0; j < 3; ++j) {
      row[j] = static_cast<float>(p[j]);
      row[3 + j] = static_cast<float>(nrm[j]);
    }
  }
  return out;
}

// Averages points and normals per cube of `step_m` (the model's sampling distance): the scene
// sampled like the model, the same in every direction.
cv::Mat voxel_sample(const cv::Mat& pc, double step_m) {
  struct Acc {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    int count = 0;
  };
  std::unordered_map<std::int64_t, Acc> cells;
  std::vector<std::int64_t> order;
  for (int i = 0; i < pc.rows; ++i) {
    const float* r = pc.ptr<float>(i);
    if (!std::isfinite(r[3]) || (r[3] == 0 && r[4] == 0 && r[5] == 0)) continue;
    const auto key = [&](int j) { return static_cast<std::int64_t>(std::floor(r[j] / step_m)) + (1 << 20); };
    const std::int64_t k = (key(0) << 42) | (key(1) << 21) | key(2);
    auto [it, fresh] = cells.try_emplace(k);
    if (fresh) order.push_back(k);
    it->second.p += Eigen::Vector3d(r[0], r[1], r[2]);
    it->second.n += Eigen::Vector3d(r[3], r[4], r[5]);
    ++it->second.count;
  }
  cv::Mat out(static_cast<int>(order.size()), 6, CV_32F);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Acc& a = cells[order[i]];
    const Eigen::Vector3d p = a.p / a.count, n = a.n.normalized();
    float* row = out.ptr<float>(static_cast<int>(i));
    for (int j = 0; j < 3; ++j) {
      row[j] = static_cast<float>(p[j]);
      row[3 + j] = static_cast<float>(n[j]);
    }
  }
  return out;
}

// The rows of a model cloud (object frame) whose normals face a camera at the origin when the
// object is at T_camera_object.
cv::Mat facing_camera(const cv::Mat& pc, const core::Pose& T_camera_object) {
  cv::Mat out(0, 6, CV_32F);
  for (int i = 0; i < pc.rows; ++i) {
    const float* r = pc.ptr<float>(i);
    const Eigen::Vector3d p = T_camera_object * Eigen::Vector3d(r[0], r[1], r[2]);
    const Eigen::Vector3d n = T_camera_object.linear() * Eigen::Vector3d(r[3], r[4], r[5]);
    if (n.dot(p) < 0) out.push_back(pc.row(i));
  }
  return out;
}

// The rows of a cloud within `radius_m` of `centre`.
cv::Mat within(const cv::Mat& pc, const Eigen::Vector3d& centre, double radius_m) {
  cv::Mat out(0, pc.cols, CV_32F);
  for (int i = 0; i < pc.rows; ++i) {
    const float* r = pc.ptr<float>(i);
    if ((Eigen::Vector3d(r[0], r[1], r[2]) - centre).norm() < radius_m) out.push_back(pc.row(i));
  }
  return out;
}

core::Pose to_pose(const cv::Matx44d& m) {
  core::Pose T = core::Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = m(r, c);
    T.translation()[r] = m(r, 3);
  }
  return T;
}

// ---------------------------------------------------------------------------------------------
// Results.

struct Row {
  std::string method, params;
  test::CadOutcome outcome;
  std::vector<double> ms;
  double train_s = -1;
};

void add_detection(std::vector<recognize::Detection>& dets, const std::string& model, int index, const core::Pose& T,
                   double score) {
  recognize::Detection d;
  d.model = model;
  d.method = "peer";
  d.model_index = index;
  d.T_scene_object = T;
  d.score = score;
  dets.push_back(std::move(d));
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 6;
  TrainViews tv;
  double ppf_sampling = 0.04;
  bool run_linemod = true, run_ppf = true, run_wsm = true;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--scenes") == 0 && has_value) scenes = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--lon-step") == 0 && has_value) tv.lon_step_deg = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--lat-step") == 0 && has_value) tv.lat_step_deg = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--ppf-sampling") == 0 && has_value) ppf_sampling = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--distances") == 0 && has_value) {
      tv.distances_m.clear();
      for (char* tok = std::strtok(argv[++i], ","); tok; tok = std::strtok(nullptr, ",")) tv.distances_m.push_back(std::atof(tok));
    }
    else if (std::strcmp(argv[i], "--no-linemod") == 0) run_linemod = false;
    else if (std::strcmp(argv[i], "--no-ppf") == 0) run_ppf = false;
    else if (std::strcmp(argv[i], "--no-wsm") == 0) run_wsm = false;
    else {
      std::fprintf(stderr, "usage: eval_cad_peers [--scenes N] [--lon-step DEG] [--lat-step DEG] [--distances D1,D2,..] "
                           "[--ppf-sampling REL] [--no-linemod] [--no-ppf] [--no-wsm]\n");
      return 2;
    }
  }
  const bool bad_distance = tv.distances_m.empty() ||
                            std::any_of(tv.distances_m.begin(), tv.distances_m.end(), [](double d) { return !(d > 0.2); });
  if (scenes < 1 || tv.lon_step_deg <= 0 || tv.lat_step_deg <= 0 || bad_distance || ppf_sampling <= 0 || ppf_sampling >= 1) {
    std::fprintf(stderr, "eval_cad_peers: --scenes >= 1, steps > 0, distances > 0.2 m, 0 < --ppf-sampling < 1\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines as they come, also into a pipe
  const std::vector<sim::ObjectModel>& models = sim::textureless_catalog();
  std::printf("models (sim::textureless_catalog):");
  for (const auto& m : models) std::printf(" %s (%.2f m tall, r %.2f m)", m.name.c_str(), m.height_m, m.footprint_radius_m);
  std::printf("\n");

  // --- LINE and LINEMOD: templates rendered over the views.
  LinemodPeer line{.name = "LINE", .depth = false, .detector = cv::linemod::getDefaultLINE(), .views = {}, .add_s = 0,
                   .templates = 0, .failed = 0};
  LinemodPeer linemod{.name = "LINEMOD", .depth = true, .detector = cv::linemod::getDefaultLINEMOD(), .views = {},
                      .add_s = 0, .templates = 0, .failed = 0};
  double render_s = 0;
  if (run_linemod) {
    int views = 0, clipped = 0;
    render_s = train_linemod(models, tv, {&line, &linemod}, views, clipped);
    std::printf("linemod training: %d views per model (latitude %.0f-%.0f deg step %.0f, longitude step %.0f, distances",
                views, tv.lat_min_deg, tv.lat_max_deg, tv.lat_step_deg, tv.lon_step_deg);
    for (const double d : tv.distances_m) std::printf(" %.1f", d);
    std::printf(" m), %d views touching the render's border; rendering %.1f s; LINE %d templates (%d failed) %.1f s, "
                "LINEMOD %d (%d failed) %.1f s\n",
                clipped, render_s, line.templates, line.failed, line.add_s, linemod.templates, linemod.failed,
                linemod.add_s);
  }

  // --- PPF: one detector per model.
  std::vector<PpfModel> ppf;
  double ppf_train_s = 0;
  const double ppf_distance = 0.05, ppf_angles = 30, ppf_scene_ref = 1.0 / 5;
  if (run_ppf) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < models.size(); ++i) {
      PpfModel pm;
      pm.cloud = sample_mesh(models[i].mesh, 6000, 1 + i);
      const core::Bounds3 b = models[i].mesh.bounds();
      pm.diameter_m = (b.max - b.min).norm();
      pm.step_m = ppf_sampling * pm.diameter_m;
      pm.detector = std::make_unique<cv::ppf_match_3d::PPF3DDetector>(ppf_sampling, ppf_distance, ppf_angles);
      // Pose clustering: OpenCV's defaults are the relative sampling step as an absolute position
      // threshold and (360 / angle step in rad) deg = 30 rad as the rotation threshold, which
      // merges poses of any rotation within 4 cm and averages their quaternions. Poses within a
      // tenth of the diameter and two angle bins (24 deg) instead.
      pm.detector->setSearchParams(0.1 * pm.diameter_m, 2 * 2 * std::numbers::pi / ppf_angles, false);
      // trainModel samples again in cells of (extent × relativeSamplingStep) per axis, finer
      // than the sampling distance along a box's thin side: cubes of the sampling distance first
      // (Drost's sampling relative to the diameter), so the model keeps about
      // area / step² points.
      const cv::Mat sampled = voxel_sample(pm.cloud, pm.step_m);
      const auto t1 = Clock::now();
      pm.detector->trainModel(sampled);
      std::printf("  PPF %s: diameter %.3f m, sampling %.1f mm, %d model points, trained in %.1f s\n",
                  models[i].name.c_str(), pm.diameter_m, 1e3 * pm.step_m, sampled.rows, ms_since(t1) / 1e3);
      ppf.push_back(std::move(pm));
    }
    ppf_train_s = ms_since(t0) / 1e3;
    std::printf("PPF training: 6000 surface points per model in cubes of the sampling distance, relativeSamplingStep "
                "%.3f, relativeDistanceStep %.2f, %.0f angles, clustering 0.1 diameter / 24 deg: %.1f s; match: scene "
                "reference points 1/5, top pose; ICP(100 iterations, tolerance 0.005, rejection 2.5, 4 levels)\n",
                ppf_sampling, ppf_distance, ppf_angles, ppf_train_s);
  }

  // --- wsm.
  const recognize::ObjectDatabase db = test::textureless_database();
  std::unique_ptr<recognize::CadRecognizer> wsm_rec;
  if (run_wsm) wsm_rec = std::make_unique<recognize::CadRecognizer>(db, std::vector<int>{}, recognize::CadRecognizeParams{});

  std::map<std::string, int> model_index;
  for (std::size_t i = 0; i < models.size(); ++i) model_index[models[i].name] = static_cast<int>(i);

  std::vector<Row> rows;
  auto row = [&](const std::string& method, const std::string& params) -> Row& {
    for (Row& r : rows) {
      if (r.method == method && r.params == params) return r;
    }
    rows.push_back({.method = method, .params = params, .outcome = {}, .ms = {}, .train_s = -1});
    return rows.back();
  };
  std::vector<double> segment_ms;

  for (int s = 1; s <= scenes; ++s) {
    const auto seed = static_cast<std::uint64_t>(s);
    const sim::Scene scene = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 3, .textureless = true});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, seed, 0.8), sim::SensorKind::rgbd, seed);
    const core::PinholeCamera& cam = v.frame.camera;
    auto t0 = Clock::now();
    const test::TableClusters tc = test::table_clusters(v);
    segment_ms.push_back(ms_since(t0));
    std::printf("scene %d: %zu clusters;", s, tc.scene.clusters.size());

    // LINE / LINEMOD at 80 and 90 % similarity: the best match of each model.
    if (run_linemod) {
      for (LinemodPeer* p : {&line, &linemod}) {
        for (const float threshold : {80.0f, 90.0f}) {
          t0 = Clock::now();
          std::vector<cv::Mat> sources{to_mat_rgb(v.frame.color)};
          if (p->depth) sources.push_back(to_depth_mm(v.frame.depth));
          std::vector<cv::linemod::Match> matches;
          p->detector->match(sources, threshold, matches);
          std::map<std::string, const cv::linemod::Match*> best;
          for (const cv::linemod::Match& m : matches) {
            auto it = best.find(m.class_id);
            if (it == best.end() || m.similarity > it->second->similarity) best[m.class_id] = &m;
          }
          std::vector<recognize::Detection> dets_t, dets_d;
          for (const auto& [cls, m] : best) {
            const LinemodPose lp = linemod_pose(p->views.at(cls)[static_cast<std::size_t>(m->template_id)], *m, cam, v.frame.depth);
            add_detection(dets_t, cls, model_index.at(cls), lp.template_distance, m->similarity);
            if (std::getenv("WSM_DEBUG")) {
              const TemplateView& tvw = p->views.at(cls)[static_cast<std::size_t>(m->template_id)];
              const core::Pose Toc = tvw.T_camera_object.inverse();
              std::printf("\n  %s %s %.1f tid %d d %.2f lat %.0f | est %.3f %.3f %.3f | depth %.3f %.3f %.3f", p->name.c_str(), cls.c_str(),
                          static_cast<double>(m->similarity), m->template_id, Toc.translation().norm(),
                          std::asin(Toc.translation().normalized().z()) / kDeg, lp.template_distance.translation().x(),
                          lp.template_distance.translation().y(), lp.template_distance.translation().z(),
                          lp.scene_distance.translation().x(), lp.scene_distance.translation().y(),
                          lp.scene_distance.translation().z());
              for (const auto& o : scene.objects) {
                if (o.model != cls) continue;
                const core::Pose gt = v.frame.T_world_camera.inverse() * o.T_world_object;
                std::printf(" | gt %.3f %.3f %.3f", gt.translation().x(), gt.translation().y(), gt.translation().z());
              }
            }
            add_detection(dets_d, cls, model_index.at(cls), lp.scene_distance, m->similarity);
          }
          const double ms = ms_since(t0);
          char params[64];
          std::snprintf(params, sizeof params, "similarity >= %.0f", static_cast<double>(threshold));
          const std::string name_t = p->depth ? p->name + ", template distance" : p->name;
          const std::string name_d = p->depth ? p->name : p->name + ", distance from depth";
          for (const auto& [name, dets] : {std::pair{name_t, &dets_t}, std::pair{name_d, &dets_d}}) {
            Row& r = row(name, params);
            test::score_cad(scene, v, *dets, r.outcome);
            r.ms.push_back(ms);
            r.train_s = render_s + p->add_s;
          }
          std::printf(" %s@%.0f %zu matches %.0f ms;", p->name.c_str(), static_cast<double>(threshold), matches.size(), ms);
        }
      }
    }

    // PPF on the clusters' points (the table removed, as for wsm's search), normals from their
    // 10 nearest neighbours turned to the camera, sampled per model at its sampling distance.
    if (run_ppf) {
      t0 = Clock::now();
      std::vector<std::uint32_t> idx;
      for (const auto& c : tc.scene.clusters) idx.insert(idx.end(), c.indices.begin(), c.indices.end());
      cv::Mat pts(static_cast<int>(idx.size()), 3, CV_32F);
      int n = 0;
      for (const std::uint32_t i : idx) {
        const Eigen::Vector3f& p = v.cloud.positions[i];
        if (!p.allFinite()) continue;
        float* row_p = pts.ptr<float>(n++);
        row_p[0] = p.x(), row_p[1] = p.y(), row_p[2] = p.z();
      }
      pts = pts.rowRange(0, n).clone();
      cv::Mat with_normals;
      cv::ppf_match_3d::computeNormalsPC3d(pts, with_normals, 10, true, cv::Vec3f(0, 0, 0));
      const double normals_ms = ms_since(t0);
      std::array<std::vector<recognize::Detection>, 2> dets, dets_icp;  // top pose; top upright pose
      double match_ms = 0;
      std::array<double, 2> icp_ms{0, 0};
      int icp_failed = 0;
      const Eigen::Vector3d up = tc.table ? tc.table->oriented_towards(Eigen::Vector3d::Zero()).normal
                                          : Eigen::Vector3d(v.frame.T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ());
      for (std::size_t i = 0; i < ppf.size(); ++i) {
        auto t1 = Clock::now();
        const cv::Mat scene_pc = voxel_sample(with_normals, ppf[i].step_m);
        if (scene_pc.rows < 10) continue;
        cv::Mat lo, hi;
        cv::reduce(scene_pc.colRange(0, 3), lo, 0, cv::REDUCE_MIN);
        cv::reduce(scene_pc.colRange(0, 3), hi, 0, cv::REDUCE_MAX);
        const cv::Mat span = hi - lo;
        const double extent = std::max({span.at<float>(0), span.at<float>(1), span.at<float>(2)});
        // match() quantizes the scene again in cells of (its extent × this) per axis: half the
        // sampling distance along the largest axis, at most 160 cells (its grid is cells³).
        const double rel = std::max(0.5 * ppf[i].step_m / extent, 1.0 / 160);
        std::vector<cv::ppf_match_3d::Pose3DPtr> results;
        ppf[i].detector->match(scene_pc, results, ppf_scene_ref, rel);
        match_ms += ms_since(t1);
        if (results.empty()) continue;
        // The top pose (most votes), and the top pose standing on the table: its +z within
        // 15 deg of the table normal (the prior wsm's view ranges assume; the catalog's boxes
        // and cans look the same upside down, whose origin is then at the top).
        const cv::ppf_match_3d::Pose3DPtr* upright = nullptr;
        for (const auto& res : results) {
          if (to_pose(res->pose).linear().col(2).dot(up) > std::cos(15 * kDeg)) {
            upright = &res;
            break;
          }
        }
        for (int variant = 0; variant < 2; ++variant) {
          const cv::ppf_match_3d::Pose3DPtr* chosen = variant == 0 ? &results[0] : upright;
          if (!chosen) continue;
          const core::Pose T0 = to_pose((*chosen)->pose);
          add_detection(dets[variant], models[i].name, static_cast<int>(i), T0, static_cast<double>((*chosen)->numVotes));
          // ICP from that pose: OpenCV's ICP pairs every model point with the scene, so it gets
          // the model points facing the camera at the pose and the clusters' points (full
          // resolution) within the model's reach. A residual of 1e10 is its failure (no level
          // ended with 6 pairs or more): the pose is kept.
          t1 = Clock::now();
          std::vector<cv::ppf_match_3d::Pose3DPtr> refined{(*chosen)->clone()};
          const cv::Mat model_seen = facing_camera(ppf[i].cloud, T0);
          const Eigen::Vector3d centre = T0 * Eigen::Vector3d(0, 0, 0.5 * models[i].height_m);
          const cv::Mat scene_near = within(with_normals, centre, 0.6 * ppf[i].diameter_m);
          core::Pose T1 = T0;
          if (model_seen.rows >= 10 && scene_near.rows >= 10) {
            cv::ppf_match_3d::ICP icp(100, 0.005f, 2.5f, 4);
            icp.registerModelToScene(model_seen, scene_near, refined);
            if (refined[0]->residual < 1e9) T1 = to_pose(refined[0]->pose);
            else ++icp_failed;
          }
          icp_ms[variant] += ms_since(t1);
          add_detection(dets_icp[variant], models[i].name, static_cast<int>(i), T1, static_cast<double>((*chosen)->numVotes));
          if (std::getenv("WSM_DEBUG")) {
            std::printf("\n  PPF %s %s: %zu poses, scene %d pts, ICP seen %d near %d; %zu votes t %.3f %.3f %.3f up %.2f;"
                        " icp t %.3f %.3f %.3f res %.4f", models[i].name.c_str(), variant == 0 ? "top" : "upright",
                        results.size(), scene_pc.rows, model_seen.rows, scene_near.rows, (*chosen)->numVotes,
                        T0.translation().x(), T0.translation().y(), T0.translation().z(), T0.linear().col(2).dot(up),
                        T1.translation().x(), T1.translation().y(), T1.translation().z(), refined[0]->residual);
            for (const auto& o : scene.objects) {
              if (o.model != models[i].name) continue;
              const core::Pose gt = v.frame.T_world_camera.inverse() * o.T_world_object;
              std::printf(" | gt %.3f %.3f %.3f", gt.translation().x(), gt.translation().y(), gt.translation().z());
            }
          }
        }
      }
      for (int variant = 0; variant < 2; ++variant) {
        char params[96];
        std::snprintf(params, sizeof params, "sampling %.3f, scene ref 1/5, %s", ppf_sampling,
                      variant == 0 ? "top pose" : "top upright pose");
        Row& r = row("PPF (Drost)", params);
        test::score_cad(scene, v, dets[variant], r.outcome);
        r.ms.push_back(normals_ms + match_ms);
        r.train_s = ppf_train_s;
        Row& ri = row("PPF (Drost) + ICP", params);
        test::score_cad(scene, v, dets_icp[variant], ri.outcome);
        ri.ms.push_back(normals_ms + match_ms + icp_ms[variant]);
        ri.train_s = ppf_train_s;
      }
      std::printf(" PPF %d points, normals %.0f ms, match %.0f ms, ICP %.0f + %.0f ms (%d failed);", n, normals_ms, match_ms,
                  icp_ms[0], icp_ms[1], icp_failed);
    }

    if (run_wsm) {
      t0 = Clock::now();
      const recognize::CadRecognition rec = wsm_rec->recognize({.image = &v.frame.color, .depth = &v.frame.depth, .camera = cam,
                                                                .clusters = &tc.scene.clusters, .table = tc.table});
      const double ms = ms_since(t0);
      Row& r = row("wsm CadRecognizer", "defaults, clusters");
      test::score_cad(scene, v, rec.detections, r.outcome);
      r.ms.push_back(ms);
      std::printf(" wsm %zu detections %.0f ms (views generated %d, reused %d)", rec.detections.size(), ms,
                  rec.timing.views_generated, rec.timing.views_reused);
    }
    std::printf("\n");
  }

  std::printf("\n%d textureless scenes (seeds 1-%d, 3 known + 3 clutter objects, RGB-D 640x480 f=525 from 0.8 m); "
              "correct = right model, origin within 3 cm; table + clusters median %.0f ms (used by PPF and wsm, not in "
              "their times)\n",
              scenes, scenes, test::median_of(segment_ms));
  std::printf("%-28s %-46s %9s %5s %4s %8s %7s %9s %7s\n", "method", "parameters", "detected", "rate", "FP", "t err mm",
              "up deg", "ms/image", "train s");
  for (const Row& r : rows) {
    const test::CadOutcome& o = r.outcome;
    char train[16] = "-";
    if (r.train_s >= 0) std::snprintf(train, sizeof train, "%.1f", r.train_s);
    char det[16], t_err[16] = "-", up_err[16] = "-";
    std::snprintf(det, sizeof det, "%d/%d", o.detected, o.objects);
    if (!o.t_err.empty()) {
      std::snprintf(t_err, sizeof t_err, "%.1f", 1e3 * test::median_of(o.t_err));
      std::snprintf(up_err, sizeof up_err, "%.1f", test::median_of(o.upright_err_deg));
    }
    std::printf("%-28s %-46s %9s %5.2f %4d %8s %7s %9.0f %7s\n", r.method.c_str(), r.params.c_str(), det,
                o.objects ? static_cast<double>(o.detected) / o.objects : 0.0, o.false_positives, t_err, up_err,
                test::median_of(r.ms), train);
  }
  std::printf("detected: correct / objects counted (known, >= 50 %% visible, >= 1000 px); FP: detections of no object of "
              "their model; t err, up deg: medians over the correct ones (origin distance, angle of the up axes); "
              "ms/image: median per image (all models); the 80 and 90 %% rows are separate linemod runs; wsm generates and "
              "caches its views while it runs (no training step)\n");
  return 0;
}
