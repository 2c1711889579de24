// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The surface of a primitive as a triangle mesh: how a bounding volume joins the workspace model
// as a solid (seed 002 §IV-B: unknown obstacles "approximated by bounding volumes"), so that the
// accessibility analysis renders it and the planner collides with it like any object's model.

#include "wsm/core/mesh.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/primitives.h"

namespace wsm::grasp {

/// The primitive's closed surface in the frame its pose is given in (T_frame_primitive applied):
/// a box of its size, a cylinder of `segments` sides (z along its axis, centred), a sphere of
/// `segments` longitudes. Throws std::invalid_argument for a size that is not finite and > 0, a
/// pose that is not finite, or segments < 3.
[[nodiscard]] WSM_GRASP_EXPORT core::Mesh primitive_mesh(const Primitive& primitive, int segments = 32);

}  // namespace wsm::grasp
