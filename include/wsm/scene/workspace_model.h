// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The workspace model (the three principles of seeds 000/001): bounded planes, known objects
// replaced by their solid models, and the unknown obstacles in an octree, plus the target's
// locality sphere. What the accessibility analysis and the planner read.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"
#include "wsm/grasp/primitives.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"
#include "wsm/recognize/object_database.h"

namespace wsm::scene {

/// Where an element of the model comes from and how sure wsm is of it — beyond the seeds and
/// the peers, which keep neither. Views are indices into WorkspaceModel::views.
struct Provenance {
  /// "recognized" (matched in the views), "measured" (planes and obstacles from the views),
  /// "ground_truth" (a simulator's scene), "file" (read from a model that did not say).
  std::string source = "file";
  int first_view = -1;      ///< first view that saw it; -1 when not from views
  int last_view = -1;       ///< latest view that saw it
  int views = 0;            ///< views that saw it
  /// In [0, 1]. Objects: from the verified matches and the fit residual (see
  /// scene::object_confidence); planes: from their inliers and views; 1 for ground truth.
  double confidence = 1;
  int matches = 0;          ///< objects: verified feature matches over all views
  double rmse_m = 0;        ///< objects: the best detection's ICP residual (an unknown cluster:
                            ///< its bounding volume's fit residual); planes: RMS distance
  std::size_t points = 0;   ///< unknown clusters: the measured points (voxels) they were made of
};

/// One view of the model: its pose in the model's world and how it got it.
struct ModelView {
  std::string name;
  core::Pose T_world_camera = core::Pose::Identity();
  bool registered = true;
  std::string status = "ok";  ///< the registration's status
  std::size_t inliers = 0;
  double rmse_m = 0;
};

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
  /// Planned grasps in the object frame, best first (a database entry's, or generated on the
  /// fly from `volume` for an unknown cluster); empty: the accessibility analysis samples grasps
  /// along the accessible directions itself (seed 000 §4).
  std::vector<recognize::Grasp> grasps;
  /// For an unknown object measured as a cluster of points: the bounding volume it is modelled
  /// by (seed 002 §IV-B), in the object frame; `mesh` is then that volume's surface. Unset for
  /// objects with a solid model.
  std::optional<grasp::Primitive> volume;
  /// With `volume`: the same shape on the surface that was seen (grasp::ClusterVolume's
  /// surfaces), in the object frame. Grasps are planned on it: the volume holds every point, so
  /// the sensor's noise widens it by a few millimetres a side, enough to put a can out of the
  /// jaws' reach; the volume (and `mesh`) stays what the arm must not hit.
  std::optional<grasp::Primitive> surface;
  Provenance provenance{};
};

/// A plane of the model: its name ("table", "floor", "wall", "plane_3"), the plane (normal
/// pointing to the free side: up for a table, into the room for a wall) and, when known, its
/// bounds (core::PlaneBounds: hull in world coordinates).
struct ModelPlane {
  std::string name;
  core::Plane plane;
  Provenance provenance{};
};

struct WorkspaceModel {
  std::vector<ModelPlane> planes;
  std::vector<ModelObject> objects;
  std::optional<octree::Octree> obstacles;        ///< unknown obstacles (occupied / empty / unknown)
  std::optional<octree::LocalitySphere> locality; ///< the target's, when computed
  Provenance obstacles_provenance{};              ///< of the octree
  std::vector<ModelView> views;                   ///< the views it was built from, in order
  /// Index of the object whose id is `id`, or -1.
  [[nodiscard]] int find_object(int id) const {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].id == id) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace wsm::scene
