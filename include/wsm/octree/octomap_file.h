// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>

#include "wsm/octree/export.h"
#include "wsm/octree/octree.h"

namespace wsm::octree {

/// The tree in OctoMap's binary format (`.bt`, "id OcTree"), which octovis, RViz's OctoMap
/// display and MoveIt read: occupied leaves as occupied, empty leaves as free, unknown leaves
/// as absent nodes. The grids coincide (octree.h), so coarse leaves stay single coarse nodes
/// and nothing is resampled.
[[nodiscard]] WSM_OCTREE_EXPORT std::string to_octomap_bt(const Octree& tree);

/// Writes `to_octomap_bt(tree)` to `path` atomically. Throws io::FileError when it cannot.
WSM_OCTREE_EXPORT void write_octomap_bt(const Octree& tree, const std::filesystem::path& path);

}  // namespace wsm::octree
