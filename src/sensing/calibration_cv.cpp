// SPDX-License-Identifier: BSD-3-Clause
#include "calibration_cv.h"

#include <Eigen/SVD>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace wsm::sensing {

cv::Mat camera_matrix(const core::PinholeCamera& camera) {
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = camera.fx;
  K.at<double>(1, 1) = camera.fy;
  K.at<double>(0, 2) = camera.cx;
  K.at<double>(1, 2) = camera.cy;
  return K;
}

cv::Mat distortion_of(const io::CameraInfo& camera) {
  cv::Mat D = cv::Mat::zeros(5, 1, CV_64F);
  if (camera.distortion.empty()) return D;
  const std::string& model = camera.distortion_model;
  if (!model.empty() && model != "plumb_bob" && model != "rational_polynomial") {
    throw std::invalid_argument("distortion model '" + model + "' is not supported; calibrate with wsm calibrate camera (plumb_bob)");
  }
  if (camera.distortion.size() > 8) {
    throw std::invalid_argument("more than 8 distortion coefficients are not supported");
  }
  D = cv::Mat::zeros(camera.distortion.size() > 5 ? 8 : 5, 1, CV_64F);
  for (std::size_t k = 0; k < camera.distortion.size(); ++k) {
    if (!std::isfinite(camera.distortion[k])) throw std::invalid_argument("a distortion coefficient is not finite");
    D.at<double>(static_cast<int>(k)) = camera.distortion[k];
  }
  return D;
}

io::CameraInfo camera_info_of(const cv::Mat& K, const cv::Mat& D, int width, int height) {
  io::CameraInfo info;
  info.camera.fx = K.at<double>(0, 0);
  info.camera.fy = K.at<double>(1, 1);
  info.camera.cx = K.at<double>(0, 2);
  info.camera.cy = K.at<double>(1, 2);
  info.camera.width = width;
  info.camera.height = height;
  info.distortion_model = "plumb_bob";
  info.distortion.assign(5, 0.0);
  for (int k = 0; k < 5 && k < static_cast<int>(D.total()); ++k) {
    info.distortion[static_cast<std::size_t>(k)] = D.at<double>(k);
  }
  return info;
}

void check_detection(const PatternDetection& detection, std::size_t corners, const std::string& name, int width,
                     int height) {
  if (detection.ids.size() != detection.image_points.size()) {
    throw std::invalid_argument(name + ": the detection has " + std::to_string(detection.ids.size()) + " ids for " +
                                std::to_string(detection.image_points.size()) + " points");
  }
  std::vector<bool> seen(corners, false);
  for (std::size_t k = 0; k < detection.ids.size(); ++k) {
    const int id = detection.ids[k];
    if (id < 0 || static_cast<std::size_t>(id) >= corners || seen[static_cast<std::size_t>(id)]) {
      throw std::invalid_argument(name + ": corner id " + std::to_string(id) + " is out of range or repeated");
    }
    seen[static_cast<std::size_t>(id)] = true;
    const auto& p = detection.image_points[k];
    const bool outside = width > 0 && height > 0 && (p.x() < -0.5 || p.y() < -0.5 || p.x() > width - 0.5 || p.y() > height - 0.5);
    if (!p.allFinite() || outside) {
      throw std::invalid_argument(name + ": corner " + std::to_string(id) + " is not finite or outside the " +
                                  std::to_string(width) + "x" + std::to_string(height) + " image");
    }
  }
}

std::vector<cv::Point3f> object_points_of(const PatternDetection& detection, const std::vector<Eigen::Vector3d>& board) {
  std::vector<cv::Point3f> points;
  points.reserve(detection.ids.size());
  for (const int id : detection.ids) {
    const auto& p = board[static_cast<std::size_t>(id)];
    points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  return points;
}

std::vector<cv::Point2f> image_points_of(const PatternDetection& detection) {
  std::vector<cv::Point2f> points;
  points.reserve(detection.image_points.size());
  for (const auto& p : detection.image_points) points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return points;
}

Reprojection reprojection(const PatternDetection& detection, const std::vector<Eigen::Vector3d>& board, const cv::Mat& K,
                          const cv::Mat& D, const cv::Mat& rvec, const cv::Mat& tvec) {
  std::vector<cv::Point3d> object;
  for (const int id : detection.ids) {
    const auto& p = board[static_cast<std::size_t>(id)];
    object.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, K, D, projected);
  Reprojection r;
  double sum_sq = 0;
  for (std::size_t k = 0; k < projected.size(); ++k) {
    const double e = std::hypot(projected[k].x - detection.image_points[k].x(), projected[k].y - detection.image_points[k].y());
    sum_sq += e * e;
    r.max_px = std::max(r.max_px, e);
  }
  r.rms_px = projected.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(projected.size()));
  return r;
}

core::Pose pose_of_rt(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d rotation;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation(r, c) = R.at<double>(r, c);
  }
  core::Pose pose = core::Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  return pose;
}

core::Pose pose_of(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  cv::Mat t;
  tvec.convertTo(t, CV_64F);
  R.convertTo(R, CV_64F);
  return pose_of_rt(R, t);
}

cv::Mat rotation_mat(const core::Pose& pose) {
  cv::Mat R(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = pose.linear()(r, c);
  }
  return R;
}

cv::Mat translation_mat(const core::Pose& pose) {
  cv::Mat t(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) t.at<double>(r) = pose.translation()(r);
  return t;
}

void to_rvec_tvec(const core::Pose& pose, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Rodrigues(rotation_mat(pose), rvec);
  tvec = translation_mat(pose);
}

core::Pose mean_pose(const std::vector<core::Pose>& poses) {
  if (poses.empty()) throw std::invalid_argument("[wsm::mean_pose] no poses");
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& p : poses) {
    sum += p.linear();
    t += p.translation();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) *= -1;
  core::Pose mean = core::Pose::Identity();
  mean.linear() = U * svd.matrixV().transpose();
  mean.translation() = t / static_cast<double>(poses.size());
  return mean;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(names.size(), 8);
  for (std::size_t k = 0; k < shown; ++k) text += (k > 0 ? ", " : "") + names[k];
  if (names.size() > shown) text += " and " + std::to_string(names.size() - shown) + " more";
  return text;
}

}  // namespace wsm::sensing
