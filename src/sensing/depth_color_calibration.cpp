// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/depth_color_calibration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "calibration_cv.h"

namespace wsm::sensing {

std::string_view to_string(DepthColorMethod method) {
  return method == DepthColorMethod::board_poses ? "board_poses" : "depth_points";
}

DepthColorMethod parse_depth_color_method(std::string_view name) {
  if (name == "depth_points") return DepthColorMethod::depth_points;
  if (name == "board_poses") return DepthColorMethod::board_poses;
  throw std::invalid_argument("depth-to-colour method '" + std::string(name) + "' is unknown; use depth_points or board_poses");
}

namespace {

// Bilinear depth at a sub-pixel position, only between 4 valid neighbours of similar depth:
// a corner next to a depth edge or a hole gives nothing rather than a mixed depth.
double depth_at(const core::ImageF32& depth, double u, double v, double max_step) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.width || v0 + 1 >= depth.height) return std::nan("");
  const double a = depth.at(u0, v0), b = depth.at(u0 + 1, v0), c = depth.at(u0, v0 + 1), d = depth.at(u0 + 1, v0 + 1);
  if (!(std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && std::isfinite(d)) || a <= 0 || b <= 0 || c <= 0 ||
      d <= 0) {
    return std::nan("");
  }
  if (std::max({a, b, c, d}) - std::min({a, b, c, d}) > max_step) return std::nan("");
  const double fu = u - u0, fv = v - v0;
  return (1 - fv) * ((1 - fu) * a + fu * b) + fv * ((1 - fu) * c + fu * d);
}

struct Common {
  std::size_t view = 0;
  PatternDetection color, depth;
};

}  // namespace

DepthColorCalibration calibrate_depth_to_color(const std::vector<DepthColorView>& views, const PatternSpec& spec,
                                               const io::CameraInfo& color_camera, const io::CameraInfo& depth_camera,
                                               const DepthColorParams& params) {
  spec.validate("wsm::calibrate_depth_to_color");
  color_camera.camera.validate("wsm::calibrate_depth_to_color colour camera");
  depth_camera.camera.validate("wsm::calibrate_depth_to_color depth camera");
  if (params.min_views < 1 || !(params.max_depth_step_m > 0) || !(params.outlier_factor > 1)) {
    throw std::invalid_argument(
        "[wsm::calibrate_depth_to_color] min_views must be >= 1, max_depth_step_m > 0 and outlier_factor > 1");
  }
  const auto board = spec.object_points();
  DepthColorCalibration result;
  result.method = params.method;
  result.views.resize(views.size());

  std::vector<Common> common;
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < views.size(); ++k) {
    result.views[k].name = views[k].name;
    result.views[k].used = false;
    const auto& v = views[k];
    Common c;
    c.view = k;
    if (v.color.found && v.depth.found) {
      check_detection(v.color, board.size(), v.name + " (colour)", color_camera.camera.width, color_camera.camera.height);
      check_detection(v.depth, board.size(), v.name + " (depth)", depth_camera.camera.width, depth_camera.camera.height);
      for (std::size_t a = 0; a < v.color.ids.size(); ++a) {
        for (std::size_t b = 0; b < v.depth.ids.size(); ++b) {
          if (v.color.ids[a] != v.depth.ids[b]) continue;
          c.color.ids.push_back(v.color.ids[a]);
          c.color.image_points.push_back(v.color.image_points[a]);
          c.depth.ids.push_back(v.depth.ids[b]);
          c.depth.image_points.push_back(v.depth.image_points[b]);
        }
      }
    }
    if (c.color.ids.size() < 6) {
      missing.push_back(v.name);
      continue;
    }
    c.color.found = c.depth.found = true;
    if (params.method == DepthColorMethod::depth_points &&
        (v.depth_m.width != depth_camera.camera.width || v.depth_m.height != depth_camera.camera.height ||
         v.depth_m.channels != 1)) {
      throw std::invalid_argument("[wsm::calibrate_depth_to_color] " + v.name + ": the depth image is " +
                                  std::to_string(v.depth_m.width) + "x" + std::to_string(v.depth_m.height) +
                                  ", the depth camera " + std::to_string(depth_camera.camera.width) + "x" +
                                  std::to_string(depth_camera.camera.height));
    }
    common.push_back(std::move(c));
  }
  if (static_cast<int>(common.size()) < params.min_views) {
    throw std::invalid_argument("[wsm::calibrate_depth_to_color] the board was found by both cameras in " +
                                std::to_string(common.size()) + " of " + std::to_string(views.size()) +
                                " views, fewer than " + std::to_string(params.min_views) +
                                (missing.empty() ? std::string() : "; not in both: " + join_names(missing)));
  }

  // A start for both methods: each view's board poses give T_color_depth directly.
  std::vector<core::Pose> per_view;
  for (const auto& c : common) {
    const auto in_color = estimate_board_pose(c.color, spec, color_camera).T_camera_board;
    const auto in_depth = estimate_board_pose(c.depth, spec, depth_camera).T_camera_board;
    per_view.push_back(in_color * in_depth.inverse());
  }
  core::Pose T_color_depth = mean_pose(per_view);
  const cv::Mat Kc = camera_matrix(color_camera.camera), Dc = distortion_of(color_camera);
  const cv::Mat Kd = camera_matrix(depth_camera.camera), Dd = distortion_of(depth_camera);

  if (params.method == DepthColorMethod::board_poses) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> in_depth, in_color;
    for (const auto& c : common) {
      object.push_back(object_points_of(c.depth, board));
      in_depth.push_back(image_points_of(c.depth));
      in_color.push_back(image_points_of(c.color));
    }
    cv::Mat Kd1 = Kd.clone(), Dd1 = Dd.clone(), Kc1 = Kc.clone(), Dc1 = Dc.clone();
    cv::Mat R, T, E, F, errors;
    cv::stereoCalibrate(object, in_depth, in_color, Kd1, Dd1, Kc1, Dc1,
                        cv::Size(depth_camera.camera.width, depth_camera.camera.height), R, T, E, F, errors,
                        cv::CALIB_FIX_INTRINSIC,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
    // p_color = R · p_depth + T.
    result.T_color_depth = pose_of_rt(R, T);
    double sum_sq = 0;
    for (std::size_t n = 0; n < common.size(); ++n) {
      auto& vr = result.views[common[n].view];
      vr.used = true;
      vr.points = static_cast<int>(object[n].size());
      vr.rms_px = errors.at<double>(static_cast<int>(n), 1);  // the colour image's
      sum_sq += vr.rms_px * vr.rms_px * vr.points;
      result.points += vr.points;
    }
    result.reprojection_rms_px = std::sqrt(sum_sq / std::max(1, result.points));
    return result;
  }

  // Seed 003: lift the depth camera's corners to 3D with the measured depth.
  std::vector<cv::Point3d> points;
  std::vector<cv::Point2d> pixels;
  std::vector<std::size_t> view_of;
  for (std::size_t n = 0; n < common.size(); ++n) {
    const auto& c = common[n];
    const auto ideal = undistort_pixels(c.depth.image_points, depth_camera);
    for (std::size_t p = 0; p < c.depth.ids.size(); ++p) {
      const auto& raw = c.depth.image_points[p];
      const double z = depth_at(views[c.view].depth_m, raw.x(), raw.y(), params.max_depth_step_m);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d q = depth_camera.camera.back_project(ideal[p].x(), ideal[p].y(), z);
      points.emplace_back(q.x(), q.y(), q.z());
      pixels.emplace_back(c.color.image_points[p].x(), c.color.image_points[p].y());
      view_of.push_back(n);
    }
  }
  if (points.size() < 6) {
    throw std::invalid_argument("[wsm::calibrate_depth_to_color] only " + std::to_string(points.size()) +
                                " board corners have valid depth; check the depth images (or use method board_poses)");
  }
  cv::Mat rvec, tvec;
  to_rvec_tvec(T_color_depth, rvec, tvec);
  const auto fit = [&](const std::vector<cv::Point3d>& p3, const std::vector<cv::Point2d>& p2) {
    cv::solvePnP(p3, p2, Kc, Dc, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  };
  const auto errors_of = [&] {
    std::vector<cv::Point2d> projected;
    cv::projectPoints(points, rvec, tvec, Kc, Dc, projected);
    std::vector<double> e(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      e[k] = std::hypot(projected[k].x - pixels[k].x, projected[k].y - pixels[k].y);
    }
    return e;
  };
  fit(points, pixels);
  std::vector<double> e = errors_of();
  std::vector<double> sorted = e;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double limit = std::max(1.0, params.outlier_factor * sorted[sorted.size() / 2]);
  std::vector<cv::Point3d> kept3;
  std::vector<cv::Point2d> kept2;
  std::vector<bool> inlier(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    inlier[k] = e[k] <= limit;
    if (inlier[k]) {
      kept3.push_back(points[k]);
      kept2.push_back(pixels[k]);
    }
  }
  if (kept3.size() >= 6 && kept3.size() < points.size()) {
    fit(kept3, kept2);
    e = errors_of();
  }
  result.T_color_depth = pose_of(rvec, tvec);
  std::vector<double> view_sq(common.size(), 0.0);
  std::vector<int> view_n(common.size(), 0);
  double sum_sq = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!inlier[k]) continue;
    view_sq[view_of[k]] += e[k] * e[k];
    ++view_n[view_of[k]];
    sum_sq += e[k] * e[k];
    ++result.points;
    auto& vr = result.views[common[view_of[k]].view];
    vr.max_px = std::max(vr.max_px, e[k]);
  }
  for (std::size_t n = 0; n < common.size(); ++n) {
    auto& vr = result.views[common[n].view];
    vr.points = view_n[n];
    vr.used = view_n[n] > 0;
    vr.rms_px = view_n[n] > 0 ? std::sqrt(view_sq[n] / view_n[n]) : 0.0;
  }
  result.reprojection_rms_px = std::sqrt(sum_sq / std::max(1, result.points));
  return result;
}

}  // namespace wsm::sensing
