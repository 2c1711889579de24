// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/transform_file.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::sensing {

void write_transform(const std::filesystem::path& path, const TransformRecord& record) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  cv::Mat T(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T.at<double>(r, c) = record.T_parent_child.matrix()(r, c);
  }
  const Eigen::Quaterniond q(record.T_parent_child.linear());
  const Eigen::Vector3d& t = record.T_parent_child.translation();
  fs << "parent_frame" << record.parent_frame << "child_frame" << record.child_frame << "T" << T;
  fs << "translation_m" << std::vector<double>{t.x(), t.y(), t.z()};
  fs << "quaternion_xyzw" << std::vector<double>{q.x(), q.y(), q.z(), q.w()};
  fs << "method" << record.method << "rms_error" << record.rms_error << "rms_error_unit" << record.rms_error_unit;
  io::write_file_atomic(path, fs.releaseAndGetString());
}

TransformRecord read_transform(const std::filesystem::path& path) {
  const std::string content = io::read_file(path, 1 << 20);
  const std::string name = path.string();
  cv::FileStorage fs;
  try {
    fs.open(content, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw io::FileError(name, "is not a transform file of wsm calibrate (" + std::string(e.err) + ")");
  }
  if (!fs.isOpened()) throw io::FileError(name, "is not a transform file of wsm calibrate");
  cv::Mat T;
  fs["T"] >> T;
  if (T.empty() || T.rows != 4 || T.cols != 4) {
    throw io::FileError(name, "has no 4x4 matrix T (write it with wsm calibrate hand-eye or depth-color)");
  }
  T.convertTo(T, CV_64F);
  TransformRecord record;
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = T.at<double>(r, c);
  }
  record.T_parent_child.matrix() = m;
  if (!m.allFinite() || !core::is_rigid(record.T_parent_child, 1e-6)) {
    throw io::FileError(name, "T is not a rigid transform");
  }
  fs["parent_frame"] >> record.parent_frame;
  fs["child_frame"] >> record.child_frame;
  fs["method"] >> record.method;
  fs["rms_error"] >> record.rms_error;
  fs["rms_error_unit"] >> record.rms_error_unit;
  return record;
}

}  // namespace wsm::sensing
