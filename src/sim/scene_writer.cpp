// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/scene_writer.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/ply.h"

namespace fs = std::filesystem;

namespace wsm::sim {

const char* to_string(SensorKind kind) {
  switch (kind) {
    case SensorKind::rgbd: return "rgbd";
    case SensorKind::stereo: return "stereo";
    case SensorKind::tof: return "tof";
  }
  return "unknown";
}

namespace {

nlohmann::json matrix_rows(const core::Pose& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

nlohmann::json plane_json(const char* name, const core::Plane& p) {
  return {{"name", name}, {"normal", {p.normal.x(), p.normal.y(), p.normal.z()}}, {"d", p.offset}};
}

void write_labels_png(const fs::path& path, const core::Image<std::uint32_t>& labels) {
  cv::Mat m(labels.height, labels.width, CV_16UC1);
  for (int v = 0; v < labels.height; ++v) {
    for (int u = 0; u < labels.width; ++u) m.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min<std::uint32_t>(labels.at(u, v), 65535));
  }
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", m, bytes);
  io::write_file_atomic(path, {reinterpret_cast<const char*>(bytes.data()), bytes.size()});
}

std::string pose_text(const core::Pose& T) {
  std::string s;
  char buf[64];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g%c", T(r, c), c == 3 ? '\n' : ' ');
      s += buf;
    }
  }
  return s;
}

}  // namespace

void write_sim_output(const fs::path& dir, const Scene& scene, const std::vector<SensorFrame>& views,
                      const SensorParams& sensor) {
  std::error_code ec;
  fs::create_directories(dir / "models", ec);
  if (ec) throw io::FileError(dir.string(), "cannot create the output folder: " + ec.message());
  nlohmann::json j;
  j["generator"] = "wsm sim";
  j["seed"] = scene.seed;
  j["sensor"] = to_string(sensor.kind);
  j["noise"] = sensor.noise;
  // Absent from older files: false. The models' appearance itself is in their PLY files.
  j["textureless"] = scene.textureless;
  j["objects"] = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const ObjectModel& m = scene.models[i];
    nlohmann::json oj = {{"id", o.id}, {"model", o.model}, {"known", o.known}, {"target", o.target},
                         {"label", o.label()}, {"T_world_object", matrix_rows(o.T_world_object)},
                         {"mesh", "models/" + m.name + ".ply"}};
    io::write_ply(dir / "models" / (m.name + ".ply"), m.mesh);
    // Only a texture that is written is named (a textureless model has vertex colours instead).
    if (!m.mesh.texture.empty()) {
      io::write_image(dir / "models" / (m.name + ".png"), m.mesh.texture);
      oj["texture"] = "models/" + m.name + ".png";
    }
    oj["footprint_radius_m"] = m.footprint_radius_m;
    oj["height_m"] = m.height_m;
    j["objects"].push_back(std::move(oj));
  }
  j["planes"] = {plane_json("table", scene.table_plane), plane_json("floor", scene.floor_plane),
                 plane_json("wall", scene.wall_plane)};
  j["table"] = {{"size_m", {scene.table_size_m.x(), scene.table_size_m.y()}}, {"height_m", scene.table_height_m}};
  j["labels"] = {{"background", 0}, {"floor", kFloorLabel}, {"wall", kWallLabel}, {"table", kTableLabel},
                 {"first_object", kFirstObjectLabel}};
  j["views"] = nlohmann::json::array();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const SensorFrame& f = views[i];
    char name[32];
    std::snprintf(name, sizeof name, "view_%02zu", i);
    const fs::path vd = dir / name;
    fs::create_directories(vd, ec);
    if (ec) throw io::FileError(vd.string(), "cannot create the view folder: " + ec.message());
    io::CameraInfo info;
    info.camera = f.camera;
    const nlohmann::json intr = {{"fx", f.camera.fx}, {"fy", f.camera.fy}, {"cx", f.camera.cx}, {"cy", f.camera.cy},
                                 {"width", f.camera.width}, {"height", f.camera.height}};
    io::write_intrinsics(vd / "intrinsics.json", info);
    io::write_file_atomic(vd / "pose.txt", pose_text(f.T_world_camera));
    write_labels_png(vd / "labels.png", f.labels);
    nlohmann::json view = {{"folder", name}, {"intrinsics", intr}, {"T_world_camera", matrix_rows(f.T_world_camera)}};
    if (sensor.kind == SensorKind::stereo) {
      io::write_image(vd / "left.png", f.color);
      io::write_image(vd / "right.png", f.right);
      const nlohmann::json stereo = {{"fx", f.camera.fx}, {"fy", f.camera.fy}, {"cx", f.camera.cx}, {"cy", f.camera.cy},
                                     {"width", f.camera.width}, {"height", f.camera.height}, {"baseline_m", f.baseline_m},
                                     {"rectified", true}, {"note", "right camera at +baseline along the left x axis"}};
      io::write_file_atomic(vd / "stereo.json", stereo.dump(2) + "\n");
      view["baseline_m"] = f.baseline_m;
    } else {
      io::write_image(vd / "color.png", f.color);
      io::write_depth_png(vd / "depth.png", f.depth, 0.001);
    }
    j["views"].push_back(view);
  }
  io::write_file_atomic(dir / "scene.json", j.dump(2) + "\n");
}

}  // namespace wsm::sim
