// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/primitives.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wsm::grasp {

std::string_view to_string(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::box: return "box";
    case PrimitiveType::cylinder: return "cylinder";
    case PrimitiveType::sphere: return "sphere";
  }
  return "unknown";
}

namespace {

std::vector<Eigen::Vector3d> finite_points(const std::vector<Eigen::Vector3d>& points, const PrimitiveFitParams& params,
                                           const char* where) {
  if (params.min_points < 4 || !(params.surface_band_m > 0) || params.refine_iterations < 0) {
    throw std::invalid_argument(std::string("[") + where +
                                "] min_points must be >= 4, surface_band_m > 0 and refine_iterations >= 0");
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (p.allFinite()) out.push_back(p);
  }
  if (out.size() < params.min_points) {
    throw std::invalid_argument(std::string("[") + where + "] " + std::to_string(out.size()) +
                                " finite points, fewer than the " + std::to_string(params.min_points) + " needed");
  }
  return out;
}

struct Principal {
  Eigen::Vector3d mean;
  Eigen::Matrix3d axes;  ///< columns, by decreasing variance, right-handed
  Eigen::Vector3d variances;
};

Principal principal_axes(const std::vector<Eigen::Vector3d>& points, const char* where) {
  Principal pc;
  pc.mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) pc.mean += p;
  pc.mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - pc.mean) * (p - pc.mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  // Eigen sorts increasing; reverse to decreasing.
  for (int k = 0; k < 3; ++k) {
    pc.axes.col(k) = eig.eigenvectors().col(2 - k);
    pc.variances[k] = eig.eigenvalues()[2 - k];
  }
  if (pc.axes.determinant() < 0) pc.axes.col(2) *= -1;
  if (!(pc.variances[1] > 1e-12 * pc.variances[0]) || !(pc.variances[0] > 0)) {
    throw std::invalid_argument(std::string("[") + where + "] the points lie on a line (or a point): no primitive fits");
  }
  return pc;
}

// The mean of the values within `band` of the largest (or, with `low`, the smallest).
double band_mean(const std::vector<double>& v, double band, bool low) {
  const double extreme = low ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
  double sum = 0;
  int n = 0;
  for (const double x : v) {
    if (std::abs(x - extreme) <= band) {
      sum += x;
      ++n;
    }
  }
  return sum / n;
}

double rms_distance(const Primitive& primitive, const std::vector<Eigen::Vector3d>& points) {
  double sum = 0;
  for (const auto& p : points) {
    const double d = surface_distance(primitive, p);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(points.size()));
}

// The box with the given axes: each face at the band mean of the points' coordinates.
Primitive box_with_axes(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes, const Eigen::Vector3d& origin,
                        double band) {
  std::vector<double> c[3];
  for (auto& v : c) v.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * (p - origin);
    for (int k = 0; k < 3; ++k) c[k].push_back(q[k]);
  }
  Primitive box;
  box.type = PrimitiveType::box;
  Eigen::Vector3d centre_local;
  for (int k = 0; k < 3; ++k) {
    const double hi = band_mean(c[k], band, false), lo = band_mean(c[k], band, true);
    box.size[k] = std::max(0.0, hi - lo);
    centre_local[k] = 0.5 * (hi + lo);
  }
  box.T_frame_primitive.linear() = axes;
  box.T_frame_primitive.translation() = origin + axes * centre_local;
  box.points = points.size();
  return box;
}

Eigen::Matrix3d rotated(const Eigen::Matrix3d& axes, int about, double angle) {
  return axes * Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(about)).toRotationMatrix();
}

// A frame whose z is `axis`.
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// The cylinder about `axis` through `centre_guess`: circle fit on the side points, caps from the
// axial band means; Gauss-Newton over the axis tilt, the centre and the radius.
Primitive cylinder_about(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d axis, Eigen::Vector3d centre,
                         const PrimitiveFitParams& params) {
  // Side points: not within the band of the caps.
  const auto axial_range = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& c, double& lo, double& hi) {
    std::vector<double> h;
    h.reserve(points.size());
    for (const auto& p : points) h.push_back(a.dot(p - c));
    lo = band_mean(h, params.surface_band_m, true);
    hi = band_mean(h, params.surface_band_m, false);
  };
  double lo = 0, hi = 0;
  axial_range(axis, centre, lo, hi);
  std::vector<Eigen::Vector3d> side;
  for (const auto& p : points) {
    const double h = axis.dot(p - centre);
    if (h > lo + 1.5 * params.surface_band_m && h < hi - 1.5 * params.surface_band_m) side.push_back(p);
  }
  if (side.size() < 8) side = points;  // a flat disc: fit the rim from every point
  // Algebraic circle fit across the axis (Kasa): u² + v² + D u + E v + F = 0.
  Eigen::Matrix3d R = frame_with_z(axis);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& p : side) {
    const Eigen::Vector3d q = R.transpose() * (p - centre);
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    A += row * row.transpose();
    b -= row * (q.x() * q.x() + q.y() * q.y());
  }
  const Eigen::Vector3d def = A.ldlt().solve(b);
  const Eigen::Vector2d c2(-def[0] / 2, -def[1] / 2);
  double radius = std::sqrt(std::max(1e-12, c2.squaredNorm() - def[2]));
  centre += R.col(0) * c2.x() + R.col(1) * c2.y();
  // Geometric refinement: parameters (tilt about x, tilt about y, centre u, centre v, radius).
  const auto residuals = [&](const Eigen::Matrix<double, 5, 1>& x) {
    const Eigen::Vector3d a = (R * Eigen::Vector3d(x[0], x[1], 1.0)).normalized();
    const Eigen::Vector3d c = centre + R.col(0) * x[2] + R.col(1) * x[3];
    Eigen::VectorXd r(static_cast<Eigen::Index>(side.size()));
    for (std::size_t k = 0; k < side.size(); ++k) {
      const Eigen::Vector3d d = side[k] - c;
      r[static_cast<Eigen::Index>(k)] = (d - a * a.dot(d)).norm() - (radius + x[4]);
    }
    return r;
  };
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::VectorXd r = residuals(x);
  for (int it = 0; it < params.refine_iterations; ++it) {
    Eigen::MatrixXd J(r.size(), 5);
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> xh = x;
      xh[k] += 1e-7;
      J.col(k) = (residuals(xh) - r) / 1e-7;
    }
    Eigen::Matrix<double, 5, 5> H = J.transpose() * J;
    H.diagonal() *= 1.0 + 1e-6;
    const Eigen::Matrix<double, 5, 1> step = H.ldlt().solve(-J.transpose() * r);
    if (!step.allFinite()) break;
    const Eigen::VectorXd r_new = residuals(x + step);
    if (r_new.squaredNorm() >= r.squaredNorm()) break;
    x += step;
    r = r_new;
    if (step.norm() < 1e-10) break;
  }
  axis = (R * Eigen::Vector3d(x[0], x[1], 1.0)).normalized();
  centre += R.col(0) * x[2] + R.col(1) * x[3];
  radius += x[4];
  axial_range(axis, centre, lo, hi);
  Primitive cyl;
  cyl.type = PrimitiveType::cylinder;
  cyl.T_frame_primitive.linear() = frame_with_z(axis);
  cyl.T_frame_primitive.translation() = centre + axis * (0.5 * (lo + hi));
  cyl.size = Eigen::Vector3d(2 * radius, 2 * radius, std::max(0.0, hi - lo));
  cyl.points = points.size();
  return cyl;
}

}  // namespace

double signed_distance(const Primitive& primitive, const Eigen::Vector3d& p) {
  // The inverse of a rigid pose, without forming it: the hot loop of every fit's error.
  const Eigen::Vector3d q =
      primitive.T_frame_primitive.linear().transpose() * (p - primitive.T_frame_primitive.translation());
  const Eigen::Vector3d half = primitive.size / 2;
  switch (primitive.type) {
    case PrimitiveType::box: {
      const Eigen::Vector3d d = q.cwiseAbs() - half;
      const double outside = d.cwiseMax(0.0).norm();
      return outside > 0 ? outside : d.maxCoeff();
    }
    case PrimitiveType::cylinder: {
      const double dr = std::hypot(q.x(), q.y()) - half.x(), dh = std::abs(q.z()) - half.z();
      if (dr > 0 || dh > 0) return std::hypot(std::max(dr, 0.0), std::max(dh, 0.0));
      return std::max(dr, dh);
    }
    case PrimitiveType::sphere: return q.norm() - half.x();
  }
  return 0;
}

double extent_along(const Primitive& primitive, const Eigen::Vector3d& d) {
  const double n = d.norm();
  if (!d.allFinite() || !(n > 0)) return 0;
  const Eigen::Vector3d u = primitive.T_frame_primitive.linear().transpose() * (d / n);
  switch (primitive.type) {
    case PrimitiveType::box: return u.cwiseAbs().dot(primitive.size);
    case PrimitiveType::cylinder: {
      const double along = std::min(1.0, std::abs(u.z()));
      return along * primitive.size.z() + std::sqrt(1 - along * along) * primitive.size.x();
    }
    case PrimitiveType::sphere: return primitive.size.x();
  }
  return 0;
}

double surface_distance(const Primitive& primitive, const Eigen::Vector3d& p) {
  return std::abs(signed_distance(primitive, p));
}

Primitive fit_box(const std::vector<Eigen::Vector3d>& input, const PrimitiveFitParams& params) {
  const auto points = finite_points(input, params, "wsm::grasp::fit_box");
  const Principal pc = principal_axes(points, "wsm::grasp::fit_box");
  Eigen::Matrix3d axes = pc.axes;
  Primitive best = box_with_axes(points, axes, pc.mean, params.surface_band_m);
  best.rms_m = rms_distance(best, points);
  // Principal axes are only a start (a cube's are arbitrary): turn about each axis, coarse to
  // fine, while the surface error falls.
  for (const double step : {0.2, 0.1, 0.05, 0.025, 0.0125, 0.006, 0.003, 0.0015}) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int about = 0; about < 3; ++about) {
        for (const double sign : {1.0, -1.0}) {
          const Eigen::Matrix3d trial_axes = rotated(axes, about, sign * step);
          Primitive trial = box_with_axes(points, trial_axes, pc.mean, params.surface_band_m);
          trial.rms_m = rms_distance(trial, points);
          if (trial.rms_m < best.rms_m - 1e-12) {
            best = trial;
            axes = trial_axes;
            improved = true;
          }
        }
      }
    }
  }
  return best;
}

Primitive fit_cylinder(const std::vector<Eigen::Vector3d>& input, const PrimitiveFitParams& params) {
  const auto points = finite_points(input, params, "wsm::grasp::fit_cylinder");
  const Principal pc = principal_axes(points, "wsm::grasp::fit_cylinder");
  Primitive best;
  best.rms_m = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    Primitive c = cylinder_about(points, pc.axes.col(k), pc.mean, params);
    if (!c.size.allFinite()) continue;
    c.rms_m = rms_distance(c, points);
    if (c.rms_m < best.rms_m) best = c;
  }
  if (!std::isfinite(best.rms_m)) throw std::invalid_argument("[wsm::grasp::fit_cylinder] no cylinder fits the points");
  return best;
}

Primitive fit_sphere(const std::vector<Eigen::Vector3d>& input, const PrimitiveFitParams& params) {
  const auto points = finite_points(input, params, "wsm::grasp::fit_sphere");
  (void)principal_axes(points, "wsm::grasp::fit_sphere");
  // Algebraic: |p|² + D·p + G = 0.
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  for (const auto& p0 : points) {
    const Eigen::Vector3d p = p0 - mean;
    const Eigen::Vector4d row(p.x(), p.y(), p.z(), 1.0);
    A += row * row.transpose();
    b -= row * p.squaredNorm();
  }
  const Eigen::Vector4d s = A.ldlt().solve(b);
  Eigen::Vector3d c = mean - s.head<3>() / 2;
  double r = std::sqrt(std::max(1e-12, (s.head<3>() / 2).squaredNorm() - s[3]));
  // Geometric Gauss-Newton: residual |p − c| − r.
  for (int it = 0; it < params.refine_iterations; ++it) {
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - c;
      const double n = d.norm();
      if (!(n > 0)) continue;
      const Eigen::Vector4d j(-d.x() / n, -d.y() / n, -d.z() / n, -1.0);
      H += j * j.transpose();
      g += j * (n - r);
    }
    const Eigen::Vector4d step = H.ldlt().solve(-g);
    if (!step.allFinite()) break;
    c += step.head<3>();
    r += step[3];
    if (step.norm() < 1e-12) break;
  }
  Primitive sphere;
  sphere.type = PrimitiveType::sphere;
  sphere.T_frame_primitive.translation() = c;
  sphere.size = Eigen::Vector3d::Constant(2 * std::abs(r));
  sphere.points = points.size();
  sphere.rms_m = rms_distance(sphere, points);
  return sphere;
}

std::vector<Primitive> fit_primitives(const std::vector<Eigen::Vector3d>& points, const PrimitiveFitParams& params) {
  std::vector<Primitive> fits{fit_box(points, params), fit_cylinder(points, params), fit_sphere(points, params)};
  const auto score = [](const Primitive& p) { return p.type == PrimitiveType::box ? p.rms_m : p.rms_m / 0.9; };
  std::stable_sort(fits.begin(), fits.end(), [&](const Primitive& a, const Primitive& b) { return score(a) < score(b); });
  return fits;
}

}  // namespace wsm::grasp
