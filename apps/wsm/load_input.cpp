// SPDX-License-Identifier: BSD-3-Clause
#include "load_input.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/mesh_io.h"
#include "wsm/io/pcd.h"
#include "wsm/io/ply.h"

namespace fs = std::filesystem;

namespace wsm::cli {

void RgbdOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--depth", depth, "Depth image of an RGB-D pair (16-bit PNG or float TIFF)");
  cmd.add_option("--color", color, "Colour image registered to --depth (optional)");
  cmd.add_option("--intrinsics", intrinsics,
                 "Camera intrinsics of --depth: JSON, camera_info YAML, PCL XML or 3x3 text");
  cmd.add_option("--depth-scale", depth_scale,
                 "Metres per raw unit of a 16-bit depth image (0.001 = mm, 0.0002 = TUM)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--scale", scale, "Multiply all positions by this (0.001 for models in mm, e.g. BOP)")
      ->check(CLI::PositiveNumber);
}

CameraCloud camera_frame_cloud(core::Cloud cloud, const std::string& path) {
  CameraCloud out;
  core::Cloud in_sensor = core::transformed(cloud, cloud.T_cloud_sensor.inverse());
  std::optional<core::PinholeCamera> cam = core::fit_pinhole(in_sensor);
  if (cam) {
    out.T_world_camera = cloud.T_cloud_sensor;
    out.cloud = std::move(in_sensor);
  } else if ((cam = core::fit_pinhole(cloud))) {
    spdlog::warn("{}: its VIEWPOINT is not the camera's pose (no pinhole fits the points in that frame); using the "
                 "cloud's own frame as the camera frame",
                 path);
    out.cloud = std::move(cloud);
  } else {
    throw std::invalid_argument(path + " is not an organized camera-frame cloud (no pinhole fits its pixels): free "
                                       "space needs depth images; give an RGB-D pair or a dataset folder");
  }
  out.cloud.T_cloud_sensor = core::Pose::Identity();
  out.camera = *cam;
  return out;
}

core::Cloud frame_to_cloud(const io::Frame& frame) {
  if (!frame.cloud.empty()) return frame.cloud;
  if (frame.depth.empty() || !frame.camera) {
    throw std::invalid_argument("frame " + frame.name + " has no depth image with intrinsics");
  }
  if (frame.color.channels == 3 && frame.color.width == frame.depth.width &&
      frame.color.height == frame.depth.height) {
    return core::cloud_from_rgbd(frame.depth, frame.color, *frame.camera);
  }
  return core::cloud_from_depth(frame.depth, *frame.camera);
}

namespace {

void apply_scale(LoadedInput& in, double scale) {
  if (scale == 1.0) return;
  const auto s = static_cast<float>(scale);
  for (auto& p : in.cloud.positions) p *= s;
  in.mesh.scale(s);
}

LoadedInput load_input_untimed(const std::string& path, const RgbdOptions& rgbd);

}  // namespace

LoadedInput load_input(const std::string& path, const RgbdOptions& rgbd) {
  const auto start = std::chrono::steady_clock::now();
  LoadedInput in = load_input_untimed(path, rgbd);
  apply_scale(in, rgbd.scale);
  const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
  spdlog::debug("loaded {} ({}) in {:.1f} ms", rgbd.given() ? rgbd.depth : path, in.format, ms.count());
  return in;
}

StereoPairInput read_stereo_pair(const std::string& left, const std::string& right, const std::string& intrinsics,
                                 double baseline_m) {
  StereoPairInput in;
  in.left = io::read_image(left);
  in.right = io::read_image(right);
  if (in.left.width != in.right.width || in.left.height != in.right.height) {
    throw std::invalid_argument(left + " and " + right + " differ in size: a rectified pair has images of one size");
  }
  if (!intrinsics.empty()) {
    in.camera = io::read_intrinsics(intrinsics, {in.left.width, in.left.height}).camera;
    if (!(baseline_m > 0)) throw std::invalid_argument("--intrinsics needs --baseline (metres, > 0)");
    in.baseline_m = baseline_m;
  } else if (baseline_m > 0) {
    throw std::invalid_argument("--baseline needs --intrinsics (the focal length turns disparity into depth)");
  }
  if (in.camera && (in.camera->width != in.left.width || in.camera->height != in.left.height)) {
    throw std::invalid_argument("the intrinsics are for " + std::to_string(in.camera->width) + "x" +
                                std::to_string(in.camera->height) + " images, the left image is " +
                                std::to_string(in.left.width) + "x" + std::to_string(in.left.height));
  }
  return in;
}

LoadedInput load_input_frame(const std::string& path, const RgbdOptions& rgbd, std::size_t frame,
                             const std::string& option) {
  LoadedInput in = load_input(path, rgbd);
  if (in.kind != InputKind::dataset) {
    if (frame > 0) throw std::invalid_argument(option + " is for dataset folders; " + path + " is one frame");
    return in;
  }
  if (frame >= in.dataset->size()) {
    throw std::invalid_argument(option + " " + std::to_string(frame) + ": " + path + " has " +
                                std::to_string(in.dataset->size()) + " frames");
  }
  if (frame > 0) {
    in.first_frame = in.dataset->read(frame);
    const io::Frame& f = in.first_frame;
    in.cloud = (!f.cloud.empty() || (!f.depth.empty() && f.camera)) ? frame_to_cloud(f) : core::Cloud{};
    apply_scale(in, rgbd.scale);
  }
  return in;
}

namespace {

LoadedInput load_input_untimed(const std::string& path, const RgbdOptions& rgbd) {
  LoadedInput in;
  if (rgbd.given()) {
    if (rgbd.intrinsics.empty()) {
      throw std::invalid_argument("--depth needs --intrinsics K (a camera file) to back-project it");
    }
    io::Frame f;
    f.name = fs::path(rgbd.depth).stem().string();
    f.depth = io::read_depth_image(rgbd.depth, {.metres_per_unit = rgbd.depth_scale});
    f.camera = io::read_intrinsics(rgbd.intrinsics, {f.depth.width, f.depth.height}).camera;
    if (f.camera->width != f.depth.width || f.camera->height != f.depth.height) {
      throw io::FileError(rgbd.intrinsics, "is for " + std::to_string(f.camera->width) + "x" +
                                               std::to_string(f.camera->height) + " images but " +
                                               rgbd.depth + " is " + std::to_string(f.depth.width) +
                                               "x" + std::to_string(f.depth.height));
    }
    if (!rgbd.color.empty()) {
      f.color = io::read_image(rgbd.color);
      if (f.color.channels != 3 || f.color.width != f.depth.width || f.color.height != f.depth.height) {
        throw io::FileError(rgbd.color, "must be an RGB image of the depth image's size");
      }
    }
    in.kind = InputKind::rgbd;
    in.format = "rgbd";
    in.cloud = frame_to_cloud(f);
    return in;
  }
  if (path.empty()) throw std::invalid_argument("name an INPUT file or folder, or --depth D --intrinsics K");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    in.kind = InputKind::dataset;
    io::DatasetParams params;
    if (!rgbd.intrinsics.empty()) {
      // Readers size the camera to each frame's images; the fallback only fills a file
      // without a size.
      params.camera = io::read_intrinsics(rgbd.intrinsics, {640, 480}).camera;
    }
    in.dataset = io::open_dataset(path, params);
    in.format = std::string(io::to_string(in.dataset->kind()));
    if (in.dataset->size() > 0) {
      in.first_frame = in.dataset->read(0);
      const io::Frame& f = in.first_frame;
      if (!f.cloud.empty() || (!f.depth.empty() && f.camera)) in.cloud = frame_to_cloud(f);
    }
    return in;
  }
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pcd") {
    in.format = "pcd";
    in.cloud = io::read_pcd(path);
  } else if (ext == ".ply") {
    in.format = "ply";
    io::PlyData ply = io::parse_ply(io::read_file(path), path);
    if (ply.mesh.triangles.empty()) {
      in.cloud = io::ply_to_cloud(std::move(ply));
    } else {
      in.kind = InputKind::mesh;
      in.mesh = std::move(ply.mesh);
    }
  } else if (ext == ".obj" || ext == ".stl" || ext == ".dae" || ext == ".gltf" || ext == ".glb" ||
             ext == ".off" || ext == ".fbx" || ext == ".3ds") {
    in.kind = InputKind::mesh;
    in.format = ext.substr(1);
    in.mesh = io::load_mesh(path);
  } else if (!fs::exists(path)) {
    throw io::FileError(path, "does not exist (a file or a dataset folder)");
  } else {
    throw io::FileError(path, "has an extension wsm does not read (use .pcd, .ply, a mesh such as "
                              ".obj/.stl/.dae/.gltf, a dataset folder, or --depth/--intrinsics)");
  }
  return in;
}

}  // namespace

std::vector<std::size_t> parse_frames(const std::string& spec, std::size_t size) {
  std::size_t a = 0, b = size, step = 1;
  if (!spec.empty()) {
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (spec.back() == ':') parts.emplace_back();
    auto num = [&](const std::string& s, std::size_t dflt) -> std::size_t {
      if (s.empty()) return dflt;
      std::size_t used = 0;
      long long v = -1;
      try {
        v = std::stoll(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || v < 0) throw std::invalid_argument("--frames " + spec + ": expected A:B:STEP with numbers >= 0");
      return static_cast<std::size_t>(v);
    };
    if (parts.empty() || parts.size() > 3) throw std::invalid_argument("--frames " + spec + ": expected A:B:STEP");
    a = num(parts[0], 0);
    b = parts.size() > 1 ? std::min(num(parts[1], size), size) : std::min(a + 1, size);
    step = parts.size() > 2 ? num(parts[2], 1) : 1;
    if (step == 0) throw std::invalid_argument("--frames " + spec + ": STEP must be >= 1");
  }
  std::vector<std::size_t> out;
  for (std::size_t i = a; i < b; i += step) out.push_back(i);
  if (out.empty()) {
    throw std::invalid_argument("--frames " + spec + " selects no frame of " + std::to_string(size));
  }
  return out;
}

}  // namespace wsm::cli
