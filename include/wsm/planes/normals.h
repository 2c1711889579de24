// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/organized_normals.h"
#include "wsm/planes/export.h"

namespace wsm::planes {

/// Organized-cloud normals live in core (shared with features and recognize).
using core::OrganizedNormalParams;
using core::organized_normal;
using core::organized_normals;

struct KnnNormalParams {
  int k = 16;                 ///< neighbours per point, the point itself included
  double max_radius_m = 0.05; ///< neighbours farther than this are left out; 0 = no limit
  int threads = 0;            ///< 0: one per hardware thread; the same normals at any count
};

/// Per-point normals of any cloud (organized or not) from its k nearest neighbours in a
/// nanoflann kd-tree: the eigenvector of the smallest eigenvalue of their covariance (computed
/// about the query point in double precision, so clouds far from the origin keep precision),
/// turned to face the sensor. NaN for invalid points and for points with fewer than 3
/// non-collinear neighbours within max_radius_m. Throws std::invalid_argument for k < 3 or a
/// negative radius.
[[nodiscard]] WSM_PLANES_EXPORT std::vector<Eigen::Vector3f> knn_normals(const core::Cloud& cloud,
                                                                         const KnnNormalParams& params = {});

}  // namespace wsm::planes
