// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/camera_calibration.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "calibration_cv.h"

namespace wsm::sensing {

namespace {

int distortion_flags(DistortionModel model) {
  switch (model) {
    case DistortionModel::none:
      return cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    case DistortionModel::radial2: return cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    case DistortionModel::plumb_bob: return cv::CALIB_FIX_K3;
    case DistortionModel::plumb_bob_k3: return 0;
  }
  return 0;
}

struct Run {
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat stddev;
  double rms = 0;
};

Run run_calibration(const std::vector<std::vector<cv::Point3f>>& object, const std::vector<std::vector<cv::Point2f>>& image,
                    cv::Size size, const CameraCalibrationParams& params) {
  Run run;
  int flags = distortion_flags(params.distortion);
  run.K = cv::Mat::eye(3, 3, CV_64F);
  if (params.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (params.fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
  run.D = cv::Mat::zeros(5, 1, CV_64F);
  cv::Mat extrinsic_stddev, per_view;
  run.rms = cv::calibrateCamera(object, image, size, run.K, run.D, run.rvecs, run.tvecs, run.stddev, extrinsic_stddev,
                                per_view, flags,
                                cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return run;
}

}  // namespace

CameraCalibration calibrate_camera(const std::vector<PatternView>& views, const PatternSpec& spec, int width, int height,
                                   const CameraCalibrationParams& params) {
  spec.validate("wsm::calibrate_camera");
  if (width < 8 || height < 8) {
    throw std::invalid_argument("[wsm::calibrate_camera] image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is too small");
  }
  if (params.min_views < 3) throw std::invalid_argument("[wsm::calibrate_camera] min_views must be >= 3");
  if (!(params.outlier_view_factor == 0 || params.outlier_view_factor > 1)) {
    throw std::invalid_argument("[wsm::calibrate_camera] outlier_view_factor must be 0 (off) or > 1");
  }
  const auto board = spec.object_points();
  CameraCalibration result;
  result.views.resize(views.size());
  result.T_camera_board.assign(views.size(), core::Pose::Identity());

  std::vector<std::size_t> used;
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < views.size(); ++k) {
    result.views[k].name = views[k].name;
    result.views[k].used = false;
    const auto& det = views[k].detection;
    if (det.found && det.image_points.size() >= 4) {
      check_detection(det, board.size(), views[k].name, width, height);
      used.push_back(k);
    } else {
      missing.push_back(views[k].name);
    }
  }
  if (static_cast<int>(used.size()) < params.min_views) {
    throw std::invalid_argument("[wsm::calibrate_camera] the pattern was found in " + std::to_string(used.size()) +
                                " of " + std::to_string(views.size()) + " views, fewer than the " +
                                std::to_string(params.min_views) + " needed" +
                                (missing.empty() ? std::string() : "; not found in: " + join_names(missing)));
  }

  const auto solve = [&](const std::vector<std::size_t>& subset) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> image;
    for (const std::size_t k : subset) {
      object.push_back(object_points_of(views[k].detection, board));
      image.push_back(image_points_of(views[k].detection));
    }
    return run_calibration(object, image, cv::Size(width, height), params);
  };
  Run run = solve(used);

  // Drop grossly worse views once (a misdetection, motion blur) and solve again.
  const auto view_rms = [&](const Run& r, const std::vector<std::size_t>& subset) {
    std::vector<double> rms;
    for (std::size_t n = 0; n < subset.size(); ++n) {
      const auto& det = views[subset[n]].detection;
      rms.push_back(reprojection(det, board, r.K, r.D, r.rvecs[n], r.tvecs[n]).rms_px);
    }
    return rms;
  };
  if (params.outlier_view_factor > 0) {
    const std::vector<double> rms = view_rms(run, used);
    std::vector<double> sorted = rms;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double limit = std::max(1.0, params.outlier_view_factor * sorted[sorted.size() / 2]);
    std::vector<std::size_t> kept;
    for (std::size_t n = 0; n < used.size(); ++n) {
      if (rms[n] <= limit) kept.push_back(used[n]);
    }
    if (kept.size() < used.size() && static_cast<int>(kept.size()) >= params.min_views) {
      used = kept;
      run = solve(used);
    }
  }

  result.info = camera_info_of(run.K, run.D, width, height);
  for (int k = 0; k < 4 && k < run.stddev.rows; ++k) result.intrinsics_stddev_px[k] = run.stddev.at<double>(k);

  double sum_sq = 0;
  std::size_t count = 0;
  for (std::size_t n = 0; n < used.size(); ++n) {
    const std::size_t k = used[n];
    const auto r = reprojection(views[k].detection, board, run.K, run.D, run.rvecs[n], run.tvecs[n]);
    auto& v = result.views[k];
    v.used = true;
    v.points = static_cast<int>(views[k].detection.image_points.size());
    v.rms_px = r.rms_px;
    v.max_px = r.max_px;
    sum_sq += r.rms_px * r.rms_px * v.points;
    count += static_cast<std::size_t>(v.points);
    result.T_camera_board[k] = pose_of(run.rvecs[n], run.tvecs[n]);
  }
  // Views that were dropped still get their residuals under the final calibration.
  for (std::size_t k = 0; k < views.size(); ++k) {
    auto& v = result.views[k];
    if (v.used || !views[k].detection.found) continue;
    const BoardPose pose = estimate_board_pose(views[k].detection, spec, result.info);
    v.points = static_cast<int>(views[k].detection.image_points.size());
    v.rms_px = pose.rms_px;
  }
  result.rms_px = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0;
  return result;
}

BoardPose estimate_board_pose(const PatternDetection& detection, const PatternSpec& spec, const io::CameraInfo& camera) {
  spec.validate("wsm::estimate_board_pose");
  camera.camera.validate("wsm::estimate_board_pose");
  if (detection.image_points.size() < 4 || detection.ids.size() != detection.image_points.size()) {
    throw std::invalid_argument("[wsm::estimate_board_pose] a board pose needs at least 4 detected corners, with ids");
  }
  const auto board = spec.object_points();
  check_detection(detection, board.size(), "view");
  const cv::Mat K = camera_matrix(camera.camera);
  const cv::Mat D = distortion_of(camera);
  const auto object = object_points_of(detection, board);
  const auto image = image_points_of(detection);
  cv::Mat rvec, tvec;
  // A planar target: IPPE gives the start, iterative LM refines the reprojection error.
  cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  cv::solvePnP(object, image, K, D, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  BoardPose pose;
  pose.T_camera_board = pose_of(rvec, tvec);
  pose.rms_px = reprojection(detection, board, K, D, rvec, tvec).rms_px;
  return pose;
}

std::vector<Eigen::Vector2d> undistort_pixels(const std::vector<Eigen::Vector2d>& pixels, const io::CameraInfo& camera) {
  camera.camera.validate("wsm::undistort_pixels");
  if (pixels.empty()) return {};
  std::vector<cv::Point2d> in, out;
  for (const auto& p : pixels) in.emplace_back(p.x(), p.y());
  const cv::Mat K = camera_matrix(camera.camera);
  // More iterations than the default 5: strong distortion near the corners needs them.
  cv::undistortPoints(in, out, K, distortion_of(camera), cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  std::vector<Eigen::Vector2d> result;
  for (const auto& p : out) result.emplace_back(p.x, p.y);
  return result;
}

}  // namespace wsm::sensing
