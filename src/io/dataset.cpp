// SPDX-License-Identifier: BSD-3-Clause
// Readers of the dataset layouts wsm is tested and benchmarked on.
#include "wsm/io/dataset.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/text_scan.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/pcd.h"

namespace fs = std::filesystem;

namespace wsm::io {

std::string_view to_string(DatasetKind kind) {
  switch (kind) {
    case DatasetKind::seven_scenes: return "7scenes";
    case DatasetKind::tum_pairs: return "tum_pairs";
    case DatasetKind::tum_sequence: return "tum_sequence";
    case DatasetKind::bop_scene: return "bop_scene";
    case DatasetKind::pcd_sequence: return "pcd_sequence";
    case DatasetKind::wsm_sim: return "wsm_sim";
  }
  return "unknown";
}

core::Pose parse_pose_matrix(std::string_view content, const std::string& source) {
  const auto tok = split_ws(content, 17);
  if (tok.size() != 16) throw FileError(source, "needs 16 numbers (a 4x4 pose), has " + std::to_string(tok.size()));
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    if (!parse_double(tok[i], m(i / 4, i % 4)) || !std::isfinite(m(i / 4, i % 4))) {
      throw FileError(source, "pose value '" + std::string(tok[i].substr(0, 30)) + "' is not a finite number");
    }
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
    throw FileError(source, "pose matrix's last row is not 0 0 0 1");
  }
  try {
    return core::make_pose(Eigen::Matrix3d(m.topLeftCorner<3, 3>()), Eigen::Vector3d(m.topRightCorner<3, 1>()));
  } catch (const std::invalid_argument&) {
    throw FileError(source, "pose matrix's rotation part is not a rotation");
  }
}

namespace {

std::vector<fs::path> list_files(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.is_regular_file(ec)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void check_index(std::size_t i, std::size_t n) {
  if (i >= n) throw std::out_of_range("[wsm::io::DatasetReader::read] frame " + std::to_string(i) + " of " + std::to_string(n));
}

nlohmann::json read_json(const fs::path& path) {
  try {
    return nlohmann::json::parse(read_file(path, 1ULL << 30));
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path.string(), std::string("is not valid JSON: ") + e.what());
  }
}

// ---- 7-Scenes -------------------------------------------------------------------------------

class SevenScenesReader final : public DatasetReader {
 public:
  SevenScenesReader(fs::path folder, std::vector<std::string> stems, const DatasetParams& p)
      : DatasetReader(std::move(folder)), stems_(std::move(stems)) {
    const fs::path k = this->folder() / "camera-intrinsics.txt";
    if (p.camera) {
      camera_ = *p.camera;
    } else if (fs::exists(k)) {
      camera_ = read_intrinsics(k, {640, 480}).camera;
    } else {
      camera_ = core::PinholeCamera{585, 585, 320, 240, 640, 480};  // the 7-Scenes default
    }
  }
  DatasetKind kind() const override { return DatasetKind::seven_scenes; }
  std::size_t size() const override { return stems_.size(); }
  std::string frame_name(std::size_t i) const override { check_index(i, size()); return stems_[i]; }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    const fs::path base = folder() / stems_[i];
    Frame f;
    f.name = stems_[i];
    f.camera = camera_;
    for (const char* ext : {".color.png", ".color.jpg"}) {
      if (fs::exists(base.string() + ext)) {
        f.color = read_image(base.string() + ext);
        break;
      }
    }
    f.depth = read_depth_image(base.string() + ".depth.png", {.metres_per_unit = 0.001});
    f.camera->width = f.depth.width;
    f.camera->height = f.depth.height;
    // 7-Scenes marks missing depth as 65535 as well as 0.
    for (float& z : f.depth.data) if (z > 65.0f) z = std::numeric_limits<float>::quiet_NaN();
    const fs::path pose = base.string() + ".pose.txt";
    if (fs::exists(pose)) f.T_world_camera = parse_pose_matrix(read_file(pose, 1 << 16), pose.string());
    return f;
  }

 private:
  std::vector<std::string> stems_;
  core::PinholeCamera camera_;
};

// ---- TUM pairs (N.png + N_depth.png) -------------------------------------------------------

class TumPairsReader final : public DatasetReader {
 public:
  TumPairsReader(fs::path folder, std::vector<std::string> stems, const DatasetParams& p)
      : DatasetReader(std::move(folder)), stems_(std::move(stems)),
        camera_(p.camera.value_or(core::PinholeCamera{520.9, 521.0, 325.1, 249.7, 640, 480})) {}
  DatasetKind kind() const override { return DatasetKind::tum_pairs; }
  std::size_t size() const override { return stems_.size(); }
  std::string frame_name(std::size_t i) const override { check_index(i, size()); return stems_[i]; }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    Frame f;
    f.name = stems_[i];
    f.color = read_image(folder() / (stems_[i] + ".png"));
    f.depth = read_depth_image(folder() / (stems_[i] + "_depth.png"), {.metres_per_unit = 1.0 / 5000.0});
    f.camera = camera_;
    f.camera->width = f.depth.width;
    f.camera->height = f.depth.height;
    return f;
  }

 private:
  std::vector<std::string> stems_;
  core::PinholeCamera camera_;
};

// ---- TUM RGB-D benchmark layout (rgb.txt, depth.txt, optional groundtruth.txt) -------------

// "timestamp value..." lines of a TUM list file; '#' lines are comments.
std::vector<std::pair<double, std::vector<std::string>>> read_tum_list(const fs::path& path,
                                                                       std::size_t values) {
  std::vector<std::pair<double, std::vector<std::string>>> rows;
  const std::string text = read_file(path, 1ULL << 28);
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const auto tok = split_ws(line, values + 2);
    double t = 0;
    if (tok.size() != values + 1 || !parse_double(tok[0], t) || !std::isfinite(t)) {
      throw FileError(path.string(), "line " + std::to_string(line_no) + " is not 'timestamp' + " +
                                         std::to_string(values) + " values");
    }
    std::vector<std::string> v;
    for (std::size_t k = 1; k < tok.size(); ++k) v.emplace_back(tok[k]);
    rows.emplace_back(t, std::move(v));
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return rows;
}

// Index of the row nearest in time to `t` within `max_dt` seconds, or -1.
template <typename Rows>
long nearest(const Rows& rows, double t, double max_dt) {
  auto it = std::lower_bound(rows.begin(), rows.end(), t,
                             [](const auto& row, double x) { return row.first < x; });
  long best = -1;
  double best_dt = max_dt;
  for (auto c : {it, it == rows.begin() ? it : std::prev(it)}) {
    if (c == rows.end()) continue;
    const double dt = std::abs(c->first - t);
    if (dt <= best_dt) {
      best_dt = dt;
      best = static_cast<long>(c - rows.begin());
    }
  }
  return best;
}

class TumSequenceReader final : public DatasetReader {
 public:
  TumSequenceReader(fs::path folder, const DatasetParams& p)
      : DatasetReader(std::move(folder)),
        camera_(p.camera.value_or(core::PinholeCamera{525.0, 525.0, 319.5, 239.5, 640, 480})) {
    // Each depth image is paired with the colour image (and ground-truth pose) nearest in time,
    // within 20 ms, as the benchmark's associate.py does.
    const auto depth = read_tum_list(this->folder() / "depth.txt", 1);
    const auto rgb = read_tum_list(this->folder() / "rgb.txt", 1);
    std::vector<std::pair<double, std::vector<std::string>>> gt;
    if (fs::exists(this->folder() / "groundtruth.txt")) gt = read_tum_list(this->folder() / "groundtruth.txt", 7);
    for (const auto& [t, d] : depth) {
      const long c = nearest(rgb, t, 0.02);
      if (c < 0) continue;
      Entry e{t, d[0], rgb[c].second[0], std::nullopt};
      if (const long g = nearest(gt, t, 0.02); g >= 0) {
        double v[7];
        for (int k = 0; k < 7; ++k) {
          if (!parse_double(gt[g].second[k], v[k])) throw FileError((this->folder() / "groundtruth.txt").string(), "holds a non-number");
        }
        // tx ty tz qx qy qz qw: the pose of the colour camera in the world.
        e.T_world_camera = core::make_pose(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Quaterniond(v[6], v[3], v[4], v[5]));
      }
      entries_.push_back(std::move(e));
    }
  }
  DatasetKind kind() const override { return DatasetKind::tum_sequence; }
  std::size_t size() const override { return entries_.size(); }
  std::string frame_name(std::size_t i) const override {
    check_index(i, size());
    return fs::path(entries_[i].depth).stem().string();
  }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    const Entry& e = entries_[i];
    Frame f;
    f.name = frame_name(i);
    f.color = read_image(folder() / e.color);
    f.depth = read_depth_image(folder() / e.depth, {.metres_per_unit = 1.0 / 5000.0});
    f.camera = camera_;
    f.camera->width = f.depth.width;
    f.camera->height = f.depth.height;
    f.T_world_camera = e.T_world_camera;
    return f;
  }

 private:
  struct Entry {
    double time;
    std::string depth, color;
    std::optional<core::Pose> T_world_camera;
  };
  std::vector<Entry> entries_;
  core::PinholeCamera camera_;
};

// ---- BOP scene ------------------------------------------------------------------------------

class BopSceneReader final : public DatasetReader {
 public:
  BopSceneReader(fs::path folder, const DatasetParams&) : DatasetReader(std::move(folder)) {
    const fs::path cam_path = this->folder() / "scene_camera.json";
    const nlohmann::json cams = read_json(cam_path);
    const fs::path gt_path = this->folder() / "scene_gt.json";
    nlohmann::json gts = fs::exists(gt_path) ? read_json(gt_path) : nlohmann::json::object();
    for (const auto& img : list_files(this->folder() / "rgb")) {
      const std::string stem = img.stem().string();
      std::uint64_t id = 0;
      if (!parse_uint(stem, id)) continue;
      const std::string key = std::to_string(id);
      if (!cams.contains(key)) continue;  // an image without calibration is not a frame
      Entry e;
      e.name = stem;
      e.color = img;
      try {
        const auto& c = cams.at(key);
        std::vector<double> k = c.at("cam_K").get<std::vector<double>>();
        if (k.size() != 9) throw FileError(cam_path.string(), "cam_K of image " + key + " needs 9 values");
        e.camera = core::PinholeCamera{k[0], k[4], k[2], k[5], 0, 0};
        e.depth_scale_mm = c.value("depth_scale", 1.0);
        if (c.contains("cam_R_w2c") && c.contains("cam_t_w2c")) {
          e.T_camera_world = bop_pose(c.at("cam_R_w2c"), c.at("cam_t_w2c"), cam_path);
        }
        if (gts.contains(key)) {
          for (const auto& o : gts.at(key)) {
            {
            const int obj_id = o.at("obj_id").get<int>();
            char model[32];
            std::snprintf(model, sizeof model, "obj_%06d", obj_id);
            e.objects.push_back({obj_id, model, bop_pose(o.at("cam_R_m2c"), o.at("cam_t_m2c"), gt_path)});
          }
          }
        }
      } catch (const nlohmann::json::exception& ex) {
        throw FileError(cam_path.string(), "entry of image " + key + " is malformed: " + ex.what());
      }
      for (const char* ext : {".png", ".tif"}) {
        const fs::path d = this->folder() / "depth" / (stem + ext);
        if (fs::exists(d)) e.depth = d;
      }
      entries_.push_back(std::move(e));
    }
  }
  DatasetKind kind() const override { return DatasetKind::bop_scene; }
  std::size_t size() const override { return entries_.size(); }
  std::string frame_name(std::size_t i) const override { check_index(i, size()); return entries_[i].name; }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    const Entry& e = entries_[i];
    Frame f;
    f.name = e.name;
    f.color = read_image(e.color);
    core::PinholeCamera cam = e.camera;
    cam.width = f.color.width;
    cam.height = f.color.height;
    f.camera = cam;
    if (!e.depth.empty()) f.depth = read_depth_image(e.depth, {.metres_per_unit = e.depth_scale_mm * 1e-3});
    if (e.T_camera_world) f.T_world_camera = e.T_camera_world->inverse();
    f.objects = e.objects;
    return f;
  }

 private:
  struct Entry {
    std::string name;
    fs::path color, depth;
    core::PinholeCamera camera;
    double depth_scale_mm = 1.0;
    std::optional<core::Pose> T_camera_world;
    std::vector<GroundTruthObject> objects;
  };

  static core::Pose bop_pose(const nlohmann::json& r, const nlohmann::json& t, const fs::path& file) {
    const auto R = r.get<std::vector<double>>();
    const auto tr = t.get<std::vector<double>>();
    if (R.size() != 9 || tr.size() != 3) throw FileError(file.string(), "a pose needs 9 rotation and 3 translation values");
    Eigen::Matrix3d m;
    for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = R[k];  // row-major in BOP
    try {
      return core::make_pose(m, Eigen::Vector3d(tr[0], tr[1], tr[2]) * 1e-3);  // mm → m
    } catch (const std::invalid_argument&) {
      throw FileError(file.string(), "holds a rotation that is not a rotation matrix");
    }
  }

  std::vector<Entry> entries_;
};

// ---- wsm sim output: scene.json + view_XX/, or one view folder -----------------------------

class WsmSimReader final : public DatasetReader {
 public:
  WsmSimReader(fs::path folder, std::vector<fs::path> views, const DatasetParams& p)
      : DatasetReader(std::move(folder)), views_(std::move(views)), camera_(p.camera) {
    const fs::path scene = this->folder() / "scene.json";
    if (!fs::exists(scene)) return;  // a lone view folder: no object ground truth
    const nlohmann::json j = read_json(scene);
    try {
      for (const auto& o : j.at("objects")) {
        const auto& rows = o.at("T_world_object");
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r) for (int c = 0; c < 4; ++c) m(r, c) = rows.at(r).at(c).get<double>();
        objects_.push_back({o.at("id").get<int>(), o.value("model", std::string()),
                            core::make_pose(Eigen::Matrix3d(m.topLeftCorner<3, 3>()),
                                            Eigen::Vector3d(m.topRightCorner<3, 1>())),
                            o.value("target", false)});
      }
    } catch (const nlohmann::json::exception& e) {
      throw FileError(scene.string(), std::string("objects are malformed: ") + e.what());
    } catch (const std::invalid_argument&) {
      throw FileError(scene.string(), "an object pose is not a rigid transform");
    }
  }
  DatasetKind kind() const override { return DatasetKind::wsm_sim; }
  std::size_t size() const override { return views_.size(); }
  std::string frame_name(std::size_t i) const override { check_index(i, size()); return views_[i].filename().string(); }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    const fs::path& v = views_[i];
    Frame f;
    f.name = v.filename().string();
    f.color = read_image(fs::exists(v / "color.png") ? v / "color.png" : v / "left.png");
    if (fs::exists(v / "depth.png")) f.depth = read_depth_image(v / "depth.png", {.metres_per_unit = 0.001});
    if (fs::exists(v / "stereo.json")) read_stereo(v, f);
    f.camera = camera_ ? *camera_ : read_intrinsics(v / "intrinsics.json").camera;
    if (fs::exists(v / "pose.txt")) f.T_world_camera = parse_pose_matrix(read_file(v / "pose.txt", 1 << 16), (v / "pose.txt").string());
    for (const auto& o : objects_) {
      GroundTruthObject g = o;  // world pose → camera pose of this view
      if (f.T_world_camera) g.T_camera_object = f.T_world_camera->inverse() * o.T_camera_object;
      f.objects.push_back(g);
    }
    return f;
  }

 private:
  // A rectified stereo view: right.png, and the baseline from stereo.json (the left camera's
  // intrinsics are intrinsics.json's).
  static void read_stereo(const fs::path& v, Frame& f) {
    const fs::path calib = v / "stereo.json";
    const nlohmann::json j = read_json(calib);
    double b = 0;
    try {
      b = j.at("baseline_m").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw FileError(calib.string(), std::string("has no numeric baseline_m: ") + e.what());
    }
    if (!(std::isfinite(b) && b > 0)) {
      std::ostringstream msg;
      msg << "baseline_m=" << b << " must be finite and > 0";
      throw FileError(calib.string(), msg.str());
    }
    f.right = read_image(v / "right.png");
    if (f.right.width != f.color.width || f.right.height != f.color.height || f.right.channels != f.color.channels) {
      throw FileError((v / "right.png").string(), "differs in size or channels from the left image");
    }
    f.baseline_m = b;
  }

  std::vector<fs::path> views_;
  std::optional<core::PinholeCamera> camera_;
  std::vector<GroundTruthObject> objects_;  // T_camera_object holds T_world_object here
};

// ---- PCD sequence ---------------------------------------------------------------------------

class PcdSequenceReader final : public DatasetReader {
 public:
  PcdSequenceReader(fs::path folder, std::vector<fs::path> files, const DatasetParams& p)
      : DatasetReader(std::move(folder)), files_(std::move(files)), camera_(p.camera) {}
  DatasetKind kind() const override { return DatasetKind::pcd_sequence; }
  std::size_t size() const override { return files_.size(); }
  std::string frame_name(std::size_t i) const override { check_index(i, size()); return files_[i].stem().string(); }
  Frame read(std::size_t i) const override {
    check_index(i, size());
    Frame f;
    f.name = files_[i].stem().string();
    f.cloud = read_pcd(files_[i]);
    fs::path xml = files_[i];
    xml.replace_extension(".xml");
    if (camera_) {
      f.camera = camera_;
    } else if (fs::exists(xml)) {
      f.camera = read_intrinsics(xml, {static_cast<int>(f.cloud.width), static_cast<int>(f.cloud.height)}).camera;
    }
    return f;
  }

 private:
  std::vector<fs::path> files_;
  std::optional<core::PinholeCamera> camera_;
};

}  // namespace

std::unique_ptr<DatasetReader> open_dataset(const fs::path& folder, const DatasetParams& params) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw FileError(folder.string(), "is not a folder");
  if (fs::exists(folder / "scene_camera.json") && fs::is_directory(folder / "rgb")) {
    return std::make_unique<BopSceneReader>(folder, params);
  }
  if (fs::exists(folder / "intrinsics.json") && (fs::exists(folder / "color.png") || fs::exists(folder / "left.png"))) {
    return std::make_unique<WsmSimReader>(folder, std::vector<fs::path>{folder}, params);
  }
  if (fs::exists(folder / "scene.json")) {
    std::vector<fs::path> views;
    std::error_code dir_ec;
    for (const auto& e : fs::directory_iterator(folder, dir_ec)) {
      if (e.is_directory() && e.path().filename().string().rfind("view_", 0) == 0) views.push_back(e.path());
    }
    std::sort(views.begin(), views.end());
    if (!views.empty()) return std::make_unique<WsmSimReader>(folder, std::move(views), params);
  }
  if (fs::exists(folder / "depth.txt") && fs::exists(folder / "rgb.txt")) {
    return std::make_unique<TumSequenceReader>(folder, params);
  }
  std::vector<std::string> seven, tum;
  std::vector<fs::path> pcds;
  for (const auto& f : list_files(folder)) {
    const std::string name = f.filename().string();
    if (name.rfind("frame-", 0) == 0 && ends_with(name, ".depth.png")) {
      seven.push_back(name.substr(0, name.size() - std::string_view(".depth.png").size()));
    } else if (ends_with(name, "_depth.png")) {
      const std::string stem = name.substr(0, name.size() - std::string_view("_depth.png").size());
      if (fs::exists(folder / (stem + ".png"))) tum.push_back(stem);
    } else if (f.extension() == ".pcd") {
      pcds.push_back(f);
    }
  }
  if (!seven.empty()) return std::make_unique<SevenScenesReader>(folder, std::move(seven), params);
  if (!tum.empty()) return std::make_unique<TumPairsReader>(folder, std::move(tum), params);
  if (!pcds.empty()) return std::make_unique<PcdSequenceReader>(folder, std::move(pcds), params);
  throw FileError(folder.string(),
                  "is not a known dataset layout (7-Scenes frame-*.depth.png, TUM rgb.txt + depth.txt, "
                  "TUM N.png + N_depth.png, "
                  "a BOP scene with scene_camera.json and rgb/, or a folder of .pcd files)");
}

std::vector<BopModelInfo> read_bop_models_info(const fs::path& path) {
  const nlohmann::json j = read_json(path);
  std::vector<BopModelInfo> out;
  try {
    for (const auto& [key, v] : j.items()) {
      std::uint64_t id = 0;
      if (!parse_uint(key, id)) throw FileError(path.string(), "object key '" + key + "' is not a number");
      BopModelInfo m;
      m.object_id = static_cast<int>(id);
      m.diameter_m = v.at("diameter").get<double>() * 1e-3;
      m.min_m = Eigen::Vector3d(v.at("min_x").get<double>(), v.at("min_y").get<double>(), v.at("min_z").get<double>()) * 1e-3;
      m.size_m = Eigen::Vector3d(v.at("size_x").get<double>(), v.at("size_y").get<double>(), v.at("size_z").get<double>()) * 1e-3;
      out.push_back(m);
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path.string(), std::string("is malformed: ") + e.what());
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.object_id < b.object_id; });
  return out;
}

}  // namespace wsm::io
