// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The workspace model as FCL collision geometry (issue 9; seed 000 §4.4): what the arm must
// not touch while the planner moves it and while the gripper runs its straight lines.
#include <fcl/fcl.h>

#include <memory>
#include <string>
#include <vector>

#include "wsm/octree/build.h"
#include "wsm/plan/export.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::plan {

/// The obstacle policy; the defaults are the accessibility analysis' (access::AccessParams), so
/// the straight lines it guarantees are checked against the same obstacles.
struct WorldParams {
  /// Unknown octree leaves inside the locality sphere are obstacles (a "don't know" cell may
  /// hold anything). Outside the sphere only occupied leaves are: the model is coarse there
  /// and a view never covers the whole room, so unknown space far from the target is the arm's
  /// to move through (seed 000 §4.4: outside the sphere a general planner moves the arm).
  bool unknown_is_obstacle = true;
  double plane_thickness_m = 0.03;         ///< planes are solid slabs this thick behind their surface
  double unbounded_plane_half_size_m = 3;  ///< half the side of the square standing for a plane with no bounds
  double target_margin_m = 0.015;          ///< occupied leaves in the target's box grown by this are its own
  double target_unknown_margin_m = 0.03;   ///< unknown leaves likewise

  void validate(const char* where) const;
};

/// What a query touched.
struct WorldContact {
  enum class Kind { none, plane, object, cell };
  Kind kind = Kind::none;
  int index = -1;    ///< into WorkspaceModel::planes or ::objects; the leaf's number for a cell
  std::string name;  ///< "table", "object 3 (cereal_box_1)", "octree cell at (x, y, z)"
};

/// Which obstacles a query counts.
struct WorldFilter {
  bool target = true;  ///< false on the final straight approach (the target is where the hand goes)
  bool planes = true;  ///< false for a held object leaving its support
};

/// How many obstacles of each kind went in.
struct WorldSize {
  std::size_t planes = 0, objects = 0, cells = 0, cell_boxes = 0;
};

/// The workspace model as FCL geometry: each plane a convex slab over its bounds, each object
/// its mesh as an OBBRSS bounding-volume hierarchy, each obstacle leaf of the octree a box
/// (leaves straddling the target's box split into the pieces outside it); objects and leaves
/// in one dynamic AABB tree, the planes and the target apart, so that a query says whether
/// they count. Immutable after
/// construction; queries are const and safe from several threads at once.
class WSM_PLAN_EXPORT CollisionWorld {
 public:
  /// `target_index` indexes model.objects (-1: no target; then every object is an obstacle and
  /// the octree leaves are not filtered by a target box); `sphere` is the target's locality
  /// sphere, inside which unknown leaves are obstacles. Throws std::invalid_argument for an
  /// invalid model (non-rigid pose, inconsistent mesh), index or parameter.
  CollisionWorld(const scene::WorkspaceModel& model, int target_index, const octree::LocalitySphere& sphere,
                 const WorldParams& params = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// True when `query` (geometry at its transform, world frame, AABB computed) overlaps an
  /// obstacle that `filter` counts. `contact` (optional) receives the first obstacle found.
  [[nodiscard]] bool collides(const fcl::CollisionObjectd& query, const WorldFilter& filter,
                              WorldContact* contact = nullptr) const;
  /// A lower bound on the distance from `query` to the obstacles that `filter` counts (exact
  /// but for a query above a plane's top outside its bounds, where it is the height above the
  /// plane), or a value ≤ `stop_below_m` as soon as one is found that near (the search stops
  /// there); ≤ 0 on contact, +inf for an empty world.
  [[nodiscard]] double distance(const fcl::CollisionObjectd& query, const WorldFilter& filter,
                                double stop_below_m = 0) const;

  /// True when the point lies inside an object's closed mesh (ray parity) that `filter`
  /// counts: what collides() cannot see, as FCL's meshes are surfaces (a body wholly inside an
  /// object touches none of its triangles). `contact` (optional) names the object.
  [[nodiscard]] bool inside_object(const Eigen::Vector3d& p, const WorldFilter& filter,
                                   WorldContact* contact = nullptr) const;

  [[nodiscard]] const WorldSize& size() const;
  [[nodiscard]] int target_index() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::plan
