// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/plane.h"
#include "wsm/core/status.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/euclidean_clusters.h"
#include "wsm/segment/export.h"

namespace wsm::segment {

struct TableParams {
  /// The up direction in the cloud's frame (e.g. world +z for a cloud in the robot's frame).
  /// Unset: the cloud is taken to be in an upright camera's optical frame (x right, y down,
  /// z forward), so up is −y, and the tilt tolerance is the wider one below.
  std::optional<Eigen::Vector3d> up;
  double max_tilt_deg = 15;             ///< a table's normal is within this of a given up vector
  /// ... of the camera's −y, when up is not given: a camera pitched down by θ sees horizontal
  /// planes at θ from its −y and walls at 90° or more, so 75° admits cameras looking down
  /// steeply and still rejects walls.
  double max_tilt_deg_assumed_up = 75;
  std::size_t min_inliers = 1000;
  double min_area_m2 = 0.1;       ///< a support for objects, not a box's top
  double score_fraction = 0.05;   ///< of the best score, for the nearest candidate to win
};

/// The support plane chosen among extracted planes (seed 003 §IV-A).
struct TableChoice {
  int index = -1;  ///< into the planes given; -1 when none qualifies
  double score = 0;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();  ///< the up vector used
  core::StatusCode status = core::StatusCode::not_found;
};

/// Selects the table among `planes` (seed 003 §IV-A). Candidates are horizontal planes — normal
/// (which faces the sensor) within the tilt tolerance of up, so the sensor looks down on them —
/// with at least min_inliers points and min_area_m2 of hull. Each is weighed as the seed does,
/// by inlier count and covered area (score = inliers × area). Among the candidates whose score
/// is at least score_fraction of the best, the one nearest the sensor (`viewpoint`, in the
/// planes' frame) wins: the table the objects stand on, not the floor around it, even when the
/// floor fills more of the view (a floor alone, as in the PCL milk scene, is chosen). Planes
/// without bounds count with area 1.
[[nodiscard]] WSM_SEGMENT_EXPORT TableChoice select_table(std::span<const planes::ExtractedPlane> planes,
                                                          const Eigen::Vector3d& viewpoint,
                                                          const TableParams& params = {});

struct ObjectClusterParams {
  double min_height_m = 0.01;   ///< points nearer the table than this are the table (≈ τ)
  double max_height_m = 0.5;    ///< the height limit of objects on the table
  double margin_m = 0.0;        ///< the table polygon grown by this
  EuclideanClusterParams clustering{};
};

/// A box with its own frame: centre at T_cloud_box's origin, half extents along its axes.
struct OrientedBox {
  Eigen::Isometry3d T_cloud_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
};

/// A rectangle of pixels: columns [x, x + width), rows [y, y + height).
struct Roi {
  int x = 0, y = 0, width = 0, height = 0;
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
};

/// A cluster of points on the table: a candidate object (seed 003 §IV-B: centre and extents).
struct ObjectCluster {
  std::vector<std::uint32_t> indices;  ///< ascending
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero(), aabb_max = Eigen::Vector3d::Zero();  ///< cloud frame
  /// Upright box: z along the table normal from the table up to the cluster's top, x and y the
  /// 2D oriented box of the points' footprint on the table.
  OrientedBox obb{};
  double height_m = 0;  ///< the cluster's top above the table
  /// Where the cluster is in the sensor's image: from the pixel grid of an organized cloud, else
  /// by projecting with the camera given; empty when neither is available.
  Roi roi{};
};

struct TableSceneParams {
  TableParams table{};
  ObjectClusterParams objects{};
  int threads = 0;  ///< 0: one per hardware thread; the same result at any count
};

struct TableScene {
  TableChoice table{};
  std::vector<ObjectCluster> clusters;  ///< largest first
  std::size_t candidate_points = 0;     ///< points in the table's region, before clustering
  core::StatusCode status = core::StatusCode::not_found;  ///< ok once a table is found
};

/// Table and the object clusters on it (seed 003 §IV-A, Algorithm 1): selects the table among
/// `planes` (extracted from `cloud` with bounds), keeps the points in its TableRegion, and
/// groups them by Euclidean distance; each cluster is described by its centroid, boxes and image
/// region. `camera` (optional) gives the ROI of unorganized clouds: points are projected from
/// the cloud's frame through T_cloud_sensor.
[[nodiscard]] WSM_SEGMENT_EXPORT TableScene segment_table_scene(const core::Cloud& cloud,
                                                                std::span<const planes::ExtractedPlane> planes,
                                                                const TableSceneParams& params = {},
                                                                const core::PinholeCamera* camera = nullptr);

/// The description of one cluster of `cloud` standing on `table` (used by segment_table_scene).
[[nodiscard]] WSM_SEGMENT_EXPORT ObjectCluster describe_cluster(const core::Cloud& cloud,
                                                                std::vector<std::uint32_t> indices,
                                                                const core::Plane& table,
                                                                const core::PinholeCamera* camera = nullptr);

}  // namespace wsm::segment
