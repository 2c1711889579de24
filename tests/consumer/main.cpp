// SPDX-License-Identifier: BSD-3-Clause
// Links wsm::io, wsm::sensing (OpenCV's calib3d, privately) and wsm::recognize (features with
// OpenCV's SIFT, render, nanoflann, privately) from an installed tree: writes a cloud and reads
// it back, turns a disparity into depth, runs SIFT, fits a pose, builds an octree and runs ICP.
#include <cstdio>
#include <filesystem>

#include "wsm/features/keypoints.h"
#include "wsm/io/pcd.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octomap_file.h"
#include "wsm/core/pose_fit.h"
#include "wsm/registration/icp.h"
#include "wsm/sensing/stereo.h"

int main() {
  wsm::core::Cloud cloud = wsm::core::Cloud::unorganized(2);
  cloud.positions[1] = {1, 2, 3};
  const std::string bytes = wsm::io::encode_pcd(cloud);
  const wsm::core::Cloud back = wsm::io::parse_pcd(bytes, "consumer.pcd");
  // The matcher (OpenCV calib3d inside wsm_sensing) links and runs.
  const wsm::core::ImageU8 grey(32, 8, 1, 128);
  const wsm::core::ImageF32 disparity = wsm::sensing::compute_disparity(grey, grey, {.num_disparities = 16});
  const wsm::core::ImageF32 depth = wsm::sensing::disparity_to_depth(wsm::core::ImageF32(1, 1, 1, 10.0f), 500, 0.1);
  // SIFT (OpenCV features2d inside wsm_features) finds nothing in a flat image; Horn's pose of
  // three points onto themselves is the identity.
  const bool no_keypoints = wsm::features::detect_sift(wsm::core::ImageU8(64, 64, 1, 90)).empty();
  const std::vector<Eigen::Vector3d> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto pose = wsm::core::horn_pose(tri, tri);
  // An octree of one point (wsm_octree, io privately for its .bt writer).
  wsm::octree::OctreeBuilder builder({}, {Eigen::Vector3d(0, 0, 0.5), 0.3});
  wsm::octree::ObservedView view;
  view.camera = {100, 100, 15.5, 15.5, 32, 32};
  view.points = {Eigen::Vector3f(0.005f, 0.005f, 0.5f)};
  view.footprint_m = {0.005f};
  builder.add_view(view);
  const wsm::octree::Octree tree = builder.build();
  const bool octree_ok = tree.state_at({0.005, 0.005, 0.5}) == wsm::octree::CellState::occupied &&
                         !wsm::octree::to_octomap_bt(tree).empty();
  // ICP (wsm_registration, nanoflann privately) of a small grid onto itself: the identity.
  wsm::core::Cloud grid;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) grid.positions.emplace_back(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.02f * static_cast<float>((i * j) % 3));
  }
  grid.width = grid.positions.size();
  grid.height = 1;
  const wsm::registration::RegistrationResult icp =
      wsm::registration::icp(grid, grid, Eigen::Isometry3d::Identity(), {.method = wsm::registration::IcpMethod::point_to_point});
  const bool icp_ok = icp.inliers == grid.size() && icp.T_target_source.isApprox(Eigen::Isometry3d::Identity(), 1e-9);
  const bool ok = octree_ok && icp_ok && back.size() == 2 && back.positions[1] == cloud.positions[1] && disparity.width == 32 &&
                  depth.data[0] == 5.0f && no_keypoints && pose && pose->isApprox(Eigen::Isometry3d::Identity());
  std::printf("wsm consumer: %s\n", ok ? "ok" : "MISMATCH");
  return ok ? 0 : 1;
}
