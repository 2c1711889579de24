// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/hand_eye.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "calibration_cv.h"
#include "wsm/sensing/camera_calibration.h"

namespace wsm::sensing {

std::string_view to_string(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::tsai: return "tsai";
    case HandEyeMethod::park: return "park";
    case HandEyeMethod::horaud: return "horaud";
    case HandEyeMethod::andreff: return "andreff";
    case HandEyeMethod::daniilidis: return "daniilidis";
  }
  return "unknown";
}

HandEyeMethod parse_hand_eye_method(std::string_view name) {
  for (const auto m : {HandEyeMethod::tsai, HandEyeMethod::park, HandEyeMethod::horaud, HandEyeMethod::andreff,
                       HandEyeMethod::daniilidis}) {
    if (name == to_string(m)) return m;
  }
  throw std::invalid_argument("hand-eye method '" + std::string(name) +
                              "' is unknown; use tsai, park, horaud, andreff or daniilidis");
}

namespace {

cv::HandEyeCalibrationMethod cv_method(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::tsai: return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::park: return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::horaud: return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::andreff: return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::daniilidis: return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_PARK;
}

// AX = XB determines X's rotation only when the relative motions rotate about at least two
// different axes (Tsai & Lenz 1989, §III); pure translations leave it free.
void check_motions(const std::vector<core::Pose>& T_base_gripper, const std::vector<std::string>& names,
                   const HandEyeParams& params) {
  std::vector<Eigen::Vector3d> axes;
  for (std::size_t i = 0; i < T_base_gripper.size(); ++i) {
    for (std::size_t j = i + 1; j < T_base_gripper.size(); ++j) {
      const Eigen::AngleAxisd motion((T_base_gripper[i].inverse() * T_base_gripper[j]).linear());
      if (motion.angle() >= params.min_rotation_rad) axes.push_back(motion.axis());
    }
  }
  double widest = 0;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      widest = std::max(widest, std::acos(std::min(1.0, std::abs(axes[a].dot(axes[b])))));
    }
  }
  if (axes.empty() || widest < params.min_axis_separation_rad) {
    throw std::invalid_argument(
        "[wsm::calibrate_hand_eye] degenerate arm motions among " + join_names(names) + ": " +
        (axes.empty() ? std::string("no two stations differ by a rotation of ") +
                            std::to_string(params.min_rotation_rad * 180 / M_PI) + " deg or more (pure translations)"
                      : std::string("all rotations are about one axis (within ") +
                            std::to_string(widest * 180 / M_PI) + " deg)") +
        "; the camera's pose on the gripper is then undetermined. Add stations that tilt the gripper about two "
        "different axes by 15 deg or more");
  }
}

core::Pose perturbed(const core::Pose& pose, const Eigen::Matrix<double, 6, 1>& delta) {
  core::Pose step = core::Pose::Identity();
  const Eigen::Vector3d w = delta.head<3>();
  if (w.norm() > 0) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  step.translation() = delta.tail<3>();
  return pose * step;
}

struct Station {
  core::Pose T_base_gripper;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
};

// Reprojection residuals of all stations through the chain camera <- gripper <- base <- board.
Eigen::VectorXd chain_residuals(const std::vector<Station>& stations, const core::Pose& X, const core::Pose& W,
                                const cv::Mat& K, const cv::Mat& D) {
  std::size_t n = 0;
  for (const auto& s : stations) n += 2 * s.object.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  Eigen::Index k = 0;
  for (const auto& s : stations) {
    const core::Pose T_camera_board = (s.T_base_gripper * X).inverse() * W;
    cv::Mat rvec, tvec;
    to_rvec_tvec(T_camera_board, rvec, tvec);
    std::vector<cv::Point2d> projected;
    cv::projectPoints(s.object, rvec, tvec, K, D, projected);
    for (std::size_t p = 0; p < projected.size(); ++p) {
      r[k++] = projected[p].x - s.image[p].x;
      r[k++] = projected[p].y - s.image[p].y;
    }
  }
  return r;
}

// Levenberg-Marquardt over X = T_gripper_camera and W = T_base_board (12 parameters, forward
// differences: the problem is small and smooth).
void refine_chain(const std::vector<Station>& stations, core::Pose& X, core::Pose& W, const cv::Mat& K,
                  const cv::Mat& D) {
  const auto apply = [](const core::Pose& x, const core::Pose& w, const Eigen::Matrix<double, 12, 1>& d,
                        core::Pose& x_out, core::Pose& w_out) {
    x_out = perturbed(x, d.head<6>());
    w_out = perturbed(w, d.tail<6>());
  };
  Eigen::VectorXd r = chain_residuals(stations, X, W, K, D);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::MatrixXd J(r.size(), 12);
    for (int p = 0; p < 12; ++p) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      const double h = p % 6 < 3 ? 1e-7 : 1e-8;
      d[p] = h;
      core::Pose x, w;
      apply(X, W, d, x, w);
      J.col(p) = (chain_residuals(stations, x, w, K, D) - r) / h;
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jtr = J.transpose() * r;
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal();
      const Eigen::Matrix<double, 12, 1> step = A.ldlt().solve(-Jtr);
      core::Pose x, w;
      apply(X, W, step, x, w);
      const Eigen::VectorXd r_new = chain_residuals(stations, x, w, K, D);
      if (r_new.squaredNorm() < cost) {
        X = x;
        W = w;
        r = r_new;
        const double gain = cost - r_new.squaredNorm();
        cost = r_new.squaredNorm();
        lambda = std::max(lambda / 10, 1e-9);
        improved = true;
        if (gain < 1e-12 * cost || step.norm() < 1e-12) return;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) return;
  }
}

}  // namespace

HandEyeCalibration calibrate_hand_eye(const std::vector<HandEyePair>& pairs, const PatternSpec& spec,
                                      const io::CameraInfo& camera, const HandEyeParams& params) {
  spec.validate("wsm::calibrate_hand_eye");
  camera.camera.validate("wsm::calibrate_hand_eye");
  if (!(params.min_rotation_rad > 0 && params.min_axis_separation_rad > 0)) {
    throw std::invalid_argument("[wsm::calibrate_hand_eye] min_rotation_rad and min_axis_separation_rad must be > 0");
  }
  HandEyeCalibration result;
  result.method = params.method;
  result.pairs.resize(pairs.size());
  const auto board = spec.object_points();
  std::vector<std::size_t> used;
  std::vector<std::string> missing, used_names;
  std::vector<core::Pose> gripper, board_in_camera;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    result.pairs[k].name = pairs[k].name;
    result.pairs[k].used = false;
    if (!core::is_rigid(pairs[k].T_base_gripper, 1e-5)) {
      throw std::invalid_argument("[wsm::calibrate_hand_eye] " + pairs[k].name +
                                  ": the arm pose is not a rigid transform (check the quaternion / matrix)");
    }
    if (!pairs[k].detection.found || pairs[k].detection.image_points.size() < 4) {
      missing.push_back(pairs[k].name);
      continue;
    }
    check_detection(pairs[k].detection, board.size(), pairs[k].name, camera.camera.width, camera.camera.height);
    used.push_back(k);
    used_names.push_back(pairs[k].name);
    gripper.push_back(pairs[k].T_base_gripper);
    board_in_camera.push_back(estimate_board_pose(pairs[k].detection, spec, camera).T_camera_board);
  }
  if (used.size() < 3) {
    throw std::invalid_argument("[wsm::calibrate_hand_eye] the board was found at " + std::to_string(used.size()) +
                                " of " + std::to_string(pairs.size()) + " stations; at least 3 are needed" +
                                (missing.empty() ? std::string() : "; not found in: " + join_names(missing)));
  }
  check_motions(gripper, used_names, params);

  std::vector<cv::Mat> R_g, t_g, R_c, t_c;
  for (std::size_t n = 0; n < used.size(); ++n) {
    R_g.push_back(rotation_mat(gripper[n]));
    t_g.push_back(translation_mat(gripper[n]));
    R_c.push_back(rotation_mat(board_in_camera[n]));
    t_c.push_back(translation_mat(board_in_camera[n]));
  }
  cv::Mat R_x, t_x;
  cv::calibrateHandEye(R_g, t_g, R_c, t_c, R_x, t_x, cv_method(params.method));
  core::Pose X = pose_of_rt(R_x, t_x);
  if (!X.matrix().allFinite()) {
    throw std::invalid_argument("[wsm::calibrate_hand_eye] the " + std::string(to_string(params.method)) +
                                " solver failed (non-finite result); try another --method or more varied stations");
  }
  std::vector<core::Pose> boards;
  for (std::size_t n = 0; n < used.size(); ++n) boards.push_back(gripper[n] * X * board_in_camera[n]);
  core::Pose W = mean_pose(boards);

  const cv::Mat K = camera_matrix(camera.camera), D = distortion_of(camera);
  std::vector<Station> stations;
  for (std::size_t n = 0; n < used.size(); ++n) {
    Station s;
    s.T_base_gripper = gripper[n];
    const auto& det = pairs[used[n]].detection;
    for (std::size_t p = 0; p < det.ids.size(); ++p) {
      const auto& o = board[static_cast<std::size_t>(det.ids[p])];
      s.object.emplace_back(o.x(), o.y(), o.z());
      s.image.emplace_back(det.image_points[p].x(), det.image_points[p].y());
    }
    stations.push_back(std::move(s));
  }
  if (params.refine) {
    refine_chain(stations, X, W, K, D);
    result.refined = true;
  }
  result.T_gripper_camera = X;
  result.T_base_board = W;

  double sum_t = 0, sum_r = 0, sum_px = 0;
  std::size_t corners = 0;
  for (std::size_t n = 0; n < used.size(); ++n) {
    auto& res = result.pairs[used[n]];
    res.used = true;
    const core::Pose implied = gripper[n] * X * board_in_camera[n];
    res.translation_m = core::translation_error_m(implied, W);
    res.rotation_rad = core::rotation_error_rad(implied, W);
    const Eigen::VectorXd r = chain_residuals({stations[n]}, X, W, K, D);
    res.reprojection_rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(stations[n].object.size()));
    sum_t += res.translation_m * res.translation_m;
    sum_r += res.rotation_rad * res.rotation_rad;
    sum_px += r.squaredNorm();
    corners += stations[n].object.size();
  }
  const double m = static_cast<double>(used.size());
  result.rms_translation_m = std::sqrt(sum_t / m);
  result.rms_rotation_rad = std::sqrt(sum_r / m);
  result.reprojection_rms_px = std::sqrt(sum_px / static_cast<double>(corners));
  return result;
}

}  // namespace wsm::sensing
