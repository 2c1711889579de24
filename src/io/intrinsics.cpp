// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/io/intrinsics.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/text_scan.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::io {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw FileError(source, problem);
}

// Fills the size from the fallback when missing, then validates.
CameraInfo finish(CameraInfo info, const std::string& source, const IntrinsicsParams& params) {
  core::PinholeCamera& c = info.camera;
  if (c.width <= 0) c.width = params.fallback_width;
  if (c.height <= 0) c.height = params.fallback_height;
  if (c.width <= 0 || c.height <= 0) {
    fail(source, "gives no image size; pass the width and height of the images it belongs to");
  }
  try {
    c.validate("intrinsics");
  } catch (const std::invalid_argument& e) {
    fail(source, std::string("has invalid intrinsics: ") + e.what());
  }
  return info;
}

void from_matrix_row_major(const std::vector<double>& k, core::PinholeCamera& c,
                           const std::string& source) {
  if (k.size() != 9) fail(source, "camera matrix has " + std::to_string(k.size()) + " values, expected 9");
  if (k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1) {
    fail(source, "camera matrix is not of the form [fx 0 cx; 0 fy cy; 0 0 1] (skew is not supported)");
  }
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
}

// ---- JSON -----------------------------------------------------------------------------------

CameraInfo parse_json(std::string_view content, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(content);
  } catch (const nlohmann::json::exception& e) {
    fail(source, std::string("is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(source, "JSON intrinsics must be an object");
  CameraInfo info;
  core::PinholeCamera& c = info.camera;
  auto number = [&](const char* key) -> double {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number()) fail(source, std::string("has no number '") + key + "'");
    return it->get<double>();
  };
  auto numbers = [&](const nlohmann::json& arr, const char* key) {
    std::vector<double> v;
    if (!arr.is_array()) fail(source, std::string("'") + key + "' is not an array");
    for (const auto& x : arr) {
      if (!x.is_number()) fail(source, std::string("'") + key + "' holds a non-number");
      v.push_back(x.get<double>());
    }
    return v;
  };
  try {
    if (j.contains("intrinsic_matrix")) {  // Open3D: column-major 3x3
      const std::vector<double> m = numbers(j["intrinsic_matrix"], "intrinsic_matrix");
      if (m.size() != 9) fail(source, "intrinsic_matrix needs 9 values");
      from_matrix_row_major({m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}, c, source);
    } else if (j.contains("K") || j.contains("cam_K")) {
      const char* key = j.contains("K") ? "K" : "cam_K";
      from_matrix_row_major(numbers(j[key], key), c, source);
    } else {
      c.fx = number("fx");
      c.fy = number("fy");
      c.cx = number("cx");
      c.cy = number("cy");
    }
    auto dimension = [&](const char* key) {
      const double d = number(key);
      if (!(d > 0 && d <= (1 << 20) && d == std::floor(d))) {
        fail(source, std::string("'") + key + "' is not a positive whole number");
      }
      return static_cast<int>(d);
    };
    if (j.contains("width")) c.width = dimension("width");
    if (j.contains("height")) c.height = dimension("height");
    if (j.contains("depth_scale")) info.depth_scale = number("depth_scale");
    if (j.contains("distortion")) info.distortion = numbers(j["distortion"], "distortion");
    if (j.contains("distortion_model") && j["distortion_model"].is_string()) {
      info.distortion_model = j["distortion_model"].get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    fail(source, std::string("has malformed intrinsics JSON: ") + e.what());
  }
  return info;
}

// ---- YAML (the subset calibration files use) -------------------------------------------------
// Flattens a block-structured YAML document into "parent.child" → raw value text. Flow
// sequences may span lines; block sequences ("- x") are gathered into "[x, ...]". Tags such as
// !!opencv-matrix are dropped. No recursion, so hostile nesting cannot exhaust the stack.
std::map<std::string, std::string> flatten_yaml(std::string_view content, const std::string& source) {
  std::map<std::string, std::string> out;
  std::vector<std::pair<std::size_t, std::string>> stack;  // (indent, key path)
  std::string pending_key;  // key whose flow sequence continues on later lines
  std::string last_key;     // key that block sequence items attach to
  std::size_t pos = 0;
  while (pos < content.size()) {
    std::size_t eol = content.find('\n', pos);
    if (eol == std::string_view::npos) eol = content.size();
    std::string_view line = content.substr(pos, eol - pos);
    pos = eol + 1;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    if (!pending_key.empty()) {
      out[pending_key] += " " + std::string(trim(line));
      if (line.find(']') != std::string_view::npos) pending_key.clear();
      continue;
    }
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string_view::npos) continue;
    const std::string_view body = trim(line);
    if (body.empty() || body.front() == '%' || body == "---" || body == "...") continue;
    if (body.front() == '-' && (body.size() == 1 || body[1] == ' ')) {
      if (last_key.empty()) fail(source, "YAML list item without a key");
      std::string& v = out[last_key];
      const std::string item(trim(body.substr(1)));
      v = v.empty() || v == "[]" ? "[" + item + "]" : v.substr(0, v.size() - 1) + ", " + item + "]";
      continue;
    }
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) fail(source, "YAML line '" + std::string(body.substr(0, 60)) + "' has no ':'");
    std::string key(trim(body.substr(0, colon)));
    std::string_view value = trim(body.substr(colon + 1));
    if (value.substr(0, 2) == "!!") {  // a tag such as !!opencv-matrix
      const std::size_t sp = value.find(' ');
      value = sp == std::string_view::npos ? std::string_view{} : trim(value.substr(sp));
    }
    while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
    const std::string path = stack.empty() ? key : stack.back().second + "." + key;
    if (stack.size() > 64) fail(source, "YAML nesting is deeper than 64 levels");
    if (value.empty()) {
      stack.emplace_back(indent, path);
      last_key = path;
      continue;
    }
    std::string v(value);
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
      v = v.substr(1, v.size() - 2);
    }
    out[path] = v;
    last_key = path;
    if (!v.empty() && v.front() == '[' && v.find(']') == std::string::npos) pending_key = path;
  }
  if (!pending_key.empty()) fail(source, "YAML list '" + pending_key + "' is not closed with ']'");
  return out;
}

std::vector<double> parse_number_list(std::string_view text, const std::string& key,
                                      const std::string& source) {
  text = trim(text);
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') {
    fail(source, "'" + key + "' is not a [ ... ] list");
  }
  std::vector<double> v;
  std::string_view rest = text.substr(1, text.size() - 2);
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    if (!item.empty()) {
      double d = 0;
      if (!parse_double(item, d)) fail(source, "'" + key + "' holds '" + std::string(item.substr(0, 30)) + "', not a number");
      v.push_back(d);
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return v;
}

CameraInfo parse_yaml(std::string_view content, const std::string& source) {
  const auto kv = flatten_yaml(content, source);
  CameraInfo info;
  const auto k = kv.find("camera_matrix.data");
  if (k == kv.end()) fail(source, "YAML has no camera_matrix.data");
  from_matrix_row_major(parse_number_list(k->second, k->first, source), info.camera, source);
  auto integer = [&](const char* key) {
    const auto it = kv.find(key);
    std::int64_t v = 0;
    if (it == kv.end()) return 0;
    if (!parse_int(it->second, v) || v <= 0 || v > (1 << 20)) {
      fail(source, std::string("'") + key + "' is not a positive whole number");
    }
    return static_cast<int>(v);
  };
  info.camera.width = integer("image_width");
  info.camera.height = integer("image_height");
  if (const auto d = kv.find("distortion_coefficients.data"); d != kv.end()) {
    info.distortion = parse_number_list(d->second, d->first, source);
  }
  if (const auto m = kv.find("distortion_model"); m != kv.end()) info.distortion_model = m->second;
  return info;
}

// ---- PCL grabber XML ------------------------------------------------------------------------

CameraInfo parse_pcl_xml(std::string_view content, const std::string& source) {
  // Prefer the <depth> block (the cloud is in the depth camera's frame), else the whole text.
  std::string_view scope = content;
  if (const std::size_t a = content.find("<depth>"); a != std::string_view::npos) {
    const std::size_t b = content.find("</depth>", a);
    scope = content.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a);
  }
  auto tag = [&](const std::string& name) {
    const std::string open = "<" + name + ">", close = "</" + name + ">";
    const std::size_t a = scope.find(open);
    const std::size_t b = a == std::string_view::npos ? a : scope.find(close, a);
    double v = 0;
    if (b == std::string_view::npos || !parse_double(trim(scope.substr(a + open.size(), b - a - open.size())), v)) {
      fail(source, "XML has no number in <" + name + ">");
    }
    return v;
  };
  CameraInfo info;
  info.camera.fx = tag("focal_length_x");
  info.camera.fy = tag("focal_length_y");
  info.camera.cx = tag("principal_point_x");
  info.camera.cy = tag("principal_point_y");
  return info;
}

// ---- plain text -----------------------------------------------------------------------------

CameraInfo parse_text(std::string_view content, const std::string& source) {
  std::vector<double> v;
  for (std::string_view tok : split_ws(content, 16)) {
    double d = 0;
    if (!parse_double(tok, d)) fail(source, "is not a known intrinsics format (JSON, camera_info YAML, PCL XML, or numbers)");
    v.push_back(d);
  }
  CameraInfo info;
  if (v.size() == 9) {
    from_matrix_row_major(v, info.camera, source);
  } else if (v.size() == 4 || v.size() == 6) {
    info.camera.fx = v[0];
    info.camera.fy = v[1];
    info.camera.cx = v[2];
    info.camera.cy = v[3];
    if (v.size() == 6) {
      if (v[4] != std::floor(v[4]) || v[5] != std::floor(v[5]) || v[4] > 1e6 || v[5] > 1e6) {
        fail(source, "width and height must be whole numbers");
      }
      info.camera.width = static_cast<int>(v[4]);
      info.camera.height = static_cast<int>(v[5]);
    }
  } else {
    fail(source, "holds " + std::to_string(v.size()) +
                     " numbers; expected a 3x3 matrix (9) or fx fy cx cy [width height]");
  }
  return info;
}

}  // namespace

CameraInfo parse_intrinsics(std::string_view content, const std::string& source,
                            const IntrinsicsParams& params) {
  const std::string_view t = trim(content);
  if (t.empty()) fail(source, "is empty");
  CameraInfo info;
  if (t.front() == '{') info = parse_json(t, source);
  else if (t.front() == '<') info = parse_pcl_xml(t, source);
  else if (t.find("camera_matrix") != std::string_view::npos) info = parse_yaml(t, source);
  else info = parse_text(t, source);
  return finish(std::move(info), source, params);
}

CameraInfo read_intrinsics(const std::filesystem::path& path, const IntrinsicsParams& params) {
  return parse_intrinsics(read_file(path, 16 << 20), path.string(), params);
}

std::string encode_camera_info_yaml(const CameraInfo& info, std::string_view camera_name) {
  const core::PinholeCamera& c = info.camera;
  std::ostringstream o;
  o.precision(17);
  o << "image_width: " << c.width << "\nimage_height: " << c.height << "\ncamera_name: "
    << camera_name << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << c.fx << ", 0, " << c.cx
    << ", 0, " << c.fy << ", " << c.cy << ", 0, 0, 1]\n";
  o << "distortion_model: " << (info.distortion_model.empty() ? "plumb_bob" : info.distortion_model)
    << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << info.distortion.size() << "\n  data: [";
  for (std::size_t i = 0; i < info.distortion.size(); ++i) o << (i ? ", " : "") << info.distortion[i];
  o << "]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, 0, "
    << c.fy << ", " << c.cy << ", 0, 0, 0, 1, 0]\n";
  return o.str();
}

std::string encode_intrinsics_json(const CameraInfo& info) {
  const core::PinholeCamera& c = info.camera;
  nlohmann::json j{{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
                   {"width", c.width}, {"height", c.height}};
  if (!info.distortion_model.empty()) j["distortion_model"] = info.distortion_model;
  if (!info.distortion.empty()) j["distortion"] = info.distortion;
  if (info.depth_scale) j["depth_scale"] = *info.depth_scale;
  return j.dump(2) + "\n";
}

void write_intrinsics(const std::filesystem::path& path, const CameraInfo& info) {
  info.camera.validate("wsm::io::write_intrinsics");
  write_file_atomic(path, path.extension() == ".json" ? encode_intrinsics_json(info)
                                                      : encode_camera_info_yaml(info));
}

}  // namespace wsm::io
