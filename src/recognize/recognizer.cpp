// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/recognizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "descriptor_index.h"
#include "model_samples.h"
#include "pose_refinement.h"
#include "wsm/features/triangle_verification.h"
#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/core/pose_fit.h"

namespace wsm::recognize {

using core::horn_pose;
using core::pose_covariance;
using features::fit_all_matches;
using features::Hypothesis;
using features::inliers_of;
using features::MatchPoint;
using features::verify_by_triangles;
using features::VerifyParams;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void check_params(const RecognizeParams& p) {
  auto require = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok) {
      throw std::invalid_argument(core::format_message("wsm::recognize::Recognizer", "RecognizeParams::", name, "=",
                                                       value, ": must be ", rule));
    }
  };
  require(p.ratio > 0 && p.ratio <= 1, "ratio", p.ratio, "in (0, 1]");
  require(p.max_descriptor_distance > 0, "max_descriptor_distance", p.max_descriptor_distance, "> 0");
  require(p.kd_trees >= 1 && p.kd_trees <= 64, "kd_trees", p.kd_trees, "in [1, 64]");
  require(p.kd_checks >= 1, "kd_checks", p.kd_checks, ">= 1");
  require(p.max_scale_ratio == 0 || p.max_scale_ratio >= 1, "max_scale_ratio", p.max_scale_ratio, "0 (off) or >= 1");
  require(p.length_tolerance_m >= 0, "length_tolerance_m", p.length_tolerance_m, ">= 0");
  require(p.length_tolerance_rel >= 0, "length_tolerance_rel", p.length_tolerance_rel, ">= 0");
  require(p.noise_per_m2 >= 0, "noise_per_m2", p.noise_per_m2, ">= 0");
  require(p.min_triangle_height_m > 0, "min_triangle_height_m", p.min_triangle_height_m, "> 0");
  require(p.inlier_distance_m > 0, "inlier_distance_m", p.inlier_distance_m, "> 0");
  require(p.min_matches >= 3, "min_matches", p.min_matches, ">= 3");
  require(p.max_matches_per_model >= 3, "max_matches_per_model", static_cast<double>(p.max_matches_per_model), ">= 3");
  require(p.icp_iterations >= 0, "icp_iterations", p.icp_iterations, ">= 0");
  require(p.icp_max_distance_m > 0, "icp_max_distance_m", p.icp_max_distance_m, "> 0");
  require(p.icp_max_points >= 10, "icp_max_points", p.icp_max_points, ">= 10");
  require(p.depth_tolerance_m > 0, "depth_tolerance_m", p.depth_tolerance_m, "> 0");
  require(p.min_visible_fraction >= 0 && p.min_visible_fraction <= 1, "min_visible_fraction", p.min_visible_fraction,
          "in [0, 1]");
  require(p.explain_distance_m > 0, "explain_distance_m", p.explain_distance_m, "> 0");
  require(p.threads >= 0, "threads", p.threads, ">= 0");
}

}  // namespace

struct Recognizer::Impl {
  ObjectDatabase db;
  RecognizeParams params;
  std::unique_ptr<DescriptorIndex> index;
  std::vector<ModelSamples> samples;
};

Recognizer::Recognizer(ObjectDatabase db, const RecognizeParams& params) : impl_(std::make_unique<Impl>()) {
  check_params(params);
  for (const ObjectEntry& e : db.objects) {
    e.features.check_consistent("wsm::recognize::Recognizer");
    if (e.mesh.empty() || e.mesh.triangles.empty()) {
      throw std::invalid_argument(core::format_message("wsm::recognize::Recognizer", "object '", e.name,
                                                       "' has no mesh"));
    }
    e.mesh.check_consistent("wsm::recognize::Recognizer");  // finite vertices, triangles in range
  }
  impl_->db = std::move(db);
  impl_->params = params;
  impl_->index = std::make_unique<DescriptorIndex>(impl_->db, params.kd_trees, params.seed);
  for (const ObjectEntry& e : impl_->db.objects) {
    impl_->samples.push_back(sample_model(e.mesh));
    impl_->samples.back().build_near_grid(params.explain_distance_m / 2);
  }
}

Recognizer::~Recognizer() = default;
Recognizer::Recognizer(Recognizer&&) noexcept = default;
Recognizer& Recognizer::operator=(Recognizer&&) noexcept = default;

const ObjectDatabase& Recognizer::database() const { return impl_->db; }
const RecognizeParams& Recognizer::params() const { return impl_->params; }

std::vector<std::string> Recognizer::featureless() const {
  std::vector<std::string> out;
  for (const ObjectEntry& e : impl_->db.objects) {
    if (e.features.empty()) out.push_back(e.name);
  }
  return out;
}

Recognition Recognizer::recognize(const SceneInput& in) const {
  constexpr const char* where = "wsm::recognize::Recognizer::recognize";
  const RecognizeParams& p = impl_->params;
  if (in.keypoints == nullptr) throw std::invalid_argument(core::format_message(where, "no keypoint set given"));
  in.keypoints->check_consistent(where);
  const std::span<const std::uint32_t> search =
      in.search != nullptr ? std::span<const std::uint32_t>(*in.search) : std::span<const std::uint32_t>{};
  for (const std::uint32_t i : search) {
    if (i >= in.keypoints->size()) {
      throw std::invalid_argument(core::format_message(where, "search index ", i, " is past the ", in.keypoints->size(),
                                                       " keypoints"));
    }
  }
  if (in.cloud != nullptr) in.cloud->check_consistent(where);
  if (in.camera) {
    in.camera->validate(where);
    if (in.cloud != nullptr && in.cloud->is_organized() &&
        (static_cast<std::size_t>(in.camera->width) != in.cloud->width ||
         static_cast<std::size_t>(in.camera->height) != in.cloud->height)) {
      throw std::invalid_argument(core::format_message(where, "the camera is ", in.camera->width, "x", in.camera->height,
                                                       " but the organized cloud ", in.cloud->width, "x",
                                                       in.cloud->height));
    }
  }
  Recognition out;
  out.stats.keypoints = in.search == nullptr ? in.keypoints->size() : in.search->size();
  if (in.cloud != nullptr) out.explained.assign(in.cloud->size(), 0);
  if (out.stats.keypoints == 0) {
    out.status = {core::StatusCode::too_few_points,
                  in.search != nullptr ? "no keypoints in the search space" : "no scene keypoints to match"};
    return out;
  }

  // 1. Matching.
  auto t0 = Clock::now();
  std::vector<std::vector<FeatureMatch>> matches = impl_->index->match(
      *in.keypoints, search, {p.ratio, p.max_descriptor_distance, p.kd_checks, 0.01, p.threads});
  for (const auto& m : matches) out.stats.matches += m.size();
  out.stats.match_ms = ms_since(t0);
  if (out.stats.matches < 3) {
    out.status = {core::StatusCode::too_few_points,
                  core::format_message("", out.stats.matches, " descriptor matches (at least 3 are needed for a pose)")};
    return out;
  }

  // 2. Verification per model (models are independent: in parallel, results in model order).
  t0 = Clock::now();
  const Eigen::Vector3d sensor =
      in.cloud != nullptr ? Eigen::Vector3d(in.cloud->T_cloud_sensor.translation()) : Eigen::Vector3d::Zero();
  const VerifyParams vp{p.length_tolerance_m, p.length_tolerance_rel, p.noise_per_m2, p.min_triangle_height_m,
                        p.inlier_distance_m,  p.min_matches,          24};
  const std::size_t models = impl_->db.objects.size();
  std::vector<std::vector<MatchPoint>> points(models);
  std::vector<std::vector<Hypothesis>> hyps(models);
  std::vector<std::size_t> tried(models, 0);
  core::parallel_chunks(models, p.threads, [&](std::size_t m) {
    const ObjectEntry& e = impl_->db.objects[m];
    std::vector<MatchPoint>& pts = points[m];
    std::vector<FeatureMatch>& mm = matches[m];
    if (impl_->samples[m].samples->points.empty()) {  // a degenerate (zero-area) mesh: nothing to place
      mm.clear();
      return;
    }
    if (p.max_scale_ratio > 0) {
      std::erase_if(mm, [&](const FeatureMatch& fm) {
        const double a = in.keypoints->keypoints[fm.scene].metric_scale, b = e.features.keypoints[fm.feature].metric_scale;
        return a > 0 && b > 0 && (a > p.max_scale_ratio * b || b > p.max_scale_ratio * a);
      });
    }
    if (mm.size() > p.max_matches_per_model) {
      // The compatibility matrix is n² bytes: keep the best matches by descriptor distance.
      std::stable_sort(mm.begin(), mm.end(), [](const FeatureMatch& a, const FeatureMatch& b) { return a.distance2 < b.distance2; });
      mm.resize(p.max_matches_per_model);
    }
    for (const FeatureMatch& fm : mm) {
      const Eigen::Vector3d s = in.keypoints->keypoints[fm.scene].position.cast<double>();
      pts.push_back({e.features.keypoints[fm.feature].position.cast<double>(), s, (s - sensor).norm()});
    }
    if (pts.size() < 3) return;
    if (p.triangle_constraint) {
      std::vector<std::uint32_t> order(pts.size());
      std::iota(order.begin(), order.end(), 0U);
      std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return matches[m][a].distance2 < matches[m][b].distance2;
      });
      hyps[m] = verify_by_triangles(pts, order, vp, &tried[m]);
    } else {
      hyps[m] = fit_all_matches(pts, vp);
    }
  });
  for (std::size_t m = 0; m < models; ++m) {
    out.stats.hypotheses += tried[m];
    for (const Hypothesis& h : hyps[m]) out.stats.verified += h.inliers.size();
  }
  out.stats.verify_ms = ms_since(t0);

  // 3. Pose: ICP on the scene points, depth verification, detections.
  t0 = Clock::now();
  struct Job {
    std::size_t model, hyp;
  };
  std::vector<Job> jobs;
  for (std::size_t m = 0; m < models; ++m) {
    // Hypotheses of one model whose centres lie within half its radius are one object found
    // twice: only the one with most inliers is refined.
    const ModelSamples& ms = impl_->samples[m];
    for (std::size_t h = 0; h < hyps[m].size(); ++h) {
      bool dominated = false;
      for (std::size_t o = 0; o < hyps[m].size() && !dominated; ++o) {
        if (o == h) continue;
        const double dc = (hyps[m][o].T_scene_object * ms.centre - hyps[m][h].T_scene_object * ms.centre).norm();
        const std::size_t no = hyps[m][o].inliers.size(), nh = hyps[m][h].inliers.size();
        dominated = dc < 0.5 * ms.radius && (no > nh || (no == nh && o < h));
      }
      if (!dominated) jobs.push_back({m, h});
    }
  }
  std::vector<std::optional<Detection>> dets(jobs.size());
  std::vector<std::uint8_t> depth_rejected(jobs.size(), 0);
  core::parallel_chunks(jobs.size(), p.threads, [&](std::size_t j) {
    const std::size_t m = jobs[j].model;
    const Hypothesis& h = hyps[m][jobs[j].hyp];
    const ModelSamples& ms = impl_->samples[m];
    Detection d;
    d.model = impl_->db.objects[m].name;
    d.model_index = static_cast<int>(m);
    d.T_scene_object = h.T_scene_object;
    d.rmse_m = h.rmse_m;
    std::vector<Eigen::Vector3d> cm, cs;
    for (const std::uint32_t i : h.inliers) {
      cm.push_back(points[m][i].model);
      cs.push_back(points[m][i].scene);
    }
    d.covariance = pose_covariance(d.T_scene_object, cm, cs);
    const bool can_check_depth = in.cloud != nullptr && in.camera && in.cloud->is_organized();
    if (can_check_depth) {
      // A hypothesis the depth contradicts at its feature pose is dropped before ICP.
      const DepthCheck dc = check_depth(*in.cloud, *in.camera, ms, d.T_scene_object, 2 * p.depth_tolerance_m, p.noise_per_m2);
      if (dc.consistent < 20 || dc.fraction() < 0.5 * p.min_visible_fraction) {
        depth_rejected[j] = 1;
        return;
      }
    }
    if (p.icp && in.cloud != nullptr) {
      const std::vector<Eigen::Vector3f> near = points_near(*in.cloud, ms, h.T_scene_object, p.icp_max_distance_m,
                                                            p.icp_max_points);
      IcpResult r = icp(near, ms, h.T_scene_object, sensor, {.iterations = p.icp_iterations, .max_distance_m = p.icp_max_distance_m});
      // Keep the refined pose only while the verified features still agree with it.
      if (r.points >= 10 &&
          inliers_of(points[m], r.T, vp).size() * 10 >= h.inliers.size() * 8) {
        d.T_scene_object = r.T;
        d.rmse_m = r.rmse;
        d.icp_points = r.points;
        d.icp_iterations = r.iterations;
        d.icp_converged = r.converged;
        d.covariance = pose_covariance(r.T, r.model, r.scene);
      }
    }
    const std::vector<std::uint32_t> final_in = inliers_of(points[m], d.T_scene_object, vp);
    d.matches = static_cast<int>(final_in.size());
    double s2 = 0;
    for (const std::uint32_t i : final_in) {
      d.keypoints.push_back(matches[m][i].scene);
      d.features.push_back(matches[m][i].feature);
      s2 += (d.T_scene_object * points[m][i].model - points[m][i].scene).squaredNorm();
    }
    d.feature_rmse_m = final_in.empty() ? 0 : std::sqrt(s2 / static_cast<double>(final_in.size()));
    if (d.matches < p.min_matches) return;
    if (can_check_depth) {
      const DepthCheck dc = check_depth(*in.cloud, *in.camera, ms, d.T_scene_object, p.depth_tolerance_m, p.noise_per_m2);
      d.visible_fraction = dc.fraction();
      if (dc.consistent < 20 || d.visible_fraction < p.min_visible_fraction) {
        depth_rejected[j] = 1;
        return;
      }
    }
    d.score = d.matches * d.visible_fraction;
    dets[j] = std::move(d);
  });
  for (const std::uint8_t r : depth_rejected) out.stats.rejected_by_depth += r;

  // One detection per object: best score first; a detection whose keypoints mostly belong to a
  // better one, or whose centre lies within half a radius of a better one of the same model, is
  // the same object seen twice.
  std::vector<Detection> all;
  for (auto& d : dets) {
    if (d) all.push_back(std::move(*d));
  }
  std::stable_sort(all.begin(), all.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<std::uint8_t> used(in.keypoints->size(), 0);
  for (Detection& d : all) {
    std::size_t taken = 0;
    for (const std::uint32_t k : d.keypoints) taken += used[k];
    if (taken * 2 > d.keypoints.size()) continue;
    bool duplicate = false;
    for (const Detection& o : out.detections) {
      const double r = impl_->samples[static_cast<std::size_t>(o.model_index)].radius;
      const Eigen::Vector3d& c = impl_->samples[static_cast<std::size_t>(o.model_index)].centre;
      if (o.model_index == d.model_index && (o.T_scene_object * c - d.T_scene_object * c).norm() < 0.5 * r) {
        duplicate = true;
      }
    }
    if (duplicate) continue;
    for (const std::uint32_t k : d.keypoints) used[k] = 1;
    out.detections.push_back(std::move(d));
  }

  // 4. Substitution: points on a placed model are explained by it.
  if (in.cloud != nullptr) {
    for (const Detection& d : out.detections) {
      const ModelSamples& ms = impl_->samples[static_cast<std::size_t>(d.model_index)];
      const core::Pose Tinv = d.T_scene_object.inverse();
      const Eigen::Vector3f c = (d.T_scene_object * ms.centre).cast<float>();
      const float r = static_cast<float>(ms.radius + p.explain_distance_m), r2 = r * r;
      for (std::size_t i = 0; i < in.cloud->size(); ++i) {
        const Eigen::Vector3f& x = in.cloud->positions[i];
        if (!((x - c).squaredNorm() <= r2)) continue;
        if (ms.near_surface(Tinv * x.cast<double>())) out.explained[i] = 1;
      }
    }
  }
  out.stats.pose_ms = ms_since(t0);
  out.status = out.detections.empty()
                   ? core::Status{core::StatusCode::not_found, "no model passed verification"}
                   : core::Status{};
  return out;
}

}  // namespace wsm::recognize
