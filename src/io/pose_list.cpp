// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/io/pose_list.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <set>

#include "text_scan.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::io {

std::vector<NamedPose> parse_pose_list(std::string_view content, const std::string& source) {
  std::vector<NamedPose> poses;
  std::set<std::string> names;
  std::size_t line_no = 0, start = 0;
  while (start <= content.size()) {
    const std::size_t end = std::min(content.find('\n', start), content.size());
    const std::string_view line = trim(content.substr(start, end - start));
    start = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') {
      if (end == content.size()) break;
      continue;
    }
    const auto fail = [&](const std::string& what) {
      return FileError(source, "line " + std::to_string(line_no) + ": " + what);
    };
    const auto tokens = split_ws(line, 32);
    std::vector<double> v;
    for (std::size_t k = 1; k < tokens.size(); ++k) {
      double x = 0;
      if (!parse_double(tokens[k], x) || !std::isfinite(x)) {
        throw fail("'" + std::string(tokens[k]) + "' is not a finite number");
      }
      v.push_back(x);
    }
    NamedPose p;
    p.name = std::string(tokens[0]);
    if (v.size() == 7) {
      Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (std::abs(q.norm() - 1) > 1e-3) {
        throw fail("the quaternion (qx qy qz qw) has length " + std::to_string(q.norm()) + ", not 1");
      }
      q.normalize();
      p.pose.linear() = q.toRotationMatrix();
      p.pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (v.size() == 16) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
      }
      p.pose.matrix() = m;
      if (!core::is_rigid(p.pose, 1e-5)) throw fail("the 4x4 matrix is not a rigid transform");
    } else {
      throw fail("expected NAME x y z qx qy qz qw or NAME and 16 matrix numbers, found " + std::to_string(v.size()) +
                 " numbers");
    }
    if (!names.insert(p.name).second) throw fail("the name " + p.name + " appears twice");
    poses.push_back(std::move(p));
    if (end == content.size()) break;
  }
  return poses;
}

std::vector<NamedPose> read_pose_list(const std::filesystem::path& path) {
  return parse_pose_list(read_file(path, 64ULL << 20), path.string());
}

std::string encode_pose_list(const std::vector<NamedPose>& poses) {
  std::string text = "# name x y z qx qy qz qw (metres, unit quaternion)\n";
  char buf[320];
  for (const auto& p : poses) {
    const Eigen::Quaterniond q(p.pose.linear());
    const Eigen::Vector3d& t = p.pose.translation();
    std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t.x(), t.y(), t.z(), q.x(), q.y(), q.z(),
                  q.w());
    text += p.name + buf;
  }
  return text;
}

}  // namespace wsm::io
