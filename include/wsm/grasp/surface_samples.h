// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Points spread uniformly over a mesh's surface (area-weighted), for fitting primitives to a
// model the way they are fitted to a sensor's cluster.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/grasp/export.h"

namespace wsm::grasp {

/// `count` points on the triangles, each triangle chosen with probability proportional to its
/// area, uniform inside it; seeded (core::SplitMix), the same points on every platform.
/// Throws std::invalid_argument for a mesh without triangles of positive area or count 0.
[[nodiscard]] WSM_GRASP_EXPORT std::vector<Eigen::Vector3d> surface_samples(const core::Mesh& mesh, std::size_t count,
                                                                            std::uint64_t seed = 1);

}  // namespace wsm::grasp
