// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/registration/register_views.h"

#include <Eigen/Geometry>
#include <chrono>
#include <memory>
#include <cmath>
#include <stdexcept>

#include "feature_matching.h"
#include "hypothesis_checks.h"
#include "plane_refinement.h"
#include "triangle_ransac.h"
#include "wsm/core/depth_to_cloud.h"

namespace wsm::registration {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool inside_bounds(const core::Plane& plane, const Eigen::Vector3d& p, double margin) {
  if (!plane.has_bounds) return true;
  const Eigen::Vector3d q = plane.bounds.T_frame_box.inverse() * p;
  return std::abs(q.x()) <= plane.bounds.half_extents_m.x() + margin &&
         std::abs(q.y()) <= plane.bounds.half_extents_m.y() + margin;
}

// The feature result from one target subset (planar keypoints or all of them).
struct SubsetResult {
  RansacResult ransac;
  std::vector<features::MatchPoint> pairs;
  std::size_t matches = 0;
  std::size_t hypotheses = 0;
  double overlap = -1;     ///< of the chosen hypothesis; −1 when not checked
  double free_space = -1;  ///< violations of the chosen hypothesis; −1 when not checked
};

// The points decide between distinct hypotheses: by free space against the target's depth view
// when there is one, else by overlap. Built on first use.
struct LazyChecks {
  const RegistrationView* target = nullptr;
  const RegistrationView* source = nullptr;
  bool built = false;
  std::unique_ptr<FreeSpaceCheck> free_space;
  std::unique_ptr<OverlapCheck> overlap;
  void build() {
    if (built) return;
    built = true;
    if (source->cloud == nullptr) return;
    std::vector<Eigen::Vector3f> samples = off_plane_samples(*source->cloud, source->planes, 1500);
    if (target->depth && target->depth->cloud != nullptr && target->depth->cloud->is_organized()) {
      free_space = std::make_unique<FreeSpaceCheck>(*target->depth, std::move(samples));
    } else if (target->cloud != nullptr) {
      overlap = std::make_unique<OverlapCheck>(*target->cloud, std::move(samples));
      if (!overlap->usable()) overlap.reset();
    }
  }
};

SubsetResult register_subset(const features::KeypointSet& target, std::span<const std::uint32_t> subset,
                             const features::KeypointSet& source, const FeatureRegistrationParams& params,
                             const std::optional<core::Pose>& initial, LazyChecks& checks,
                             RegistrationTiming& timing) {
  SubsetResult out;
  auto t0 = Clock::now();
  const std::vector<KeypointMatch> matches = match_keypoints(target, subset, source, params, initial);
  timing.match_ms += ms_since(t0);
  t0 = Clock::now();
  out.matches = matches.size();
  out.pairs.reserve(matches.size());
  for (const KeypointMatch& m : matches) {
    const Eigen::Vector3d s = source.keypoints[m.source].position.cast<double>();
    const Eigen::Vector3d t = target.keypoints[m.target].position.cast<double>();
    if (!s.allFinite() || !t.allFinite()) continue;
    out.pairs.push_back({s, t, s.norm()});
  }
  std::vector<RansacResult> candidates = triangle_ransac(out.pairs, params);
  out.hypotheses = candidates.size();
  if (candidates.empty()) {
    timing.ransac_ms += ms_since(t0);
    return out;
  }
  std::size_t chosen = 0;
  checks.build();
  if (checks.free_space) {
    // The most inliers wins unless another hypothesis, itself well supported, contradicts the
    // target's free space clearly less: at most half as often and free_space_margin less.
    std::vector<double> through;
    for (const RansacResult& c : candidates) {
      through.push_back(checks.free_space->violations(c.T_target_source, params.inlier_distance_m, params.noise_per_m2));
    }
    const std::size_t support = std::max<std::size_t>(params.min_alternative_inliers,
                                                      candidates.front().inliers.size() / 10);
    for (std::size_t i = 1; i < candidates.size(); ++i) {
      if (through[i] < 0 || candidates[i].inliers.size() < support) continue;
      if (through[chosen] < 0 ||
          (through[i] <= 0.5 * through[chosen] && through[i] < through[chosen] - params.free_space_margin)) {
        chosen = i;
      }
    }
    out.free_space = through[chosen];
  } else if (checks.overlap && candidates.size() > 1) {
    // The most inliers wins unless another hypothesis puts clearly more points on the target:
    // a share at least overlap_ratio times as large and overlap_margin larger.
    std::vector<double> scores;
    for (const RansacResult& c : candidates) scores.push_back(checks.overlap->score(c.T_target_source, params.inlier_distance_m, params.noise_per_m2));
    for (std::size_t i = 1; i < candidates.size(); ++i) {
      if (scores[i] > scores[chosen] * params.overlap_ratio + params.overlap_margin) chosen = i;
    }
    out.overlap = scores[chosen];
  }
  out.ransac = std::move(candidates[chosen]);
  timing.ransac_ms += ms_since(t0);
  return out;
}

void check_params(const FeatureRegistrationParams& p) {
  const bool ok = p.plane_distance_m >= 0 && p.ratio > 0 && p.ratio <= 1 && p.max_descriptor_distance > 0 &&
                  p.kd_trees >= 1 && p.kd_checks >= 1 && p.guess_gate_m >= 0 && p.length_tolerance_m >= 0 &&
                  p.length_tolerance_rel >= 0 && p.noise_per_m2 >= 0 && p.min_triangle_height_m >= 0 &&
                  p.inlier_distance_m > 0 && p.min_inliers >= 3 && p.max_iterations >= 1 && p.confidence > 0 &&
                  p.confidence < 1 && p.plane_angle_rad >= 0 && p.plane_offset_m >= 0 && p.plane_weight >= 0 &&
                  p.refine_iterations >= 0;
  if (!ok) throw std::invalid_argument("wsm::registration: a feature registration parameter is out of range");
}

}  // namespace

std::optional<Method> parse_method(std::string_view name) {
  if (name == "features") return Method::features;
  if (name == "icp") return Method::icp;
  if (name == "features+icp") return Method::features_icp;
  return std::nullopt;
}

std::string_view to_string(Method method) {
  switch (method) {
    case Method::features: return "features";
    case Method::icp: return "icp";
    case Method::features_icp: return "features+icp";
  }
  return "?";
}

PreparedView prepare_view(features::KeypointSet keypoints, core::Cloud cloud,
                          const planes::PlaneExtractionParams& params,
                          const std::optional<core::PinholeCamera>& camera) {
  keypoints.check_consistent("wsm::registration::prepare_view");
  cloud.check_consistent("wsm::registration::prepare_view");
  PreparedView v;
  const auto t0 = Clock::now();
  if (cloud.count_finite() >= 3) {
    std::vector<std::uint32_t> seeds;
    if (cloud.is_organized()) {
      for (const features::Keypoint3D& k : keypoints.keypoints) {
        const long u = std::lround(k.pixel.x()), row = std::lround(k.pixel.y());
        if (u < 0 || row < 0 || u >= static_cast<long>(cloud.width) || row >= static_cast<long>(cloud.height)) continue;
        const auto idx = static_cast<std::uint32_t>(static_cast<std::size_t>(row) * cloud.width + static_cast<std::size_t>(u));
        if (cloud.is_finite(idx)) seeds.push_back(idx);
      }
      // Too few keypoints to seed the extraction: its own random sample does better.
      if (seeds.size() < 50) seeds.clear();
    }
    planes::PlaneExtraction ex = planes::extract_planes(cloud, {}, params, seeds);
    v.planes = std::move(ex.planes);
  }
  v.planes_ms = ms_since(t0);
  if (cloud.is_organized()) {
    v.camera = camera;
    if (!v.camera) v.camera = core::fit_pinhole(cloud);
    if (v.camera && (static_cast<std::size_t>(v.camera->width) != cloud.width ||
                     static_cast<std::size_t>(v.camera->height) != cloud.height)) {
      throw std::invalid_argument("wsm::registration::prepare_view: the camera is not the organized cloud's size");
    }
  }
  v.keypoints = std::move(keypoints);
  v.cloud = std::move(cloud);
  return v;
}

std::vector<std::uint32_t> keypoints_on_planes(const features::KeypointSet& keypoints,
                                               std::span<const planes::ExtractedPlane> planes,
                                               const FeatureRegistrationParams& params) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < keypoints.size(); ++i) {
    const Eigen::Vector3d p = keypoints.keypoints[i].position.cast<double>();
    if (!p.allFinite()) continue;
    const double tol = params.plane_distance_m + params.noise_per_m2 * p.squaredNorm();
    for (const planes::ExtractedPlane& plane : planes) {
      // Within the bound of the plane, and on the plane's measured extent (a keypoint on the
      // far extension of a table plane is not on the table); 5 cm of margin for the hull's
      // sampling.
      if (std::abs(plane.plane.signed_distance(p)) <= tol && inside_bounds(plane.plane, p, 0.05)) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

RegistrationResult register_features(const RegistrationView& target, const RegistrationView& source,
                                     const FeatureRegistrationParams& params,
                                     const std::optional<core::Pose>& initial) {
  const auto t_start = Clock::now();
  check_params(params);
  if (target.keypoints == nullptr || source.keypoints == nullptr) {
    throw std::invalid_argument("wsm::registration: feature registration needs the keypoints of both views");
  }
  target.keypoints->check_consistent("wsm::registration::register_features (target)");
  source.keypoints->check_consistent("wsm::registration::register_features (source)");
  RegistrationResult r;
  // Fewer keypoints than the inliers a result needs can never register.
  const std::size_t needed = std::max<std::size_t>(3, params.min_inliers);
  if (target.keypoints->size() < needed || source.keypoints->size() < needed) {
    r.status = core::StatusCode::too_few_points;
    r.timing.total_ms = ms_since(t_start);
    return r;
  }
  // (i) S'_{t−1}: the target keypoints on its planes.
  std::vector<std::uint32_t> planar;
  if (params.use_planes) {
    planar = target.planar_keypoints != nullptr ? *target.planar_keypoints
                                                : keypoints_on_planes(*target.keypoints, target.planes, params);
  }
  r.planar_keypoints = planar.size();
  std::vector<std::uint32_t> all(target.keypoints->size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  // (ii)-(iii) on the planar set, then, when it is too small or gives nothing, on all keypoints.
  SubsetResult best;
  bool used_planes = false;
  LazyChecks checks{&target, &source, false, nullptr, nullptr};
  if (params.use_planes && planar.size() >= params.min_planar_keypoints) {
    best = register_subset(*target.keypoints, planar, *source.keypoints, params, initial, checks, r.timing);
    used_planes = best.ransac.found && best.ransac.inliers.size() >= params.min_inliers;
  }
  if (!used_planes) {
    SubsetResult every = register_subset(*target.keypoints, all, *source.keypoints, params, initial, checks, r.timing);
    if (!best.ransac.found || every.ransac.inliers.size() > best.ransac.inliers.size()) best = std::move(every);
  }
  r.used_planes = used_planes;
  r.matches = best.matches;
  r.hypotheses = best.hypotheses;
  r.overlap = best.overlap;
  r.free_space_violations = best.free_space;
  r.iterations = best.ransac.iterations;
  if (!best.ransac.found || best.ransac.inliers.size() < params.min_inliers) {
    r.status = core::StatusCode::not_found;
    r.inliers = best.ransac.inliers.size();
    if (initial) r.T_target_source = *initial;
    r.timing.total_ms = ms_since(t_start);
    return r;
  }
  // Refinement with the planes of both views.
  const auto t_refine = Clock::now();
  const Refinement ref = refine_with_planes(best.ransac.T_target_source, best.pairs, best.ransac.inliers,
                                            target.planes, source.planes, source.cloud, params);
  r.timing.refine_ms = ms_since(t_refine);
  r.T_target_source = ref.T_target_source;
  r.covariance = ref.covariance;
  r.plane_pairs = ref.plane_pairs;
  const std::vector<std::uint32_t> in = features::inliers_of(best.pairs, r.T_target_source, verify_params(params));
  r.inliers = r.keypoint_inliers = in.size();
  r.ransac_draws = r.iterations;
  double sq = 0;
  for (const std::uint32_t i : in) sq += (r.T_target_source * best.pairs[i].model - best.pairs[i].scene).squaredNorm();
  r.rmse_m = in.empty() ? 0 : std::sqrt(sq / static_cast<double>(in.size()));
  r.converged = true;
  r.status = core::StatusCode::ok;
  r.timing.total_ms = ms_since(t_start);
  return r;
}

RegistrationResult register_views(const RegistrationView& target, const RegistrationView& source,
                                  const RegisterParams& params, const std::optional<core::Pose>& initial) {
  const auto t_start = Clock::now();
  const bool needs_cloud = params.method != Method::features;
  if (needs_cloud && (target.cloud == nullptr || source.cloud == nullptr)) {
    throw std::invalid_argument("wsm::registration: ICP needs the points of both views");
  }
  if (params.method == Method::icp) {
    RegistrationResult r = icp(*target.cloud, *source.cloud, initial.value_or(core::Pose::Identity()), params.icp);
    r.timing.icp_ms = r.timing.total_ms;
    return r;
  }
  RegistrationResult r = register_features(target, source, params.features, initial);
  if (params.method == Method::features || r.status != core::StatusCode::ok) return r;
  IcpParams refine = params.icp;
  refine.max_correspondence_m = std::min(refine.max_correspondence_m, params.refine_icp_max_correspondence_m);
  const RegistrationResult fine = icp(*target.cloud, *source.cloud, r.T_target_source, refine);
  r.timing.icp_ms = fine.timing.total_ms;
  // ICP from a good start moves the pose by millimetres; a larger jump means it slid along
  // a degenerate surface (a lone plane), and the feature pose is kept.
  const core::Pose step = fine.T_target_source * r.T_target_source.inverse();
  const bool small_step = step.translation().norm() < 0.05 && Eigen::AngleAxisd(step.linear()).angle() < 0.09;
  if ((fine.status == core::StatusCode::ok || fine.status == core::StatusCode::not_converged) && small_step) {
    r.T_target_source = fine.T_target_source;
    r.inliers = fine.inliers;
    r.rmse_m = fine.rmse_m;
    r.covariance = fine.covariance;
    r.converged = fine.converged;
    r.iterations = fine.iterations;
  }
  r.timing.total_ms = ms_since(t_start);
  return r;
}

}  // namespace wsm::registration
