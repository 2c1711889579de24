// SPDX-License-Identifier: BSD-3-Clause
#include "calibrate_common.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "json_out.h"
#include "wsm/core/parallel.h"
#include "wsm/io/image_io.h"

namespace wsm::cli {

void add_pattern_options(CLI::App& cmd, PatternOptions& opt) {
  cmd.add_option("--pattern", opt.size, "Inner corners of the board per row and column, WxH")->capture_default_str();
  cmd.add_option("--square", opt.square_m, "Side of a square, metres (measure the print)")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd.add_flag("--charuco", opt.charuco, "The board is a ChArUco board (partial views suffice)");
  cmd.add_option("--marker", opt.marker_m, "ChArUco: side of a marker, metres (default 0.73 of the square)");
  cmd.add_option("--dictionary", opt.dictionary, "ChArUco: OpenCV's predefined ArUco dictionary id (0 = DICT_4X4_50)")
      ->capture_default_str();
}

sensing::PatternSpec pattern_spec(const PatternOptions& opt) {
  sensing::PatternSpec spec;
  sensing::parse_pattern_size(opt.size, spec);
  spec.square_m = opt.square_m;
  if (opt.charuco) {
    spec.kind = sensing::PatternKind::charuco;
    spec.marker_m = opt.marker_m > 0 ? opt.marker_m : 0.73 * opt.square_m;
    spec.dictionary = opt.dictionary;
  }
  spec.validate("--pattern");
  return spec;
}

nlohmann::json pattern_json(const sensing::PatternSpec& spec) {
  nlohmann::json j{{"type", std::string(sensing::to_string(spec.kind))},
                   {"inner_cols", spec.cols},
                   {"inner_rows", spec.rows},
                   {"square_m", spec.square_m}};
  if (spec.kind == sensing::PatternKind::charuco) {
    j["marker_m"] = spec.marker_m;
    j["dictionary"] = spec.dictionary;
  }
  return j;
}

namespace {
bool is_image(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" ||
         ext == ".pgm" || ext == ".ppm";
}
}  // namespace

std::vector<std::string> image_list(const std::vector<std::string>& args, const std::string& prefix,
                                    const std::string& what) {
  std::vector<std::string> files;
  for (const auto& a : args) {
    const std::filesystem::path p(a);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file() && is_image(e.path()) && name.rfind(prefix, 0) == 0) found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(p)) {
      files.push_back(a);
    } else {
      throw std::invalid_argument(what + ": " + a + " does not exist");
    }
  }
  if (files.empty()) {
    throw std::invalid_argument(what + ": no images" +
                                (prefix.empty() ? std::string() : " named " + prefix + "*") + " in the arguments");
  }
  return files;
}

nlohmann::json camera_json(const io::CameraInfo& info) {
  const auto& c = info.camera;
  return {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"width", c.width}, {"height", c.height},
          {"distortion_model", info.distortion_model}, {"distortion", info.distortion}};
}

void print_camera(const char* label, const nlohmann::json& c) {
  std::printf("%s fx %.2f  fy %.2f  cx %.2f  cy %.2f px (%dx%d)", label, c["fx"].get<double>(), c["fy"].get<double>(),
              c["cx"].get<double>(), c["cy"].get<double>(), c["width"].get<int>(), c["height"].get<int>());
  if (!c["distortion"].empty()) {
    std::printf(", distortion %s", c["distortion_model"].get<std::string>().c_str());
    for (const auto& x : c["distortion"]) std::printf(" %.5f", x.get<double>());
  }
  std::printf("\n");
}

nlohmann::json transform_json(const core::Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"matrix", pose_row_major(T)},
          {"translation_m", vec3(T.translation())},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"rotation_deg", Eigen::AngleAxisd(T.linear()).angle() * 180.0 / M_PI}};
}

void print_transform(const char* label, const nlohmann::json& transform) {
  const auto& t = transform["translation_m"];
  const auto& q = transform["quaternion_xyzw"];
  std::printf("%s translation (%.4f, %.4f, %.4f) m, quaternion xyzw (%.5f, %.5f, %.5f, %.5f)\n", label,
              t[0].get<double>(), t[1].get<double>(), t[2].get<double>(), q[0].get<double>(), q[1].get<double>(),
              q[2].get<double>(), q[3].get<double>());
}

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::vector<sensing::PatternView> detect_views(const std::vector<std::string>& files, const sensing::PatternSpec& spec,
                                               int& width, int& height) {
  std::vector<sensing::PatternView> views(files.size());
  std::vector<std::pair<int, int>> sizes(files.size());
  core::parallel_chunks(files.size(), 2, [&](std::size_t k) {
    const core::ImageU8 image = io::read_image(files[k]);
    sizes[k] = {image.width, image.height};
    views[k].name = base_name(files[k]);
    views[k].detection = sensing::detect_pattern(image, spec);
  });
  width = sizes[0].first;
  height = sizes[0].second;
  for (std::size_t k = 1; k < files.size(); ++k) {
    if (sizes[k] != sizes[0]) {
      throw std::invalid_argument(files[k] + " is " + std::to_string(sizes[k].first) + "x" +
                                  std::to_string(sizes[k].second) + ", the first image " + std::to_string(width) + "x" +
                                  std::to_string(height) + ": one camera's images must all have one size");
    }
  }
  return views;
}

nlohmann::json views_json(const std::vector<sensing::ViewResidual>& views,
                          const std::vector<sensing::PatternView>& detections) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < views.size(); ++k) {
    nlohmann::json v{{"name", views[k].name}, {"used", views[k].used}, {"points", views[k].points}};
    if (views[k].points > 0) {
      v["rms_px"] = views[k].rms_px;
      v["max_px"] = views[k].max_px;
    }
    if (k < detections.size() && !detections[k].detection.found) v["not_found"] = detections[k].detection.reason;
    out.push_back(v);
  }
  return out;
}

void print_views(const nlohmann::json& views) {
  for (const auto& v : views) {
    if (v.contains("not_found")) {
      std::printf("  %-24s pattern not found: %s\n", v["name"].get<std::string>().c_str(),
                  v["not_found"].get<std::string>().c_str());
    } else if (v.contains("rms_px")) {
      std::printf("  %-24s %3d corners, rms %.3f px, max %.3f px%s\n", v["name"].get<std::string>().c_str(),
                  v["points"].get<int>(), v["rms_px"].get<double>(), v["max_px"].get<double>(),
                  v["used"].get<bool>() ? "" : "  (dropped as an outlier)");
    } else {
      std::printf("  %-24s not used\n", v["name"].get<std::string>().c_str());
    }
  }
}

}  // namespace wsm::cli
