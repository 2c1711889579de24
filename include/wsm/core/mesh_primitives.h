// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include "wsm/core/export.h"
#include "wsm/core/mesh.h"

namespace wsm::core {

/// An axis-aligned box centred at the origin with full side lengths `size_m`; 24 vertices
/// (4 per face, so that faces have their own normals and UVs covering [0, 1]² each), 12
/// triangles wound counter-clockwise seen from outside. Throws std::invalid_argument unless
/// every side is finite and > 0.
[[nodiscard]] WSM_CORE_EXPORT Mesh make_box(const Eigen::Vector3d& size_m);

/// A sphere of radius `radius_m` at the origin from `segments` longitudes × `rings` latitudes
/// (UVs: u along longitude, v from south to north pole). Throws unless radius > 0,
/// segments >= 3 and rings >= 2.
[[nodiscard]] WSM_CORE_EXPORT Mesh make_sphere(double radius_m, int segments = 64, int rings = 32);

/// A closed cylinder along +z from z = 0 to z = height_m (the base on the xy-plane, as an
/// object standing on a table), `segments` sides; the side's UVs wrap once around (u) and run
/// up (v), so a label texture wraps the can. Throws unless radius, height > 0, segments >= 3.
[[nodiscard]] WSM_CORE_EXPORT Mesh make_cylinder(double radius_m, double height_m, int segments = 64);

/// A rectangle in the z = 0 plane centred at the origin, normal +z, two triangles, UVs [0, 1]².
[[nodiscard]] WSM_CORE_EXPORT Mesh make_rectangle(double size_x_m, double size_y_m);

/// Appends `part` to `mesh` (vertices, triangles re-indexed, attributes kept only when both
/// have them or `mesh` is empty).
WSM_CORE_EXPORT void append_mesh(Mesh& mesh, const Mesh& part);

}  // namespace wsm::core
