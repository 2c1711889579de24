// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/primitive_mesh.h"

#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::grasp {

core::Mesh primitive_mesh(const Primitive& primitive, int segments) {
  constexpr const char* kWhere = "grasp::primitive_mesh: ";
  if (!primitive.size.allFinite() || !(primitive.size.minCoeff() > 0)) {
    throw std::invalid_argument(core::format_message(kWhere, "size (", primitive.size.transpose(), ") must be finite and > 0"));
  }
  if (!primitive.T_frame_primitive.matrix().allFinite()) throw std::invalid_argument(core::format_message(kWhere, "the pose is not finite"));
  if (segments < 3) throw std::invalid_argument(core::format_message(kWhere, "segments=", segments, " must be >= 3"));
  core::Mesh mesh;
  // Each core factory's own frame, moved to the primitive's centred frame.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  switch (primitive.type) {
    case PrimitiveType::box: mesh = core::make_box(primitive.size); break;
    case PrimitiveType::cylinder:
      mesh = core::make_cylinder(0.5 * primitive.size.x(), primitive.size.z(), segments);
      shift.z() = -0.5 * primitive.size.z();  // make_cylinder stands on z = 0
      break;
    case PrimitiveType::sphere: mesh = core::make_sphere(0.5 * primitive.size.x(), segments, (segments + 1) / 2); break;
  }
  mesh.uvs.clear();
  const Eigen::Matrix3f R = primitive.T_frame_primitive.linear().cast<float>();
  const Eigen::Vector3f t = (primitive.T_frame_primitive * shift).cast<float>();
  for (Eigen::Vector3f& v : mesh.vertices) v = R * v + t;
  for (Eigen::Vector3f& n : mesh.normals) n = R * n;
  return mesh;
}

}  // namespace wsm::grasp
