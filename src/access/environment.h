// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The environment of the visibility tests: what the target and the gripper must not be hidden
// by, uploaded to a renderer for one analysis and removed again afterwards.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "wsm/access/accessibility.h"
#include "wsm/core/image.h"
#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/octree/build.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/obstacle_geometry.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::access::detail {

/// One square face of an obstacle cell, world frame.
using Quad = std::array<Eigen::Vector3f, 4>;

/// The octree's obstacle leaves (`filter`, see scene::ObstacleCellFilter) as the faces on the
/// obstacle volume's boundary (a face between two drawn leaves hides nothing), each leaf clipped
/// to the sphere's bounding cube (a coarse unknown leaf does not reach far out) and grown by
/// `grow_m` on every side: grown by half a pixel's diagonal, a box covers the centre of every
/// pixel it touches, which is the line pass's boundary offset (seed 000 §4.2) for free. Leaves
/// straddling the target's box are split down to the finest cells and only the pieces outside
/// are drawn. `cells` receives how many leaves went in.
[[nodiscard]] std::vector<Quad> octree_obstacle_faces(const octree::Octree& tree, const scene::ObstacleCellFilter& filter,
                                                      double grow_m, std::size_t& cells);

/// The faces whose bounds in the camera frame (`T_camera_world`) reach into the view's column
/// |x|, |y| ≤ half_extent_m, 0 ≤ z ≤ far_m, as one mesh (world frame): what one direction's
/// orthographic view can see, so each render draws its column only.
[[nodiscard]] core::Mesh faces_in_view(const std::vector<Quad>& faces, const core::Pose& T_camera_world,
                                       double half_extent_m, double far_m);

/// Sets the depth of every pixel of the orthographic `depth` image (pixel edge `pixel_m`,
/// camera `T_world_camera`, square, centred on the axis) to 0 where the pixel's ray starts
/// (on the near plane, depth 0) inside one of the planes' slabs: within `thickness_m` behind
/// the plane and inside its hull (or anywhere for an unbounded plane).
void block_rays_inside_slabs(core::ImageF32& depth, const core::Pose& T_world_camera, double pixel_m,
                             const std::vector<const core::Plane*>& planes, double thickness_m);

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
  /// Frees one mesh added here before the others.
  void remove(render::MeshId id);

 private:
  render::Renderer& renderer_;
  std::vector<render::MeshId> ids_;
};

}  // namespace wsm::access::detail
