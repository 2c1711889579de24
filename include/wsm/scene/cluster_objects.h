// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Unknown objects of the workspace model from the obstacle points: the clusters standing on the
// table, each modelled by an upright bounding volume (seed 002 §IV-B: the obstacle points are
// "approximated with bounding volumes (such as boxes, cylinders, etc.)"), so that they are
// solids next to the octree — collision objects for the planner and targets for grasps. The
// clusters are those of seed 003 §IV-A/B (the points above the bounded table, grouped by
// Euclidean distance), without the points the model already explains: other planes and the
// recognized objects.

#include <span>
#include <vector>

#include "wsm/core/plane.h"
#include "wsm/core/status.h"
#include "wsm/grasp/cluster_volume.h"
#include "wsm/scene/export.h"
#include "wsm/scene/voxel_points.h"
#include "wsm/scene/workspace_model.h"
#include "wsm/segment/euclidean_clusters.h"

namespace wsm::scene {

struct ClusterObjectParams {
  /// The points left on the table are merged per voxel of this size (VoxelPoints: the
  /// pipeline's already are, on the same grid, which leaves them as they are); 0 keeps them as
  /// given. Cluster sizes below count voxels, whatever the input's density.
  double voxel_m = 0.004;
  /// Points nearer the table than this are the table: its noise and the objects' feet (as
  /// segment::ObjectClusterParams, ≈ τ of seed 001).
  double min_height_m = 0.01;
  double max_height_m = 0.5;     ///< higher above the table: not an object standing on it
  double table_margin_m = 0.02;  ///< the table's hull grown by this (objects at its edge)
  /// Points within this of another plane, over its hull grown by plane_margin_m, are that plane
  /// (a wall, a shelf): the views masked only the planes each extracted itself.
  double plane_band_m = 0.01;
  double plane_margin_m = 0.02;
  /// Points in a recognized object's box (its mesh bounds, object frame) grown by this are that
  /// object's — what masking left at its silhouette, or all of it where its pose is a little off
  /// — and form no cluster: a recognized object is never modelled twice.
  double known_margin_m = 0.01;
  /// 1.5 cm: the sim places objects at least 1.5 cm apart (footprint circles; their surfaces
  /// are farther), which segment's 2.5 cm default would join; at 1 cm the measured surface of a
  /// far object, with the sensor's holes in it, falls apart (a blob 1.2 m away in two pieces,
  /// ClusterObjectsSim). min_points (voxels): 40 of 4 mm are 6 cm² seen, a small box's face;
  /// less is edge noise.
  segment::EuclideanClusterParams clustering{.tolerance_m = 0.015, .min_points = 40};
  /// Pieces (of volume.min_points or more) whose footprints on the table — convex hulls of
  /// their points projected on it — come within this are one object: the sensor's holes split
  /// an object's surface, but its pieces' footprints interleave, while distinct objects stand
  /// apart. 1 cm, below the sim's 1.5 cm between objects: it joined the two pieces of a blob
  /// seen once from 1.2 m in `wsm demo --seed 4` (4 volumes for 3 clutter objects at 0; 3 at
  /// 1 and 1.5 cm, and no two objects of the five test tables joined at either).
  double footprint_gap_m = 0.01;
  grasp::ClusterVolumeParams volume{};
  int mesh_segments = 32;  ///< of a cylinder's or sphere's surface (grasp::primitive_mesh)
};

/// What the clustering did, for the status line and the benchmarks.
struct ClusterObjectStats {
  std::size_t points = 0;         ///< finite points given
  std::size_t non_finite = 0;     ///< skipped
  std::size_t off_table = 0;      ///< below min_height, above max_height or beside the table
  std::size_t on_planes = 0;      ///< on another plane
  std::size_t on_known = 0;       ///< in a recognized object's box
  std::size_t clustered = 0;      ///< points (voxels) in the clusters kept
  std::size_t clusters = 0;       ///< clusters of at least clustering.min_points, one volume each
  double clustering_ms = 0;       ///< filters, voxel merge and Euclidean clustering
  std::vector<double> volume_ms;  ///< per cluster: its bounding volume and surface mesh
  double total_ms = 0;
  /// ok with at least one cluster; too_few_points when no point is left above the table;
  /// not_found when the points there form no cluster of min_points.
  core::Status status{core::StatusCode::not_found, ""};
};

struct ClusterObjects {
  /// One unknown object per cluster, largest first: known = false, name "cluster_<k>", id
  /// first_id + k, T_world_object the volume's pose (its centre; z along the table normal),
  /// `volume` the best of grasp::fit_cluster_volume in the object frame (identity pose), `mesh`
  /// its surface, `surface` its fitted surface (where grasps are planned), provenance "measured" with the views that saw its points, its point count and
  /// the volume's fit residual (rmse_m).
  std::vector<ModelObject> objects;
  ClusterObjectStats stats;
};

/// The unknown objects standing on `table` among `points` (world frame; `points.views` gives
/// their provenance). `table`'s normal must point up, to the objects (ModelPlane's convention);
/// with bounds (a hull of 3 or more vertices) only points over its hull grown by table_margin_m
/// count, without them every point above it. `planes` are the model's other planes; `known`
/// the objects already in the model (only those with a mesh are used). Non-finite points are
/// skipped and counted. Throws std::invalid_argument naming the value for a table normal that is
/// not finite and non-zero or a non-finite offset, `points.views` of another length than its
/// positions, and bad parameters. Deterministic; thread-safe (no shared state).
[[nodiscard]] WSM_SCENE_EXPORT ClusterObjects cluster_objects(
    const ViewPoints& points, const core::Plane& table, std::span<const core::Plane> planes,
    std::span<const ModelObject> known, int first_id, const ClusterObjectParams& params = {});

}  // namespace wsm::scene
