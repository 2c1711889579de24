// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/export.h"
#include "wsm/core/image.h"

namespace wsm::core {

/// A triangle mesh in metres. `normals`, `colors` and `uvs` are empty or one per vertex;
/// `texture` is an RGB image sampled with `uvs` (u right, v up, OpenGL convention) and is
/// empty when the mesh has none. Triangles are counter-clockwise seen from outside.
struct WSM_CORE_EXPORT Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Rgb8> colors;
  std::vector<Eigen::Vector2f> uvs;
  ImageU8 texture;

  [[nodiscard]] bool empty() const { return vertices.empty(); }
  [[nodiscard]] bool has_normals() const { return !normals.empty(); }
  [[nodiscard]] bool has_colors() const { return !colors.empty(); }
  [[nodiscard]] bool has_texture() const { return !uvs.empty() && !texture.empty(); }

  /// Bounds of the vertices.
  [[nodiscard]] Bounds3 bounds() const;

  /// Throws std::invalid_argument naming `where` when an attribute's length is not the vertex
  /// count, a triangle indexes past the vertices, or a vertex is not finite.
  void check_consistent(const char* where) const;

  /// Area-weighted vertex normals recomputed from the triangles (replaces `normals`).
  void compute_vertex_normals();

  /// Scales every vertex by `factor` (e.g. 0.001 for models in millimetres).
  void scale(float factor);
};

}  // namespace wsm::core
