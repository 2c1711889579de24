// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/calibration_dataset.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "sim/calibration_detail.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"

namespace fs = std::filesystem;

namespace wsm::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr core::Rgb8 kBackground{110, 110, 110};  // as render_board_view's
constexpr core::Rgb8 kWall{120, 120, 120};

core::Pose pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  core::Pose T = core::Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Matrix3d rot(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

nlohmann::ordered_json camera_json(const DistortedCamera& c) {
  const LensDistortion& d = c.distortion;
  return {{"fx", c.camera.fx},
          {"fy", c.camera.fy},
          {"cx", c.camera.cx},
          {"cy", c.camera.cy},
          {"width", c.camera.width},
          {"height", c.camera.height},
          {"distortion_model", "plumb_bob"},
          {"distortion", {d.k1, d.k2, d.p1, d.p2, d.k3}}};
}

nlohmann::ordered_json pose_json(const core::Pose& T) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(T(r, c));
  }
  return a;
}

std::string view_name(const char* prefix, std::size_t k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%03zu.png", prefix, k);
  return buf;
}

core::ImageU8 first_channel(const core::ImageU8& img) {
  core::ImageU8 out(img.width, img.height, 1);
  for (std::size_t i = 0; i < out.data.size(); ++i)
    out.data[i] = img.data[i * static_cast<std::size_t>(img.channels)];
  return out;
}

// A mesh uploaded for the data set's lifetime.
struct Upload {
  render::Renderer& r;
  render::MeshId id;
  Upload(render::Renderer& renderer, const core::Mesh& mesh)
      : r(renderer), id(renderer.add_mesh(mesh)) {}
  Upload(const Upload&) = delete;
  Upload& operator=(const Upload&) = delete;
  ~Upload() {
    try {
      r.remove_mesh(id);
    } catch (...) {  // cannot fail for an id add_mesh returned; never throw from a destructor
    }
  }
};

class Writer {
 public:
  Writer(const fs::path& dir, CalibrationDatasetInfo& info) : dir_(dir), info_(info) {}
  void image(const std::string& name, const core::ImageU8& img) {
    io::write_image(dir_ / name, img);
    info_.files.push_back(name);
  }
  void depth(const std::string& name, const core::ImageF32& d) {
    io::write_depth_png(dir_ / name, d, 0.001);
    info_.files.push_back(name);
  }
  void text(const std::string& name, const std::string& content) {
    io::write_file_atomic(dir_ / name, content);
    info_.files.push_back(name);
  }

 private:
  fs::path dir_;
  CalibrationDatasetInfo& info_;
};

CalibrationViewParams default_placement(const CalibrationDatasetParams& p) {
  CalibrationViewParams v;
  if (p.kind == CalibrationKind::hand_eye) {
    v.min_distance_m = 0.35;
    v.max_distance_m = 0.7;
  } else if (p.kind == CalibrationKind::depth_color) {
    v.max_distance_m = 0.8;
  }
  if (p.pattern == CalibrationPattern::charuco) v.max_distance_m = std::min(v.max_distance_m, 0.75);
  return v;
}

void validate(const CalibrationDatasetParams& p, const char* where) {
  if (p.views < 0 || p.views > 1000) {
    throw std::invalid_argument(
        core::format_message(where, "views=", p.views, " must be 1 ... 1000 (0: the default)"));
  }
  core::require_finite_nonnegative(where, "pose_noise_m", p.pose_noise_m);
  core::require_finite_nonnegative(where, "pose_noise_rad", p.pose_noise_rad);
  core::require_finite_nonnegative(where, "ir_sigma_grey", p.ir_sigma_grey);
  core::require_finite_positive(where, "wall_distance_m", p.wall_distance_m);
  for (const core::Pose* T :
       {&p.T_left_right, &p.T_gripper_camera, &p.T_base_board, &p.T_color_depth}) {
    if (!core::is_rigid(*T, 1e-6)) {
      throw std::invalid_argument(
          core::format_message(where, "a rig or board pose is not a finite rigid motion"));
    }
  }
  const double max_distance_m = p.placement.value_or(default_placement(p)).max_distance_m;
  if (p.kind == CalibrationKind::depth_color && !(p.wall_distance_m > max_distance_m + 0.1)) {
    throw std::invalid_argument(core::format_message(
        where, "wall_distance_m=", p.wall_distance_m,
        " must lie beyond the board's max_distance_m=", max_distance_m, " (by > 0.1 m)"));
  }
}

nlohmann::ordered_json pattern_json(const CalibrationDatasetParams& p) {
  if (p.pattern == CalibrationPattern::charuco) {
    const CharucoSpec& c = p.charuco;
    return {{"type", "charuco"},
            {"inner_cols", c.inner_cols},
            {"inner_rows", c.inner_rows},
            {"square_m", c.square_m},
            {"marker_m", c.marker_m},
            {"dictionary", c.dictionary},
            {"margin_squares", c.margin_squares},
            {"thickness_m", c.thickness_m},
            {"frame",
             "OpenCV's CharucoBoard: origin at the squares' top-left outer corner, inner corner "
             "(i, j) at "
             "((i+1)*square_m, (j+1)*square_m, 0) with id j*inner_cols + i, z into the board"}};
  }
  const ChessboardSpec& b = p.board;
  return {{"type", "chessboard"},
          {"inner_cols", b.inner_cols},
          {"inner_rows", b.inner_rows},
          {"square_m", b.square_m},
          {"margin_squares", b.margin_squares},
          {"thickness_m", b.thickness_m},
          {"frame",
           "origin at the first inner corner, x along inner_cols, y along rows, z into the board"}};
}

nlohmann::ordered_json common_json(const CalibrationDatasetParams& p, int views) {
  return {
      {"kind", to_string(p.kind)},
      {"seed", p.seed},
      {"view_count", views},
      {"pattern", pattern_json(p)},
      {"image_noise", {{"supersample", p.noise.supersample}, {"sigma_grey", p.noise.sigma_grey}}}};
}

// "x y z qx qy qz qw" of a pose: metres, unit quaternion with qw >= 0.
std::string pose_line(const core::Pose& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.12f %.12f %.12f %.12f", T.translation().x(),
                T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

}  // namespace

const char* to_string(CalibrationKind kind) {
  switch (kind) {
    case CalibrationKind::camera:
      return "camera";
    case CalibrationKind::stereo:
      return "stereo";
    case CalibrationKind::hand_eye:
      return "hand-eye";
    case CalibrationKind::depth_color:
      return "depth-color";
  }
  return "unknown";
}

std::optional<CalibrationKind> parse_calibration_kind(std::string_view name) {
  for (const CalibrationKind k : {CalibrationKind::camera, CalibrationKind::stereo,
                                  CalibrationKind::hand_eye, CalibrationKind::depth_color}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

DistortedCamera webcam_camera() {
  return {{525 * 1.02, 525, 322.3, 237.9, 640, 480, 0.05, 20.0}, {-0.12, 0.08, 0.0008, -0.0005, 0}};
}

DistortedCamera stereo_right_camera() {
  return {{531.2, 521.4, 318.6, 241.1, 640, 480, 0.05, 20.0}, {-0.105, 0.065, -0.0006, 0.0009, 0}};
}

core::Pose stereo_T_left_right() {
  return pose(rot(0.5 * kDeg, Eigen::Vector3d::UnitY()) * rot(0.3 * kDeg, Eigen::Vector3d::UnitX()),
              Eigen::Vector3d(0.12, 0.001, -0.002));
}

DistortedCamera tof_camera() {
  return {{261.3, 260.7, 161.2, 119.4, 320, 240, 0.05, 20.0}, {-0.04, 0.01, 0, 0, 0}};
}

core::Pose tof_T_color_depth() {
  return pose(rot(0.2 * kDeg, Eigen::Vector3d::UnitZ()) *
                  rot(-0.6 * kDeg, Eigen::Vector3d::UnitY()) *
                  rot(0.4 * kDeg, Eigen::Vector3d::UnitX()),
              Eigen::Vector3d(0.025, 0.0008, -0.0012));
}

core::Pose hand_eye_T_gripper_camera() {
  return pose(rot(32 * kDeg, Eigen::Vector3d(0.4, -0.3, 0.87)), Eigen::Vector3d(0.05, -0.03, 0.08));
}

core::Pose hand_eye_T_base_board() {
  // Face up: board x = base y, board y = base x, board z = base −z (a right-handed frame), then
  // turned 20° about the vertical.
  Eigen::Matrix3d face_up;
  face_up << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return pose(rot(20 * kDeg, Eigen::Vector3d::UnitZ()) * face_up,
              Eigen::Vector3d(0.40, -0.12, 0.005));
}

CalibrationDatasetInfo write_calibration_dataset(render::Renderer& renderer, const fs::path& dir,
                                                 const CalibrationDatasetParams& p) {
  constexpr const char* where = "wsm::sim::write_calibration_dataset";
  validate(p, where);
  CalibrationDatasetInfo info;
  info.kind = p.kind;
  const int count = p.views > 0 ? p.views : (p.kind == CalibrationKind::hand_eye ? 15 : 20);
  info.views = count;
  CalibrationViewParams placement = p.placement.value_or(default_placement(p));
  placement.count = count;
  placement.seed = p.seed;
  // Separate streams, so that e.g. the image noise does not change when the pose noise does.
  Random master(p.seed ^ 0x63616c6962ULL);
  Random image_rng = master.split(), pose_rng = master.split(), depth_rng = master.split();

  std::vector<RigCamera> rig{{p.camera, core::Pose::Identity()}};
  if (p.kind == CalibrationKind::stereo) rig.push_back({p.right_camera, p.T_left_right});
  if (p.kind == CalibrationKind::depth_color) rig.push_back({p.depth_camera, p.T_color_depth});
  const bool charuco = p.pattern == CalibrationPattern::charuco;
  // These validate the board and the cameras.
  const std::vector<core::Pose> views = charuco ? calibration_views(p.charuco, rig, placement)
                                                : calibration_views(p.board, rig, placement);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::FileError(dir.string(), "cannot create the output folder: " + ec.message());
  Writer out(dir, info);
  const core::Mesh plate = charuco ? make_charuco_plate(p.charuco) : make_chessboard_plate(p.board);
  nlohmann::ordered_json truth = common_json(p, count);
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  nlohmann::ordered_json poses = nlohmann::ordered_json::array();
  auto board_image = [&](const DistortedCamera& cam, const core::Pose& T) {
    return first_channel(
        render_board_view(renderer, plate, cam.camera, cam.distortion, T, p.noise, image_rng));
  };

  switch (p.kind) {
    case CalibrationKind::camera: {
      for (std::size_t k = 0; k < views.size(); ++k) {
        const std::string name = view_name("view", k);
        out.image(name, board_image(p.camera, views[k]));
        names.push_back(name);
        poses.push_back(pose_json(views[k]));
      }
      truth["camera"] = camera_json(p.camera);
      truth["views"] = names;
      truth["T_board_camera"] = poses;
      break;
    }
    case CalibrationKind::stereo: {
      for (std::size_t k = 0; k < views.size(); ++k) {
        const std::string left = view_name("left", k), right = view_name("right", k);
        out.image(left, board_image(p.camera, views[k]));
        out.image(right, board_image(p.right_camera, views[k] * p.T_left_right));
        names.push_back({left, right});
        poses.push_back(pose_json(views[k]));
      }
      truth["left_camera"] = camera_json(p.camera);
      truth["right_camera"] = camera_json(p.right_camera);
      truth["T_left_right"] = pose_json(p.T_left_right);
      truth["baseline_m"] = p.T_left_right.translation().norm();
      truth["views"] = names;
      truth["T_board_left"] = poses;
      break;
    }
    case CalibrationKind::hand_eye: {
      std::string lines;
      nlohmann::ordered_json gripper = nlohmann::ordered_json::array();
      const core::Pose T_camera_gripper = p.T_gripper_camera.inverse();
      for (std::size_t k = 0; k < views.size(); ++k) {
        const std::string name = view_name("view", k);
        out.image(name, board_image(p.camera, views[k]));
        const core::Pose T_base_gripper = p.T_base_board * views[k] * T_camera_gripper;
        // The arm's report: the true pose perturbed per axis (translation in the base frame,
        // rotation about the gripper's own axes), as joint encoder and model errors give it.
        Eigen::Vector3d w(pose_rng.normal(0, p.pose_noise_rad),
                          pose_rng.normal(0, p.pose_noise_rad),
                          pose_rng.normal(0, p.pose_noise_rad));
        const Eigen::Vector3d dt(pose_rng.normal(0, p.pose_noise_m),
                                 pose_rng.normal(0, p.pose_noise_m),
                                 pose_rng.normal(0, p.pose_noise_m));
        core::Pose measured = T_base_gripper;
        if (w.norm() > 0) measured.linear() = T_base_gripper.linear() * rot(w.norm(), w);
        measured.translation() += dt;
        lines += name + " " + pose_line(measured) + "\n";
        names.push_back(name);
        poses.push_back(pose_json(views[k]));
        gripper.push_back(pose_json(T_base_gripper));
      }
      out.text("arm_poses.txt", lines);
      truth["camera"] = camera_json(p.camera);
      truth["T_gripper_camera"] = pose_json(p.T_gripper_camera);
      truth["T_base_board"] = pose_json(p.T_base_board);
      truth["arm_pose_noise"] = {
          {"translation_m_per_axis", p.pose_noise_m},
          {"rotation_rad_per_axis", p.pose_noise_rad},
          {"file", "arm_poses.txt: name x y z qx qy qz qw (T_base_gripper, measured)"}};
      truth["views"] = names;
      truth["T_base_gripper"] = gripper;
      truth["T_board_camera"] = poses;
      break;
    }
    case CalibrationKind::depth_color: {
      const Upload plate_mesh(renderer, plate);
      core::Mesh wall_mesh = core::make_rectangle(12, 12);
      wall_mesh.colors.assign(wall_mesh.vertices.size(), kWall);
      const Upload wall(renderer, wall_mesh);
      const core::Pose T_color_wall =
          pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, p.wall_distance_m));
      for (std::size_t k = 0; k < views.size(); ++k) {
        const core::Pose& T_board_color = views[k];
        const core::Pose T_board_depth = T_board_color * p.T_color_depth;
        const render::Instance scene[2] = {{plate_mesh.id, core::Pose::Identity(), 1},
                                           {wall.id, T_board_color * T_color_wall, 2}};
        const detail::DistortedRender color =
            detail::render_distorted(renderer, scene, p.camera, T_board_color, p.noise.supersample,
                                     kBackground, false, where);
        const detail::DistortedRender tof =
            detail::render_distorted(renderer, scene, p.depth_camera, T_board_depth,
                                     p.noise.supersample, kBackground, true, where);
        const std::string c = view_name("color", k), d = view_name("depth", k),
                          ir = view_name("ir", k);
        out.image(c, detail::to_u8(color.grey, p.noise.sigma_grey, 3, image_rng));
        out.depth(d, p.tof_noise ? apply_tof_noise(tof.depth, p.tof, depth_rng) : tof.depth);
        out.image(ir, detail::to_u8(tof.grey, p.ir_sigma_grey, 1, image_rng));
        names.push_back({{"color", c}, {"depth", d}, {"ir", ir}});
        poses.push_back(pose_json(T_board_color));
      }
      truth["color_camera"] = camera_json(p.camera);
      truth["depth_camera"] = camera_json(p.depth_camera);
      truth["depth_units_m"] = 0.001;
      truth["T_color_depth"] = pose_json(p.T_color_depth);
      truth["wall"] = {{"distance_m", p.wall_distance_m},
                       {"frame", "plane z = distance_m in the colour camera's frame"}};
      truth["tof_noise"] = {{"enabled", p.tof_noise},
                            {"sigma_m", p.tof.sigma_m},
                            {"sigma_per_m", p.tof.sigma_per_m},
                            {"edge_jump_m", p.tof.edge_jump_m},
                            {"ir_sigma_grey", p.ir_sigma_grey}};
      truth["views"] = names;
      truth["T_board_color"] = poses;
      break;
    }
  }
  out.text("truth.json", truth.dump(2) + "\n");
  return info;
}

}  // namespace wsm::sim
