// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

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

/// The tree in an OctoMap binary file's bytes, the inverse of `to_octomap_bt`: free leaves
/// become empty, occupied leaves occupied, absent nodes unknown, and a node whose eight
/// children are the same leaf state becomes that leaf (the builder's form, so a tree read back
/// equals the tree written). A node marked as having children but holding none is unknown.
///
/// Reads the header OctoMap writes (first line "# Octomap OcTree binary file", then `id`,
/// `size`, `res` and `data` lines; `#` comments and unknown keywords are skipped), its
/// deprecated id "1", and the older header-less form (int32 3, float64 resolution, uint32 size,
/// little-endian). Only "id OcTree": the .bt of other OctoMap tree types is refused.
///
/// Throws io::FileError "<source_name>: <problem>" for malformed input: a missing or unknown
/// header, a resolution that is not finite and > 0, a size that is not the number of nodes the
/// data holds, truncated data, children below the finest depth, or bytes after the tree. Work
/// and memory are linear in `bytes.size()`, whatever the header claims. Thread-safe.
[[nodiscard]] WSM_OCTREE_EXPORT Octree from_octomap_bt(std::string_view bytes,
                                                       const std::string& source_name);

/// `from_octomap_bt` of the file at `path`. Throws io::FileError naming `path` when it cannot
/// be read or is malformed.
[[nodiscard]] WSM_OCTREE_EXPORT Octree read_octomap_bt(const std::filesystem::path& path);

}  // namespace wsm::octree
