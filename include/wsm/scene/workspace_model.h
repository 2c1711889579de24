// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The workspace model (the three principles of seeds 000/001): bounded planes, known objects
// replaced by their solid models, and the unknown obstacles in an octree, plus the target's
// locality sphere. What the accessibility analysis and the planner read.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"
#include "wsm/recognize/object_database.h"

namespace wsm::scene {

/// One object of the model, as its solid model at its pose.
struct ModelObject {
  int id = 0;                ///< unique within the model (`wsm access --target ID`)
  std::string name;          ///< model name (database entry, sim model)
  core::Mesh mesh;           ///< object frame, metres
  core::Pose T_world_object = core::Pose::Identity();
  /// False for an obstacle given as a mesh that is not in the database (a sim scene's clutter,
  /// from its ground truth): an obstacle, never a target to recognize.
  bool known = true;
  bool target = false;       ///< the scene's target, when the source names one
  /// Accessible directions in the object frame (seed 000 Fig. 11); empty means "derive the
  /// defaults from the mesh bounds" (recognize::default_access_directions).
  std::vector<recognize::AccessDirection> access;
};

/// A plane of the model: its name ("table", "floor", "wall", "plane_3"), the plane (normal
/// pointing to the free side: up for a table, into the room for a wall) and, when known, its
/// bounds (core::PlaneBounds: hull in world coordinates).
struct ModelPlane {
  std::string name;
  core::Plane plane;
};

struct WorkspaceModel {
  std::vector<ModelPlane> planes;
  std::vector<ModelObject> objects;
  std::optional<octree::Octree> obstacles;        ///< unknown obstacles (occupied / empty / unknown)
  std::optional<octree::LocalitySphere> locality; ///< the target's, when computed
  /// Index of the object whose id is `id`, or -1.
  [[nodiscard]] int find_object(int id) const {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].id == id) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace wsm::scene
