// SPDX-License-Identifier: BSD-3-Clause
#include "info_calibration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calibrate_common.h"
#include "json_out.h"
#include "wsm/io/file_access.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/stereo_calibration.h"
#include "wsm/sensing/transform_file.h"

namespace wsm::cli {


std::optional<nlohmann::json> describe_calibration(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".yaml" && ext != ".yml" && ext != ".json" && ext != ".txt" && ext != ".xml") return std::nullopt;
  if (!std::filesystem::is_regular_file(path)) return std::nullopt;
  const std::string content = io::read_file(path, 16 << 20);
  nlohmann::json j{{"input", path}};
  const auto has = [&content](const char* key) { return content.find(key) != std::string::npos; };
  if (has("K1") && has("K2") && has("R1")) {
    const sensing::StereoRig rig = sensing::read_stereo_rig(path);
    const auto& r = rig.rectified;
    j["kind"] = "stereo rig";
    j["left"] = camera_json(rig.left);
    j["right"] = camera_json(rig.right);
    j["T_left_right"] = pose_row_major(rig.T_left_right);
    j["baseline_m"] = rig.baseline_m;
    j["rectified"] = {{"fx", r.fx}, {"fy", r.fy}, {"cx", r.cx}, {"cy", r.cy}, {"width", r.width}, {"height", r.height},
                      {"distortion_model", ""}, {"distortion", nlohmann::json::array()}};
  } else if (has("parent_frame") && has("child_frame")) {
    const sensing::TransformRecord t = sensing::read_transform(path);
    j["kind"] = "transform";
    j["parent_frame"] = t.parent_frame;
    j["child_frame"] = t.child_frame;
    j["transform"] = transform_json(t.T_parent_child);
    j["method"] = t.method;
    j["rms_error"] = t.rms_error;
    j["rms_error_unit"] = t.rms_error_unit;
  } else {
    j["kind"] = "camera intrinsics";
    j["camera"] = camera_json(io::parse_intrinsics(content, path));
  }
  return j;
}

void print_calibration(const nlohmann::json& j) {
  std::printf("input:   %s\n", j["input"].get<std::string>().c_str());
  std::printf("kind:    %s\n", j["kind"].get<std::string>().c_str());
  if (j["kind"] == "stereo rig") {
    print_camera("left:   ", j["left"]);
    print_camera("right:  ", j["right"]);
    print_camera("rectified:", j["rectified"]);
    std::printf("baseline: %.5f m\n", j["baseline_m"].get<double>());
  } else if (j["kind"] == "transform") {
    std::printf("frames:  %s -> %s\n", j["parent_frame"].get<std::string>().c_str(),
                j["child_frame"].get<std::string>().c_str());
    print_transform("pose:   ", j["transform"]);
    std::printf("method:  %s, rms %.4f %s\n", j["method"].get<std::string>().c_str(), j["rms_error"].get<double>(),
                j["rms_error_unit"].get<std::string>().c_str());
  } else {
    print_camera("camera: ", j["camera"]);
  }
}

}  // namespace wsm::cli
