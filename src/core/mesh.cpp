// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/mesh.h"

#include <limits>
#include <stdexcept>

#include "core/check_length.h"
#include "wsm/core/format.h"

namespace wsm::core {

Bounds3 Mesh::bounds() const { return compute_bounds(vertices); }

void Mesh::check_consistent(const char* where) const {
  const std::size_t n = vertices.size();
  check_attribute_length(where, "normals", normals.size(), n, "mesh's vertex");
  check_attribute_length(where, "colors", colors.size(), n, "mesh's vertex");
  check_attribute_length(where, "uvs", uvs.size(), n, "mesh's vertex");
  for (std::size_t i = 0; i < n; ++i) {
    if (!vertices[i].allFinite()) {
      throw std::invalid_argument(format_message(where, "vertex ", i, " is not finite"));
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t idx : triangles[t]) {
      if (idx >= n) {
        throw std::invalid_argument(format_message(where, "triangle ", t, " indexes vertex ", idx,
                                                   " but there are ", n, " vertices"));
      }
    }
  }
}

void Mesh::compute_vertex_normals() {
  normals.assign(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& tri : triangles) {
    const Eigen::Vector3f& a = vertices[tri[0]];
    // The cross product's length is twice the area: summing it weights faces by area.
    const Eigen::Vector3f n = (vertices[tri[1]] - a).cross(vertices[tri[2]] - a);
    for (std::uint32_t idx : tri) normals[idx] += n;
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Zero();
  }
}

void Mesh::scale(float factor) {
  for (auto& v : vertices) v *= factor;
}

}  // namespace wsm::core
