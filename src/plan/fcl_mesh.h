// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Triangle meshes as FCL geometry.
#include <fcl/fcl.h>

#include <memory>

#include "wsm/core/mesh.h"

namespace wsm::plan::detail {

/// The mesh as a bounding-volume hierarchy of OBBRSS (a surface: a body wholly inside a closed
/// mesh does not collide with it, so paths are checked from a free start in small steps).
[[nodiscard]] std::shared_ptr<fcl::CollisionGeometryd> bvh_of(const core::Mesh& mesh);

/// A closed convex mesh (a plane's slab) as a solid convex polytope: a body inside it collides.
[[nodiscard]] std::shared_ptr<fcl::CollisionGeometryd> convex_of(const core::Mesh& mesh);

}  // namespace wsm::plan::detail
