// SPDX-License-Identifier: BSD-3-Clause
#include "plan/fcl_mesh.h"

#include "wsm/robot/fcl_geometry.h"

namespace wsm::plan::detail {

std::shared_ptr<fcl::CollisionGeometryd> bvh_of(const core::Mesh& mesh) {
  // One builder of mesh BVHs: the robot module's, for its mesh shapes.
  robot::CollisionShape shape;
  shape.kind = robot::ShapeKind::mesh;
  auto geometry_only = std::make_shared<core::Mesh>();
  geometry_only->vertices = mesh.vertices;
  geometry_only->triangles = mesh.triangles;
  shape.mesh = std::move(geometry_only);
  return robot::make_fcl_geometry(shape);
}

std::shared_ptr<fcl::CollisionGeometryd> convex_of(const core::Mesh& mesh) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const Eigen::Vector3f& v : mesh.vertices) vertices->push_back(v.cast<double>());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : mesh.triangles) {
    faces->insert(faces->end(), {3, static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  }
  auto convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.triangles.size()), faces);
  convex->computeLocalAABB();
  return convex;
}

}  // namespace wsm::plan::detail
