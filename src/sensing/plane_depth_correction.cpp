// SPDX-License-Identifier: BSD-3-Clause
// Online plane-based depth correction (seed 002 §V-A): the deviations of known planes' pixels
// from the planes define a correction of every pixel's depth.
#include "wsm/sensing/plane_depth_correction.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::sensing {

namespace {

using core::format_message;

constexpr const char* kFitWhere = "wsm::sensing::fit_depth_correction";
constexpr const char* kApplyWhere = "wsm::sensing::apply_depth_correction";
constexpr int kMaxTerms = 7;  // 6 monomials of degree 2 and the scale
constexpr int kHuberIterations = 5;
// Pixel monomials whose values vary by less than this (RMS left after the lower terms, in the
// normalized coordinates of [-1, 1]; 0.02 is about 6 pixels of a VGA image) cannot be told
// from the lower terms: their degree is dropped.
constexpr double kMinPixelSpread = 0.02;
// The robust scale's floor, metres: exact synthetic depth fits to float precision.
constexpr double kMinScale = 1e-6;
// A fitted scale error beyond ±50 % is not a sensor's; the fit is redone without it.
constexpr double kMaxScale = 0.5;
// Residuals of plane pixels are the sensor's noise, a small part of the selection band; when
// their robust σ exceeds this fraction of the band's half-width, the pixels are not on the
// planes (uniform over the band gives 0.74 of it, noise of 1 % of 1 m in a ±8 cm band 0.08).
constexpr double kMaxBandScatter = 0.25;

int monomial_count(int degree) { return (degree + 1) * (degree + 2) / 2; }

double normalized(double coordinate, int size) {
  return size > 1 ? 2 * coordinate / (size - 1) - 1 : 0.0;
}

// The monomials 1; x, y; x², xy, y² up to `degree`.
std::array<double, 6> monomials(double x, double y) { return {1.0, x, y, x * x, x * y, y * y}; }

bool valid_depth(float z) { return std::isfinite(z) && z > 0; }

void check_params(const DepthCorrectionParams& p) {
  auto fail = [](const char* name, double value, const char* rule) {
    throw std::invalid_argument(format_message(kFitWhere, "params.", name, "=", value, " ", rule));
  };
  if (p.degree < 0 || p.degree > 2) fail("degree", p.degree, "must be 0, 1 or 2");
  if (!(std::isfinite(p.select_tolerance_m) && p.select_tolerance_m > 0)) {
    fail("select_tolerance_m", p.select_tolerance_m, "must be finite and > 0");
  }
  if (!(std::isfinite(p.select_tolerance_per_m) && p.select_tolerance_per_m >= 0)) {
    fail("select_tolerance_per_m", p.select_tolerance_per_m, "must be finite and >= 0");
  }
  if (!(p.max_incidence_rad >= 0 && p.max_incidence_rad < std::numbers::pi / 2)) {
    fail("max_incidence_rad", p.max_incidence_rad, "must be in [0, pi/2)");
  }
  if (!(std::isfinite(p.min_depth_spread_m) && p.min_depth_spread_m > 0)) {
    fail("min_depth_spread_m", p.min_depth_spread_m, "must be finite and > 0");
  }
  if (!(std::isfinite(p.inlier_sigmas) && p.inlier_sigmas > 0)) {
    fail("inlier_sigmas", p.inlier_sigmas, "must be finite and > 0");
  }
  if (p.max_iterations < 1) fail("max_iterations", p.max_iterations, "must be >= 1");
}

void check_depth(const char* where, const core::ImageF32& depth, int width, int height,
                 const char* whose) {
  if (depth.channels != 1) {
    throw std::invalid_argument(
        format_message(where, "depth has ", depth.channels, " channels, expected 1 (metres)"));
  }
  if (depth.width != width || depth.height != height) {
    throw std::invalid_argument(format_message(where, "depth is ", depth.width, "x", depth.height,
                                               " but ", whose, " is ", width, "x", height));
  }
  if (depth.data.size() != depth.pixel_count()) {
    throw std::invalid_argument(format_message(where, "depth holds ", depth.data.size(),
                                               " values, not ", depth.width, "x", depth.height));
  }
}

void check_plane(const core::Plane& plane, std::size_t frame, std::size_t index) {
  if (!plane.normal.allFinite() || !std::isfinite(plane.offset) ||
      std::abs(plane.normal.norm() - 1) > 1e-6) {
    throw std::invalid_argument(format_message(
        kFitWhere, "frames[", frame, "].planes[", index, "] has normal (", plane.normal.x(), ", ",
        plane.normal.y(), ", ", plane.normal.z(), ") and d=", plane.offset,
        ": give a finite unit normal and a finite offset (camera frame)"));
  }
}

// Whether the plane point `p` lies inside the plane's convex hull (counter-clockwise seen from
// the normal's side).
bool inside_hull(const core::Plane& plane, const Eigen::Vector3d& p) {
  const auto& hull = plane.bounds.hull;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector3d& a = hull[i];
    const Eigen::Vector3d& b = hull[(i + 1) % hull.size()];
    if ((b - a).cross(p - a).dot(plane.normal) < -1e-9) return false;
  }
  return true;
}

/// One selected pixel: its normalized coordinates, measured and predicted depth.
struct Sample {
  std::uint32_t frame = 0, plane = 0;
  int u = 0, v = 0;
  double x = 0, y = 0;  ///< normalized pixel coordinates
  double z_measured = 0, z_plane = 0;
};

// The regressors of a sample: the monomials, then the plane depth for the scale.
int regressors(const Sample& s, int degree, bool scale, std::array<double, kMaxTerms>& phi) {
  const auto m = monomials(s.x, s.y);
  const int k = monomial_count(degree);
  for (int i = 0; i < k; ++i) phi[static_cast<std::size_t>(i)] = m[static_cast<std::size_t>(i)];
  if (scale) phi[static_cast<std::size_t>(k)] = s.z_plane;
  return k + (scale ? 1 : 0);
}

// RMS of each regressor left after the ones before it (the diagonal of the Cholesky factor of
// their mean Gram matrix): how much of it the earlier terms cannot explain.
std::vector<double> unexplained_rms(const std::vector<Sample>& samples, int degree, bool scale) {
  const int terms = monomial_count(degree) + (scale ? 1 : 0);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(terms, terms);
  std::array<double, kMaxTerms> phi{};
  for (const Sample& s : samples) {
    regressors(s, degree, scale, phi);
    for (int i = 0; i < terms; ++i) {
      for (int j = 0; j <= i; ++j)
        gram(i, j) += phi[static_cast<std::size_t>(i)] * phi[static_cast<std::size_t>(j)];
    }
  }
  gram /= static_cast<double>(samples.size());
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(terms, terms);
  std::vector<double> rms(static_cast<std::size_t>(terms), 0.0);
  for (int j = 0; j < terms; ++j) {
    double d = gram(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    l(j, j) = std::sqrt(std::max(d, 0.0));
    rms[static_cast<std::size_t>(j)] = l(j, j);
    for (int i = j + 1; i < terms; ++i) {
      double e = gram(i, j);
      for (int k = 0; k < j; ++k) e -= l(i, k) * l(j, k);
      l(i, j) = l(j, j) > 0 ? e / l(j, j) : 0.0;
    }
  }
  return rms;
}

double median_of(std::vector<double>& values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

struct Solve {
  Eigen::VectorXd theta;
  double sigma = 0;  ///< robust scale of the last residuals
  int iterations = 0;
  bool converged = false;
};

// IRLS of the residual model measured − plane = Φθ: Huber weights first (from θ = 0, robust to
// a start far off), then Tukey's biweight, which gives gross outliers (objects on a plane,
// flying pixels) no weight at all; the scale is 1.4826 × the median absolute residual.
Solve solve(const std::vector<Sample>& samples, int degree, bool scale, int max_iterations) {
  const int terms = monomial_count(degree) + (scale ? 1 : 0);
  Solve out;
  out.theta = Eigen::VectorXd::Zero(terms);
  std::vector<double> residual(samples.size()), abs_residual(samples.size());
  std::array<double, kMaxTerms> phi{};
  auto evaluate = [&](const Eigen::VectorXd& theta) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const int k = regressors(samples[i], degree, scale, phi);
      double fit = 0;
      for (int j = 0; j < k; ++j) fit += phi[static_cast<std::size_t>(j)] * theta(j);
      residual[i] = samples[i].z_measured - samples[i].z_plane - fit;
      abs_residual[i] = std::abs(residual[i]);
    }
    std::vector<double> copy = abs_residual;
    return std::max(1.4826 * median_of(copy), kMinScale);
  };
  out.sigma = evaluate(out.theta);
  for (int it = 1; it <= max_iterations; ++it) {
    const bool huber = it <= kHuberIterations;
    const double c = (huber ? 1.345 : 4.685) * out.sigma;
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(terms, terms);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(terms);
    double weight_sum = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double a = abs_residual[i];
      double w;
      if (huber) {
        w = a <= c ? 1.0 : c / a;
      } else {
        const double t = a / c;
        w = t < 1 ? (1 - t * t) * (1 - t * t) : 0.0;
      }
      if (w <= 0) continue;
      regressors(samples[i], degree, scale, phi);
      const double target = samples[i].z_measured - samples[i].z_plane;
      for (int r = 0; r < terms; ++r) {
        const double wr = w * phi[static_cast<std::size_t>(r)];
        rhs(r) += wr * target;
        for (int q = 0; q <= r; ++q) normal(r, q) += wr * phi[static_cast<std::size_t>(q)];
      }
      weight_sum += w;
    }
    if (weight_sum <= 0) break;
    normal = normal.selfadjointView<Eigen::Lower>();
    const Eigen::VectorXd next = normal.ldlt().solve(rhs);
    if (!next.allFinite()) break;
    // The change of the fitted depth it makes at most (|monomials| ≤ 1; the scale term at the
    // largest plane depth), metres.
    double change = 0;
    const int k = monomial_count(degree);
    for (int j = 0; j < k; ++j) change += std::abs(next(j) - out.theta(j));
    if (scale) {
      double z_max = 0;
      for (const Sample& s : samples) z_max = std::max(z_max, s.z_plane);
      change += std::abs(next(k) - out.theta(k)) * z_max;
    }
    out.theta = next;
    out.iterations = it;
    out.sigma = evaluate(out.theta);
    if (!huber && change < 1e-7) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace

double DepthCorrectionModel::offset_at(double u, double v, double z_m) const {
  const auto m = monomials(normalized(u, width), normalized(v, height));
  double dz = scale * z_m;
  for (std::size_t k = 0; k < coefficients.size() && k < m.size(); ++k)
    dz += coefficients[k] * m[k];
  return dz;
}

double DepthCorrectionModel::correct(double u, double v, double z_measured_m) const {
  return (z_measured_m - offset_at(u, v, 0.0)) / (1 + scale);
}

DepthCorrectionFit fit_depth_correction(std::span<const PlaneDepthFrame> frames,
                                        const core::PinholeCamera& camera,
                                        const DepthCorrectionParams& params) {
  check_params(params);
  camera.validate(kFitWhere);
  if (frames.empty()) {
    throw std::invalid_argument(format_message(kFitWhere,
                                               "no frames: give at least one depth "
                                               "image with its known planes"));
  }
  for (std::size_t f = 0; f < frames.size(); ++f) {
    check_depth(kFitWhere, frames[f].depth, camera.width, camera.height, "the camera");
    for (std::size_t k = 0; k < frames[f].planes.size(); ++k)
      check_plane(frames[f].planes[k], f, k);
  }

  DepthCorrectionFit fit;
  fit.model.width = camera.width;
  fit.model.height = camera.height;
  fit.model.degree = 0;
  fit.model.coefficients = {0.0};

  // Selection: each valid pixel goes to the plane whose predicted depth is nearest its
  // measurement, when that lies within the band.
  const double cos_max = std::cos(params.max_incidence_rad);
  std::vector<Sample> samples;
  std::vector<std::size_t> candidates_of;  // per (frame, plane), flattened
  std::vector<std::size_t> first_plane(frames.size() + 1, 0);
  for (std::size_t f = 0; f < frames.size(); ++f)
    first_plane[f + 1] = first_plane[f] + frames[f].planes.size();
  candidates_of.assign(first_plane.back(), 0);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const PlaneDepthFrame& frame = frames[f];
    if (frame.planes.empty()) continue;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const float zm = frame.depth.at(u, v);
        if (!valid_depth(zm)) continue;
        const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
        const double ray_norm = ray.norm();
        double best = std::numeric_limits<double>::infinity();
        Sample s;
        for (std::size_t k = 0; k < frame.planes.size(); ++k) {
          const core::Plane& plane = frame.planes[k];
          const double along = plane.normal.dot(ray);
          if (std::abs(along) < cos_max * ray_norm || along == 0) continue;  // grazing, parallel
          const double z_plane = -plane.offset / along;
          if (!(z_plane > 0)) continue;  // behind the camera
          if (params.use_bounds && plane.has_bounds && plane.bounds.hull.size() >= 3 &&
              !inside_hull(plane, z_plane * ray)) {
            continue;
          }
          const double e = std::abs(zm - z_plane);
          if (e > params.select_tolerance_m + params.select_tolerance_per_m * z_plane || e >= best)
            continue;
          best = e;
          s = {static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(k), u,  v,
               normalized(u, camera.width),   normalized(v, camera.height),  zm, z_plane};
        }
        if (std::isfinite(best)) {
          samples.push_back(s);
          ++candidates_of[first_plane[f] + s.plane];
        }
      }
    }
  }
  fit.candidates = samples.size();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::size_t k = 0; k < frames[f].planes.size(); ++k) {
      PlaneSupport ps;
      ps.frame = f;
      ps.plane = k;
      ps.candidates = candidates_of[first_plane[f] + k];
      if (ps.candidates == 0) {
        fit.notes.push_back(format_message("", "frame ", f, " plane ", k,
                                           ": no pixels (not in view, every ray meets it at more "
                                           "than max_incidence_rad, or no depth within the band)"));
      }
      fit.planes.push_back(ps);
    }
  }
  if (samples.size() < params.min_pixels || samples.empty()) {
    fit.status = {core::StatusCode::too_few_points,
                  format_message("", samples.size(), " pixels lie on the known planes, ",
                                 params.min_pixels, " needed")};
    return fit;
  }

  // Terms the pixels cannot determine: the polynomial's degree while a monomial is explained
  // by the lower ones; then the scale when the depths are (one plane seen at one depth).
  int degree = params.degree;
  while (degree > 0) {
    const std::vector<double> rms = unexplained_rms(samples, degree, false);
    if (*std::min_element(rms.begin(), rms.end()) >= kMinPixelSpread) break;
    fit.notes.push_back(format_message("", "degree ", degree,
                                       " dropped: the plane pixels do not spread over the image "
                                       "enough to fix its terms"));
    --degree;
  }
  bool scale = params.fit_scale;
  {
    const std::vector<double> rms = unexplained_rms(samples, degree, true);
    fit.depth_spread_m = rms.back();
    if (scale && fit.depth_spread_m < params.min_depth_spread_m) {
      fit.notes.push_back(format_message(
          "", "scale term dropped: the plane pixels' depths vary by ", fit.depth_spread_m,
          " m RMS beyond what the pixel polynomial explains (min_depth_spread_m=",
          params.min_depth_spread_m, "), so a scale error cannot be told from an offset"));
      scale = false;
    }
  }
  const std::size_t terms = static_cast<std::size_t>(monomial_count(degree) + (scale ? 1 : 0));
  if (samples.size() < 4 * terms) {
    fit.status = {core::StatusCode::too_few_points,
                  format_message("", samples.size(), " plane pixels for ", terms, " terms")};
    return fit;
  }

  Solve sol = solve(samples, degree, scale, params.max_iterations);
  if (scale && std::abs(sol.theta(sol.theta.size() - 1)) > kMaxScale) {
    fit.notes.push_back(
        format_message("", "scale term dropped: the fit gave s=", sol.theta(sol.theta.size() - 1),
                       ", not a plausible scale error"));
    scale = false;
    sol = solve(samples, degree, scale, params.max_iterations);
  }
  if (!sol.theta.allFinite()) {
    fit.status = {core::StatusCode::not_converged, "the least-squares system is singular"};
    return fit;
  }

  // Pixels of a known plane fit within the sensor's noise; pixels that only cross the band
  // (a plane given in the wrong frame, or not in the scene) scatter over all of it.
  std::vector<double> plane_depths;
  plane_depths.reserve(samples.size());
  for (const Sample& smp : samples) plane_depths.push_back(smp.z_plane);
  const double typical_depth = median_of(plane_depths);
  const double band = params.select_tolerance_m + params.select_tolerance_per_m * typical_depth;
  if (sol.sigma > kMaxBandScatter * band) {
    fit.status = {
        core::StatusCode::not_found,
        format_message("", "the selected pixels scatter over the selection band (robust sigma ",
                       1e3 * sol.sigma, " mm of a +-", 1e3 * band, " mm band at ", typical_depth,
                       " m): the known planes do not match the depth (wrong frame or pose?)")};
    return fit;
  }

  const int k = monomial_count(degree);
  fit.degree = degree;
  fit.scale_fitted = scale;
  fit.iterations = sol.iterations;
  fit.model.degree = degree;
  fit.model.coefficients.assign(sol.theta.data(), sol.theta.data() + k);
  fit.model.scale = scale ? sol.theta(k) : 0.0;
  fit.status =
      sol.converged
          ? core::Status{}
          : core::Status{core::StatusCode::not_converged,
                         format_message("", "IRLS stopped after ", sol.iterations, " iterations")};

  // Inliers of the final model and the residuals before and after, per plane and in all.
  const double inlier_limit = params.inlier_sigmas * sol.sigma;
  std::vector<double> before2(fit.planes.size(), 0.0), after2(fit.planes.size(), 0.0);
  double all_before2 = 0, all_after2 = 0;
  for (const Sample& s : samples) {
    const double u = s.u, v = s.v;
    const double before = s.z_measured - s.z_plane;
    const double after = fit.model.correct(u, v, s.z_measured) - s.z_plane;
    const double residual = before - fit.model.offset_at(u, v, s.z_plane);
    if (std::abs(residual) > inlier_limit) continue;
    const std::size_t p = first_plane[s.frame] + s.plane;
    ++fit.planes[p].inliers;
    before2[p] += before * before;
    after2[p] += after * after;
    all_before2 += before * before;
    all_after2 += after * after;
    ++fit.inliers;
  }
  for (std::size_t p = 0; p < fit.planes.size(); ++p) {
    const double count = static_cast<double>(fit.planes[p].inliers);
    if (count > 0) {
      fit.planes[p].rms_before_m = std::sqrt(before2[p] / count);
      fit.planes[p].rms_after_m = std::sqrt(after2[p] / count);
    }
  }
  if (fit.inliers > 0) {
    fit.rms_before_m = std::sqrt(all_before2 / static_cast<double>(fit.inliers));
    fit.rms_after_m = std::sqrt(all_after2 / static_cast<double>(fit.inliers));
  }

  // The correction's size over every valid pixel of the fit frames.
  std::vector<double> dz;
  for (const PlaneDepthFrame& frame : frames) {
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const float zm = frame.depth.at(u, v);
        if (valid_depth(zm)) dz.push_back(std::abs(zm - fit.model.correct(u, v, zm)));
      }
    }
  }
  if (!dz.empty()) {
    fit.max_abs_correction_m = *std::max_element(dz.begin(), dz.end());
    fit.median_abs_correction_m = median_of(dz);
  }
  return fit;
}

CorrectedDepth apply_depth_correction(const core::ImageF32& depth,
                                      const DepthCorrectionModel& model) {
  if (model.width <= 0 || model.height <= 0) {
    throw std::invalid_argument(format_message(kApplyWhere, "the model's image size ", model.width,
                                               "x", model.height,
                                               " must be positive (fit it first)"));
  }
  if (model.degree < 0 || model.degree > 2 ||
      model.coefficients.size() != static_cast<std::size_t>(monomial_count(model.degree))) {
    throw std::invalid_argument(format_message(
        kApplyWhere, "model of degree ", model.degree, " has ", model.coefficients.size(),
        " coefficients: degree must be 0, 1 or 2 with 1, 3 or 6 coefficients"));
  }
  const bool finite = std::all_of(model.coefficients.begin(), model.coefficients.end(),
                                  [](double c) { return std::isfinite(c); });
  if (!finite || !std::isfinite(model.scale) || !(1 + model.scale > 0)) {
    throw std::invalid_argument(format_message(kApplyWhere, "model has scale s=", model.scale,
                                               " or coefficients that are not finite; need "
                                               "finite values and 1 + s > 0"));
  }
  check_depth(kApplyWhere, depth, model.width, model.height, "the model");
  CorrectedDepth out;
  out.depth = core::ImageF32(depth.width, depth.height, 1, std::numeric_limits<float>::quiet_NaN());
  std::vector<double> dz;
  dz.reserve(depth.pixel_count());
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float zm = depth.at(u, v);
      if (!valid_depth(zm)) continue;
      const double z = model.correct(u, v, zm);
      if (!(z > 0)) continue;
      out.depth.at(u, v) = static_cast<float>(z);
      dz.push_back(std::abs(z - zm));
    }
  }
  if (!dz.empty()) {
    out.max_abs_correction_m = *std::max_element(dz.begin(), dz.end());
    out.median_abs_correction_m = median_of(dz);
  }
  return out;
}

}  // namespace wsm::sensing
