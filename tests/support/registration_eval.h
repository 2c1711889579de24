// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// View registration on real data and bad inputs, shared by the registration tests and the
// evaluation programs (benchmarks/registration):
// - 7-Scenes frames made into registration views (RGB-D SIFT keypoints, then prepare_view), the
//   ground-truth relative pose of two frames;
// - the Stanford bunny's ground truth (bun.conf);
// - synthetic views (three orthogonal faces and a sphere, keypoints on them with random
//   SIFT-like descriptors) and the bad-input cases built from them, with the status each must
//   give.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/pose.h"
#include "wsm/core/split_mix.h"
#include "wsm/features/keypoints.h"
#include "wsm/io/dataset.h"
#include "wsm/registration/register_views.h"

namespace wsm::test {

inline double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

/// T_a_b from two ground-truth poses in a common world: maps b's coordinates into a's.
inline core::Pose relative_pose(const core::Pose& T_world_a, const core::Pose& T_world_b) {
  return T_world_a.inverse() * T_world_b;
}

// ---- 7-Scenes --------------------------------------------------------------------------------

/// One RGB-D frame as registration sees it.
struct FrameView {
  registration::PreparedView prepared;
  core::Pose T_world_camera = core::Pose::Identity();
  double keypoints_ms = 0;  ///< SIFT + lifting to 3D (the organized cloud is not counted)
  double prepare_ms = 0;    ///< prepare_view (plane extraction), wall time around the call
};

/// The frame's organized cloud, its RGB-D keypoints (metric scales from fx) and its planes.
/// Throws std::runtime_error when the frame has no depth, camera or ground-truth pose.
inline FrameView make_frame_view(const io::Frame& f) {
  if (f.depth.empty() || !f.camera || !f.T_world_camera) {
    throw std::runtime_error("frame " + f.name + " lacks depth, intrinsics or a ground-truth pose");
  }
  FrameView v;
  v.T_world_camera = *f.T_world_camera;
  core::Cloud cloud = core::cloud_from_depth(f.depth, *f.camera);
  features::DepthLiftParams lift;
  lift.focal_px = f.camera->fx;
  auto t0 = std::chrono::steady_clock::now();
  features::KeypointSet kp = features::rgbd_keypoints(f.color, cloud, {}, lift);
  v.keypoints_ms = elapsed_ms(t0);
  t0 = std::chrono::steady_clock::now();
  v.prepared = registration::prepare_view(std::move(kp), std::move(cloud));
  v.prepare_ms = elapsed_ms(t0);
  return v;
}

// ---- Stanford bunny --------------------------------------------------------------------------

/// bun.conf's scan poses, T_world_scan by file name ("bun045.ply"). Its lines are
/// `bmesh <file> tx ty tz qx qy qz qw` with p_world = R(q)ᵀ·p + t: the quaternion is conjugated
/// (../shared/data/README.md, stanford_bunny). Throws std::runtime_error when unreadable.
inline std::map<std::string, core::Pose> read_bunny_conf(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::map<std::string, core::Pose> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string kind, file;
    double tx = 0, ty = 0, tz = 0, qx = 0, qy = 0, qz = 0, qw = 0;
    if (!(s >> kind) || kind != "bmesh") continue;
    if (!(s >> file >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) {
      throw std::runtime_error(path.string() + ": malformed line: " + line);
    }
    poses[file] = core::make_pose(Eigen::Vector3d(tx, ty, tz),
                                  Eigen::Quaterniond(qw, qx, qy, qz).conjugate());
  }
  return poses;
}

/// A small rigid motion: `deg` degrees about `axis` and `mm` millimetres along `dir`.
inline core::Pose perturbation(const Eigen::Vector3d& axis, double deg, const Eigen::Vector3d& dir,
                               double mm) {
  core::Pose d = core::Pose::Identity();
  d.rotate(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
  d.pretranslate(1e-3 * mm * dir.normalized());
  return d;
}

// ---- synthetic views and bad inputs ----------------------------------------------------------

/// A view that owns its data: keypoints and cloud in the camera frame, no planes.
struct SyntheticView {
  features::KeypointSet keypoints;
  core::Cloud cloud;
  [[nodiscard]] registration::RegistrationView view() const {
    return {.keypoints = &keypoints, .cloud = &cloud};
  }
};

/// Three orthogonal 0.3 m faces meeting at a corner and a sphere of 5 cm radius, about 1 m in
/// front of the camera and shifted by `offset`: constrained in all six degrees of freedom.
/// Keypoints on every 40th point, descriptors random bytes 0…80 (norm ≈ 520 like SIFT's, two
/// independent ones ≈ 370 apart, beyond the matcher's 300), from `descriptor_seed`; `keypoints`
/// caps their number (0 = all).
inline SyntheticView synthetic_view(const Eigen::Vector3f& offset, std::uint64_t descriptor_seed,
                                    std::size_t keypoints = 0) {
  SyntheticView v;
  const Eigen::Vector3f corner = Eigen::Vector3f(-0.15f, -0.15f, 1.0f) + offset;
  std::vector<Eigen::Vector3f> normals;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const float a = 0.005f * static_cast<float>(i), b = 0.005f * static_cast<float>(j);
      v.cloud.positions.push_back(corner + Eigen::Vector3f(a, b, 0.3f));  // back wall, facing −z
      normals.emplace_back(0.0f, 0.0f, -1.0f);
      v.cloud.positions.push_back(corner +
                                  Eigen::Vector3f(a, 0.3f, b));  // floor (y down), facing −y
      normals.emplace_back(0.0f, -1.0f, 0.0f);
      v.cloud.positions.push_back(corner + Eigen::Vector3f(0.0f, a, b));  // left wall, facing +x
      normals.emplace_back(1.0f, 0.0f, 0.0f);
    }
  }
  const Eigen::Vector3f centre = corner + Eigen::Vector3f(0.15f, 0.2f, 0.15f);
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 80; ++j) {
      const double th = M_PI * (i + 0.5) / 40, ph = 2 * M_PI * j / 80;
      const Eigen::Vector3f n =
          Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))
              .cast<float>();
      v.cloud.positions.push_back(centre + 0.05f * n);
      normals.push_back(n);
    }
  }
  v.cloud.width = v.cloud.positions.size();
  v.cloud.height = 1;
  core::SplitMix rng{descriptor_seed};
  constexpr double kFx = 585;
  for (std::size_t i = 0; i < v.cloud.size(); i += 40) {
    if (keypoints > 0 && v.keypoints.size() >= keypoints) break;
    features::Keypoint3D k;
    const Eigen::Vector3f& p = v.cloud.positions[i];
    k.position = p;
    k.normal =
        normals[i].dot(p) < 0 ? normals[i] : Eigen::Vector3f(-normals[i]);  // facing the camera
    k.pixel = Eigen::Vector2f(static_cast<float>(kFx * p.x() / p.z() + 320),
                              static_cast<float>(kFx * p.y() / p.z() + 240));
    k.metric_scale = 0.01f;
    k.scale = static_cast<float>(0.01 * kFx / p.z());
    k.response = 0.05f;
    v.keypoints.keypoints.push_back(k);
    for (int d = 0; d < features::kDescriptorSize; ++d) {
      v.keypoints.descriptors.push_back(static_cast<std::uint8_t>(rng.next() % 81));
    }
  }
  return v;
}

/// One bad input, through register_views, and the status it must give.
struct BadInputCase {
  std::string name;
  registration::Method method = registration::Method::features;
  core::StatusCode expected = core::StatusCode::not_found;
  bool expect_identity = false;  ///< the pose must be the identity (within 1e-4 m and rad)
  std::shared_ptr<const SyntheticView> target, source;
};

/// The cases: disjoint views (no overlap: 1 m apart, independent descriptors), views of 2
/// keypoints (no rigid transform) and of 5 (fewer than min_inliers = 8), identical views
/// (identity), an empty target or source (no keypoint, no point).
inline std::vector<BadInputCase> bad_input_cases() {
  using core::StatusCode;
  using registration::Method;
  const auto scene =
      std::make_shared<const SyntheticView>(synthetic_view(Eigen::Vector3f::Zero(), 1));
  const auto away =
      std::make_shared<const SyntheticView>(synthetic_view(Eigen::Vector3f(1.0f, 0, 0), 2));
  const auto two =
      std::make_shared<const SyntheticView>(synthetic_view(Eigen::Vector3f::Zero(), 3, 2));
  const auto five =
      std::make_shared<const SyntheticView>(synthetic_view(Eigen::Vector3f::Zero(), 3, 5));
  const auto empty = std::make_shared<const SyntheticView>();
  std::vector<BadInputCase> c;
  c.push_back({"no overlap", Method::features, StatusCode::not_found, false, scene, away});
  c.push_back({"no overlap", Method::icp, StatusCode::too_few_points, false, scene, away});
  c.push_back(
      {"2 keypoints each", Method::features, StatusCode::too_few_points, false, two, two});
  c.push_back(
      {"5 keypoints each", Method::features, StatusCode::too_few_points, false, five, five});
  c.push_back({"identical views", Method::features, StatusCode::ok, true, scene, scene});
  c.push_back({"identical views", Method::features_icp, StatusCode::ok, true, scene, scene});
  c.push_back({"identical views", Method::icp, StatusCode::ok, true, scene, scene});
  c.push_back(
      {"empty target", Method::features, StatusCode::too_few_points, false, empty, scene});
  c.push_back(
      {"empty source", Method::features, StatusCode::too_few_points, false, scene, empty});
  c.push_back(
      {"empty target", Method::icp, StatusCode::too_few_points, false, empty, scene});
  c.push_back(
      {"empty source", Method::icp, StatusCode::too_few_points, false, scene, empty});
  c.push_back({"empty source", Method::features_icp, StatusCode::too_few_points, false, scene, empty});
  return c;
}

}  // namespace wsm::test
