// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/stereo_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "calibration_cv.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::sensing {

core::Pose StereoRig::T_left_rectified() const {
  core::Pose pose = core::Pose::Identity();
  pose.linear() = R_rect_left.transpose();
  return pose;
}

namespace {

Eigen::Matrix3d eigen3(const cv::Mat& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) e(r, c) = m.at<double>(r, c);
  }
  return e;
}

cv::Mat cv3(const Eigen::Matrix3d& e) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = e(r, c);
  }
  return m;
}

// The corners both detections share, in the left detection's order.
void common_corners(const PatternDetection& left, const PatternDetection& right, PatternDetection& l,
                    PatternDetection& r) {
  for (std::size_t a = 0; a < left.ids.size(); ++a) {
    for (std::size_t b = 0; b < right.ids.size(); ++b) {
      if (left.ids[a] != right.ids[b]) continue;
      l.ids.push_back(left.ids[a]);
      l.image_points.push_back(left.image_points[a]);
      r.ids.push_back(right.ids[b]);
      r.image_points.push_back(right.image_points[b]);
    }
  }
  l.found = r.found = !l.ids.empty();
}

int joint_flags(const StereoCalibrationParams& params) {
  if (!params.refine_intrinsics) return cv::CALIB_FIX_INTRINSIC;
  int flags = cv::CALIB_USE_INTRINSIC_GUESS;
  switch (params.camera.distortion) {
    case DistortionModel::none:
      flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
      break;
    case DistortionModel::radial2: flags |= cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST; break;
    case DistortionModel::plumb_bob: flags |= cv::CALIB_FIX_K3; break;
    case DistortionModel::plumb_bob_k3: break;
  }
  if (params.camera.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (params.camera.fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
  return flags;
}

}  // namespace

StereoCalibration calibrate_stereo(const std::vector<StereoPatternView>& views, const PatternSpec& spec, int width,
                                   int height, const StereoCalibrationParams& params) {
  spec.validate("wsm::calibrate_stereo");
  if (params.min_pairs < 3) throw std::invalid_argument("[wsm::calibrate_stereo] min_pairs must be >= 3");
  if (!(params.alpha >= 0 && params.alpha <= 1)) {
    throw std::invalid_argument("[wsm::calibrate_stereo] alpha must be in [0, 1]");
  }
  const auto board = spec.object_points();
  // Each camera alone first: a good start for the joint refinement, and the intrinsics that
  // stay fixed when it is off.
  std::vector<PatternView> left_views, right_views;
  for (const auto& v : views) {
    left_views.push_back({v.name + " (left)", v.left});
    right_views.push_back({v.name + " (right)", v.right});
  }
  CameraCalibrationParams single = params.camera;
  single.min_views = params.min_pairs;
  const CameraCalibration left = calibrate_camera(left_views, spec, width, height, single);
  const CameraCalibration right = calibrate_camera(right_views, spec, width, height, single);

  std::vector<std::size_t> used;
  std::vector<std::string> missing;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_left, image_right;
  for (std::size_t k = 0; k < views.size(); ++k) {
    PatternDetection l, r;
    if (views[k].left.found && views[k].right.found) common_corners(views[k].left, views[k].right, l, r);
    if (l.ids.size() < 6) {
      missing.push_back(views[k].name);
      continue;
    }
    used.push_back(k);
    object.push_back(object_points_of(l, board));
    image_left.push_back(image_points_of(l));
    image_right.push_back(image_points_of(r));
  }
  if (static_cast<int>(used.size()) < params.min_pairs) {
    throw std::invalid_argument("[wsm::calibrate_stereo] the board was found in both images of " +
                                std::to_string(used.size()) + " of " + std::to_string(views.size()) +
                                " pairs, fewer than the " + std::to_string(params.min_pairs) + " needed" +
                                (missing.empty() ? std::string() : "; not in both: " + join_names(missing)));
  }

  cv::Mat K1 = camera_matrix(left.info.camera), D1 = distortion_of(left.info);
  cv::Mat K2 = camera_matrix(right.info.camera), D2 = distortion_of(right.info);
  cv::Mat R, T, E, F, per_view;
  const double rms = cv::stereoCalibrate(object, image_left, image_right, K1, D1, K2, D2, cv::Size(width, height), R, T,
                                         E, F, per_view, joint_flags(params),
                                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));

  StereoCalibration result;
  // OpenCV's R, T map left-camera points into the right camera: p_right = R·p_left + T.
  const core::Pose T_right_left = pose_of_rt(R, T);
  result.rig = rectify_rig(camera_info_of(K1, D1, width, height), camera_info_of(K2, D2, width, height),
                           T_right_left.inverse(), params.alpha);
  result.rms_px = rms;
  result.views.resize(views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    result.views[k].name = views[k].name;
    result.views[k].used = false;
  }
  for (std::size_t n = 0; n < used.size(); ++n) {
    auto& v = result.views[used[n]];
    v.used = true;
    v.points = static_cast<int>(object[n].size());
    // per_view holds the rms of each image of the pair.
    const double a = per_view.at<double>(static_cast<int>(n), 0), b = per_view.at<double>(static_cast<int>(n), 1);
    v.rms_px = std::sqrt(0.5 * (a * a + b * b));
    v.max_px = std::max(a, b);
  }

  // Rectification check: the same board corner must land on the same row in both images.
  const cv::Mat R1 = cv3(result.rig.R_rect_left), R2 = cv3(result.rig.R_rect_right);
  const cv::Mat P = camera_matrix(result.rig.rectified);
  double sum_sq = 0;
  std::size_t count = 0;
  for (std::size_t n = 0; n < used.size(); ++n) {
    std::vector<cv::Point2f> l, r;
    cv::undistortPoints(image_left[n], l, K1, D1, R1, P);
    cv::undistortPoints(image_right[n], r, K2, D2, R2, P);
    for (std::size_t k = 0; k < l.size(); ++k) {
      const double dy = l[k].y - r[k].y;
      sum_sq += dy * dy;
      ++count;
    }
  }
  result.rectified_row_error_px = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0;
  return result;
}

StereoRig rectify_rig(const io::CameraInfo& left, const io::CameraInfo& right, const core::Pose& T_left_right,
                      double alpha) {
  left.camera.validate("wsm::rectify_rig left");
  right.camera.validate("wsm::rectify_rig right");
  if (left.camera.width != right.camera.width || left.camera.height != right.camera.height) {
    throw std::invalid_argument("[wsm::rectify_rig] both cameras must have the same image size");
  }
  if (!(alpha >= 0 && alpha <= 1)) throw std::invalid_argument("[wsm::rectify_rig] alpha must be in [0, 1]");
  if (!T_left_right.matrix().allFinite() || T_left_right.translation().norm() < 1e-6) {
    throw std::invalid_argument("[wsm::rectify_rig] the cameras' relative pose must be finite with a baseline > 0");
  }
  const core::Pose T_right_left = T_left_right.inverse();
  const cv::Mat K1 = camera_matrix(left.camera), D1 = distortion_of(left);
  const cv::Mat K2 = camera_matrix(right.camera), D2 = distortion_of(right);
  cv::Mat R1, R2, P1, P2, Q;
  const cv::Size size(left.camera.width, left.camera.height);
  cv::stereoRectify(K1, D1, K2, D2, size, rotation_mat(T_right_left), translation_mat(T_right_left), R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, alpha, size);
  StereoRig rig;
  rig.left = left;
  rig.right = right;
  rig.T_left_right = T_left_right;
  rig.R_rect_left = eigen3(R1);
  rig.R_rect_right = eigen3(R2);
  rig.rectified.fx = P1.at<double>(0, 0);
  rig.rectified.fy = P1.at<double>(1, 1);
  rig.rectified.cx = P1.at<double>(0, 2);
  rig.rectified.cy = P1.at<double>(1, 2);
  rig.rectified.width = size.width;
  rig.rectified.height = size.height;
  rig.rectified.near_m = left.camera.near_m;
  rig.rectified.far_m = left.camera.far_m;
  // P2 = [fx 0 cx −fx·b; ...]; a horizontal rig has the right camera at +x (b > 0).
  rig.baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  if (!(rig.baseline_m > 0)) {
    throw std::invalid_argument("[wsm::rectify_rig] the right camera is not to the right of the left one (baseline " +
                                std::to_string(rig.baseline_m) + " m); swap the images");
  }
  return rig;
}

void write_stereo_rig(const std::filesystem::path& path, const StereoRig& rig) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const core::Pose T_right_left = rig.T_left_right.inverse();
  const cv::Mat P1 = camera_matrix(rig.rectified);
  cv::Mat P1x = cv::Mat::zeros(3, 4, CV_64F), P2x = cv::Mat::zeros(3, 4, CV_64F);
  P1.copyTo(P1x(cv::Rect(0, 0, 3, 3)));
  P1.copyTo(P2x(cv::Rect(0, 0, 3, 3)));
  P2x.at<double>(0, 3) = -rig.rectified.fx * rig.baseline_m;
  fs << "image_width" << rig.left.camera.width << "image_height" << rig.left.camera.height;
  fs << "K1" << camera_matrix(rig.left.camera) << "D1" << distortion_of(rig.left);
  fs << "K2" << camera_matrix(rig.right.camera) << "D2" << distortion_of(rig.right);
  fs << "R" << rotation_mat(T_right_left) << "T" << translation_mat(T_right_left);
  fs << "R1" << cv3(rig.R_rect_left) << "R2" << cv3(rig.R_rect_right) << "P1" << P1x << "P2" << P2x;
  fs << "baseline_m" << rig.baseline_m;
  io::write_file_atomic(path, fs.releaseAndGetString());
}

StereoRig read_stereo_rig(const std::filesystem::path& path) {
  const std::string content = io::read_file(path);
  const std::string name = path.string();
  cv::FileStorage fs;
  try {
    fs.open(content, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw io::FileError(name, "is not an OpenCV YAML stereo calibration (" + std::string(e.err) + ")");
  }
  if (!fs.isOpened()) throw io::FileError(name, "is not an OpenCV YAML stereo calibration");
  const auto matrix = [&](const char* key, int rows, int cols) {
    cv::Mat m;
    fs[key] >> m;
    if (m.empty() || m.rows * m.cols != rows * cols) {
      throw io::FileError(name, std::string("key ") + key + " is missing or not a " + std::to_string(rows) + "x" +
                                    std::to_string(cols) + " matrix (write it with wsm calibrate stereo)");
    }
    m.convertTo(m, CV_64F);
    m = m.reshape(1, rows);
    if (!cv::checkRange(m)) throw io::FileError(name, std::string("key ") + key + " has non-finite values");
    return m;
  };
  int width = 0, height = 0;
  fs["image_width"] >> width;
  fs["image_height"] >> height;
  if (width <= 0 || height <= 0) throw io::FileError(name, "image_width / image_height are missing or not > 0");
  const cv::Mat K1 = matrix("K1", 3, 3), K2 = matrix("K2", 3, 3), R = matrix("R", 3, 3), T = matrix("T", 3, 1);
  cv::Mat D1, D2;
  fs["D1"] >> D1;
  fs["D2"] >> D2;
  if (D1.empty()) D1 = cv::Mat::zeros(5, 1, CV_64F);
  if (D2.empty()) D2 = cv::Mat::zeros(5, 1, CV_64F);
  D1.convertTo(D1, CV_64F);
  D2.convertTo(D2, CV_64F);
  const Eigen::Matrix3d rotation = eigen3(R);
  if (!((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-4 && rotation.determinant() > 0)) {
    throw io::FileError(name, "key R is not a rotation matrix");
  }
  try {
    // The rectification is recomputed from the calibration (alpha 0), so the file cannot hold
    // a rectification inconsistent with its cameras.
    return rectify_rig(camera_info_of(K1, D1, width, height), camera_info_of(K2, D2, width, height),
                       pose_of_rt(R, T).inverse(), 0.0);
  } catch (const std::invalid_argument& e) {
    throw io::FileError(name, e.what());
  }
}

struct StereoRectifier::Maps {
  StereoRig rig;
  cv::Mat left_x, left_y, right_x, right_y;
};

StereoRectifier::StereoRectifier(const StereoRig& rig) : maps_(std::make_unique<Maps>()) {
  maps_->rig = rig;
  const cv::Mat P = camera_matrix(rig.rectified);
  const cv::Size size(rig.rectified.width, rig.rectified.height);
  cv::initUndistortRectifyMap(camera_matrix(rig.left.camera), distortion_of(rig.left), cv3(rig.R_rect_left), P, size,
                              CV_32FC1, maps_->left_x, maps_->left_y);
  cv::initUndistortRectifyMap(camera_matrix(rig.right.camera), distortion_of(rig.right), cv3(rig.R_rect_right), P, size,
                              CV_32FC1, maps_->right_x, maps_->right_y);
}

StereoRectifier::~StereoRectifier() = default;
StereoRectifier::StereoRectifier(StereoRectifier&&) noexcept = default;
StereoRectifier& StereoRectifier::operator=(StereoRectifier&&) noexcept = default;

const StereoRig& StereoRectifier::rig() const { return maps_->rig; }

StereoRectifier::Pair StereoRectifier::rectify(const core::ImageU8& left, const core::ImageU8& right) const {
  const auto& cam = maps_->rig.left.camera;
  if (left.width != cam.width || left.height != cam.height || right.width != cam.width || right.height != cam.height) {
    throw std::invalid_argument("[wsm::StereoRectifier] the images must be " + std::to_string(cam.width) + "x" +
                                std::to_string(cam.height) + ", the calibrated size");
  }
  if (left.channels != right.channels || (left.channels != 1 && left.channels != 3)) {
    throw std::invalid_argument("[wsm::StereoRectifier] both images must be grey or both RGB");
  }
  const int type = left.channels == 1 ? CV_8UC1 : CV_8UC3;
  const auto remap = [&](const core::ImageU8& in, const cv::Mat& mx, const cv::Mat& my) {
    const cv::Mat src(in.height, in.width, type, const_cast<std::uint8_t*>(in.data.data()));
    core::ImageU8 out(in.width, in.height, in.channels);
    cv::Mat dst(out.height, out.width, type, out.data.data());
    cv::remap(src, dst, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    return out;
  };
  return {remap(left, maps_->left_x, maps_->left_y), remap(right, maps_->right_x, maps_->right_y)};
}

}  // namespace wsm::sensing
