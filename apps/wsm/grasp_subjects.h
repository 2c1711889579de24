// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `wsm grasps` plans for: an object's mesh, a database entry, one cluster's points, or the
// clusters standing on the table of a scene cloud (issue 13).
#include <optional>
#include <string>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/core/stage_timer.h"
#include "wsm/recognize/object_database.h"

namespace wsm::cli {

struct GraspSubject {
  std::string label;                    ///< "mesh", "points", "model NAME", "cluster K"
  std::vector<Eigen::Vector3d> points;  ///< surface samples or measured points, the input's frame
  std::optional<core::Mesh> mesh;       ///< the object's model when there is one
  std::optional<core::Plane> table;     ///< the table a cluster stands on (the fast path)
  std::vector<recognize::Grasp> stored; ///< a database entry's grasps, as stored
};

struct SubjectOptions {
  std::string input;        ///< a mesh, a cloud, or a scene cloud with `cluster`
  std::string db, model;    ///< a database entry instead of `input`
  std::string cluster;      ///< "", an index, or "all"
  std::size_t samples = 3000;
  bool world = false;       ///< a dataset input in its world frame
};

/// The subjects the options name (one, or one per cluster with cluster "all"). Throws
/// std::invalid_argument (or io::FileError) with a message saying what to give instead.
[[nodiscard]] std::vector<GraspSubject> load_grasp_subjects(const SubjectOptions& options, core::StageTimer& timer);

}  // namespace wsm::cli
