// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"
#include "wsm/sim/export.h"
#include "wsm/sim/objects.h"

namespace wsm::sim {

/// Label values of the static parts in label images; objects have labels 100, 101, ...
inline constexpr std::uint32_t kFloorLabel = 1, kWallLabel = 2, kTableLabel = 3, kFirstObjectLabel = 100;

/// A model file to place in the scene besides the procedural objects (YCB OBJ, LM-O PLY, ...).
struct ModelFile {
  std::filesystem::path path;
  double scale = 1.0;  ///< 0.001 for models in millimetres
  bool known = true;
};

struct SceneParams {
  std::uint64_t seed = 1;
  int known_objects = 3;   ///< M: objects from known_catalog() (repeats beyond its size)
  int clutter_objects = 3; ///< C: unknown obstacles
  Eigen::Vector2d table_size_m{1.2, 0.8};
  double table_height_m = 0.74;
  double gap_m = 0.015;    ///< least free space between two objects' footprints
  std::vector<ModelFile> model_files{};  ///< placed first (so a known file model is the target)
  /// The known catalog objects are placed without their print: one plain matte colour each, as
  /// household objects without texture; for CAD matching. They come from textureless_catalog()
  /// instead of known_catalog(): the same names, shapes and placement as the textured scene of
  /// the same seed. Model files and clutter are unchanged.
  bool textureless = false;
};

/// One placed object.
struct SceneObject {
  int id = 0;              ///< index into Scene::objects; label = kFirstObjectLabel + id
  std::string model;       ///< ObjectModel::name
  bool known = true;
  bool target = false;
  core::Pose T_world_object = core::Pose::Identity();
  [[nodiscard]] std::uint32_t label() const { return kFirstObjectLabel + static_cast<std::uint32_t>(id); }
};

/// A room (floor z = 0, back wall), a table, and objects standing on it. World: +z up, metres.
struct Scene {
  std::vector<ObjectModel> models;  ///< models[i] belongs to objects[i]
  std::vector<SceneObject> objects;
  core::Mesh floor, wall, table;    ///< static meshes, in world coordinates
  core::Plane floor_plane, wall_plane, table_plane;  ///< normals point into the room / up
  Eigen::Vector2d table_size_m = Eigen::Vector2d::Zero();
  double table_height_m = 0;
  std::uint64_t seed = 0;
  bool textureless = false;  ///< the known catalog objects are textureless_catalog()'s
  [[nodiscard]] const SceneObject& target() const;
};

/// Generates a scene from `params.seed`: the model files first, then a 6 × 6 m floor, a back wall at y = 1.5 m, a table
/// centred at the origin, M known (from known_catalog(), or textureless_catalog() with
/// `params.textureless`) and C clutter objects placed upright with random yaw on the
/// table top without interpenetration (footprint circles at least gap_m apart, rejection
/// sampling), the first known object (or the first object) the target. Throws
/// std::invalid_argument for negative counts or sizes, and std::runtime_error when the objects
/// do not fit on the table.
[[nodiscard]] WSM_SIM_EXPORT Scene generate_scene(const SceneParams& params = {});

}  // namespace wsm::sim
