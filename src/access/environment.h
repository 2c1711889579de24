// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The environment of the visibility tests: what the target and the gripper must not be hidden
// by, uploaded to a renderer for one analysis and removed again afterwards.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "wsm/access/accessibility.h"
#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/octree/build.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::access::detail {

/// A solid slab for a plane: the bounded hull (or, for an unbounded plane, a square of side
/// `2·half_size_m` around the projection of `near_point`) extruded `thickness_m` against the
/// normal, so that a gripper pushed into a table is hidden by the table's front face.
[[nodiscard]] core::Mesh plane_slab(const core::Plane& plane, double thickness_m, const Eigen::Vector3d& near_point,
                                    double half_size_m);

/// The octree's leaves in `states` that overlap `sphere` as one mesh of boxes (each clipped to
/// the sphere's bounding cube, so a coarse unknown leaf does not reach far out), leaving out
/// leaves that lie wholly inside `exclude` (the target's box, in `T_world_exclude`'s frame).
/// `cells` receives how many leaves went in.
[[nodiscard]] core::Mesh octree_cells_mesh(const octree::Octree& tree, octree::StateMask states,
                                           const octree::LocalitySphere& sphere, const core::Pose& T_world_exclude,
                                           const core::Bounds3& exclude, std::size_t& cells);

/// Points on a mesh's surface (object frame → world by `T_world_mesh`): the vertices and a
/// barycentric grid of about `spacing_m` on every triangle, for the locality heuristic.
void sample_surface(const core::Mesh& mesh, const core::Pose& T_world_mesh, double spacing_m,
                    std::vector<Eigen::Vector3f>& out);

/// The meshes of one analysis in a renderer; removed when this goes out of scope.
class Uploads {
 public:
  explicit Uploads(render::Renderer& renderer) : renderer_(renderer) {}
  ~Uploads();
  Uploads(const Uploads&) = delete;
  Uploads& operator=(const Uploads&) = delete;
  render::MeshId add(const core::Mesh& mesh);

 private:
  render::Renderer& renderer_;
  std::vector<render::MeshId> ids_;
};

}  // namespace wsm::access::detail
