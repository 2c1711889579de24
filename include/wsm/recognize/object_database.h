// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The object database: one entry per known object with its solid model, its 3D SIFT features
// in the object frame (seed 002 §IV-A: a 3D SIFT model from many views), its height (seed 000
// §3.2: search-space reduction), its accessible directions (seed 000 Fig. 11) and its grasps.
//
// On disk (format "wsm-object-database", version 1):
//   DIR/database.json          {"format", "version", "objects": [names]}
//   DIR/<name>/object.json     name, mesh, texture, height_m, radius_m, views, features
//                              {file, count}, accessible_directions [{direction, quality}],
//                              grasps [{T_object_gripper (16 numbers, row-major), width_m, quality,
//                              epsilon, volume, force_closure, preshape}] (the last four
//                              optional on reading)
//   DIR/<name>/mesh.ply        metres, object frame (with UVs when textured)
//   DIR/<name>/texture.png     when textured
//   DIR/<name>/features.bin    little-endian: "WSMF", u32 version 1, u32 count, u32 descriptor
//                              size 128; count × {f32 position[3], f32 normal[3], f32 scale (px),
//                              f32 orientation (rad), f32 metric scale (m), u32 views}; then
//                              count × 128 descriptor bytes.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/features/keypoints.h"
#include "wsm/recognize/export.h"

namespace wsm::recognize {

inline constexpr int kDatabaseVersion = 1;

/// A direction along which a gripper can reach the object and pull it out (object frame, unit,
/// pointing from the object toward the gripper), with a quality in [0, 1] (seed 000 §4.3's ad).
struct AccessDirection {
  Eigen::Vector3d direction{1, 0, 0};
  double quality = 1;
};

/// A parallel-jaw grasp: the gripper frame in the object frame (gripper +z is the approach,
/// pointing into the object; +y the closing axis), the jaw opening it needs and a quality.
///
/// Grasps planned by the grasp module (`wsm db build --plan-grasps`, seed 002 §IV-C) also carry
/// their wrench-space figures; the default mid-height grasps have force_closure false and
/// epsilon 0 (nothing was computed for them), and preshape "default".
struct Grasp {
  core::Pose T_object_gripper = core::Pose::Identity();
  double width_m = 0;
  double quality = 1;          ///< in [0, 1]: planned grasps, epsilon over the object's best
  double epsilon = 0;          ///< Ferrari-Canny epsilon (grasp::GraspQuality)
  double volume = 0;           ///< grasp-wrench-space volume
  bool force_closure = false;
  std::string preshape = "default";
};

struct ObjectEntry {
  std::string name;
  core::Mesh mesh;                 ///< object frame, metres; textured when the model is
  double height_m = 0;             ///< extent along the object's +z (it stands on z = 0)
  double radius_m = 0;             ///< bounding-sphere radius about the mesh's bounds centre
  int views = 0;                   ///< rendered views the features come from
  features::KeypointSet features;  ///< positions and normals in the object frame
  std::vector<std::uint32_t> feature_views;  ///< per feature: views it was seen in
  std::vector<AccessDirection> access;
  std::vector<Grasp> grasps;
};

struct ObjectDatabase {
  std::vector<ObjectEntry> objects;
  /// Index of the object called `name`, or -1.
  [[nodiscard]] int find(const std::string& name) const;
};

/// Writes the database to `dir` (created; each file written atomically). Throws io::FileError
/// when a file cannot be written and std::invalid_argument for an entry with an empty or
/// duplicate name, a name that is not a plain file name, or inconsistent features.
WSM_RECOGNIZE_EXPORT void save_database(const std::filesystem::path& dir, const ObjectDatabase& db);

/// Reads a database written by save_database. Throws io::FileError naming the file for a
/// missing or malformed file, another format or a newer version.
[[nodiscard]] WSM_RECOGNIZE_EXPORT ObjectDatabase load_database(const std::filesystem::path& dir);

/// How `build_object_entry` renders and detects.
struct BuildParams {
  /// Views per sphere around the object (a Fibonacci spiral: even coverage). 80 views put
  /// neighbouring views about 23° apart, within SIFT's tolerance to out-of-plane rotation
  /// (about 30°), at ~4 s per object here; seed 002 used 396 images.
  int views = 80;
  /// Camera distances of the view spheres (the scales SIFT features are learnt at).
  std::vector<double> distances_m{0.6};
  double min_elevation_rad = -0.35;///< lowest view (objects on tables are not seen from below)
  double focal_px = 525;           ///< the camera of the scenes to recognize in (VGA Kinect-like)
  features::SiftParams sift{};
  /// Features of several views merge when their 3D positions are within this and their
  /// descriptors within `merge_descriptor_distance` (so a database does not store one point
  /// 80 times, but keeps the appearances that differ).
  double merge_distance_m = 0.003;
  double merge_descriptor_distance = 120;
  double gripper_max_opening_m = 0.085;  ///< for the default accessible directions and grasps
  /// The grasps are planned on the mesh's shape primitives and scored by their wrench-space
  /// epsilon (recognize::plan_object_grasps with its defaults, the jaws opening to
  /// gripper_max_opening_m: seed 002 §IV-C's grasp database). False: one unscored grasp at
  /// mid-height per accessible direction (preshape "default").
  bool plan_grasps = true;
};

/// The default accessible directions of an object whose mesh has `bounds` (object frame,
/// standing on z = 0): ±x, ±y where the width across fits `gripper_max_opening_m`, and +z where
/// the narrower horizontal extent fits (seed 000 Fig. 11), quality 1 − width / opening (at least
/// 0.05). Throws std::invalid_argument for invalid or non-finite bounds or an opening ≤ 0.
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<AccessDirection> default_access_directions(
    const core::Bounds3& bounds, double gripper_max_opening_m);

/// Renders the textured `mesh` (object frame: standing on z = 0) from `params.views` views,
/// detects SIFT in each, back-projects each keypoint with the rendered depth into the object
/// frame (keypoints whose neighbourhood touches the silhouette are dropped: their descriptors
/// mix in the background) and merges features seen from several views. Accessible directions
/// default to ±x, ±y (and +z) of the object frame where the object's width across fits the
/// gripper (seed 000 Fig. 11); the grasps are planned (BuildParams::plan_grasps). Needs a working renderer
/// (headless EGL). Throws std::invalid_argument for an empty mesh or bad parameters.
[[nodiscard]] WSM_RECOGNIZE_EXPORT ObjectEntry build_object_entry(const std::string& name, const core::Mesh& mesh,
                                                                  const BuildParams& params = {});

}  // namespace wsm::recognize
