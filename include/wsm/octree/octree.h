// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/octree/export.h"

namespace wsm::octree {

/// What the obstacle model knows about a cell (seed 000 §3.3).
enum class CellState : std::uint8_t {
  unknown = 0,   ///< "don't know": outside every view, or hidden behind surfaces
  empty = 1,     ///< observed free space, between a camera and the surfaces it measured
  occupied = 2,  ///< holds obstacle points (dense and uniform enough, or at the finest size)
};

[[nodiscard]] WSM_OCTREE_EXPORT const char* to_string(CellState state);

/// A set of states for queries, e.g. `occupied | unknown` for collision checking where what is
/// not seen counts as an obstacle.
struct StateMask {
  std::uint8_t bits = 0;
  constexpr StateMask() = default;
  constexpr StateMask(CellState s) : bits(static_cast<std::uint8_t>(1u << static_cast<unsigned>(s))) {}  // NOLINT
  [[nodiscard]] constexpr bool has(CellState s) const { return (bits >> static_cast<unsigned>(s)) & 1u; }
  friend constexpr StateMask operator|(StateMask a, StateMask b) {
    StateMask m;
    m.bits = static_cast<std::uint8_t>(a.bits | b.bits);
    return m;
  }
};
constexpr StateMask operator|(CellState a, CellState b) { return StateMask(a) | StateMask(b); }

/// One leaf cell: an axis-aligned cube.
struct Cell {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double size_m = 0;  ///< edge length
  int depth = 0;      ///< 0 = the root; `Octree::kMaxDepth` = the finest resolution
  CellState state = CellState::unknown;
  [[nodiscard]] Eigen::AlignedBox3d box() const {
    const Eigen::Vector3d h = Eigen::Vector3d::Constant(size_m / 2);
    return {centre - h, centre + h};
  }
};

/// A box at any orientation: `T_world_box` places a box of `half_extents_m` centred at its origin.
struct OrientedBox {
  core::Pose T_world_box = core::Pose::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
};

/// The first cell of the asked states met along a ray.
struct RayHit {
  double distance_m = 0;  ///< from the ray origin to where the ray enters the cell (0 inside it)
  Cell cell;
};

struct StateCounts {
  std::size_t occupied = 0, empty = 0, unknown = 0;
};

/// A multi-resolution octree of obstacles on OctoMap's grid, so that it exports to `.bt`
/// without resampling: keys of 16 bits per axis, the root a cube of 2^16 finest cells centred
/// on the world origin, a cell at depth d of edge resolution · 2^(16 − d). Every inner node has
/// eight children; a leaf may sit at any depth (a coarse leaf stands for all its finest cells).
///
/// Storage: one block of eight 32-bit entries per inner node, each entry either a leaf state or
/// the index of the child's block, and one byte per block saying which states its subtree
/// holds, so queries skip subtrees without the asked states. 33 bytes per inner node, leaves
/// cost nothing beyond their entry.
///
/// Built by `OctreeBuilder` (build.h); immutable afterwards. Queries are const and thread-safe.
class WSM_OCTREE_EXPORT Octree {
 public:
  static constexpr int kMaxDepth = 16;

  /// An octree whose root is one leaf of `root_state`. Throws std::invalid_argument unless
  /// `resolution_m` is finite and > 0.
  explicit Octree(double resolution_m, CellState root_state = CellState::unknown);

  /// Edge of the finest cells (depth kMaxDepth), metres.
  [[nodiscard]] double resolution() const { return resolution_; }

  /// State of the leaf holding `p`; unknown outside the root cube or for non-finite points.
  [[nodiscard]] CellState state_at(const Eigen::Vector3d& p) const;
  /// The leaf holding `p`; nullopt outside the root cube or for non-finite points.
  [[nodiscard]] std::optional<Cell> cell_at(const Eigen::Vector3d& p) const;

  /// Calls `visit` for every leaf whose state is in `states`, depth first in child order.
  void for_each_leaf(StateMask states, const std::function<void(const Cell&)>& visit) const;
  /// The leaves in `states` as a list.
  [[nodiscard]] std::vector<Cell> leaves(StateMask states) const;

  /// Leaves in `states` that overlap `box` (closed boxes: touching counts).
  [[nodiscard]] std::vector<Cell> cells_in_box(const Eigen::AlignedBox3d& box, StateMask states) const;
  [[nodiscard]] std::vector<Cell> cells_in_box(const OrientedBox& box, StateMask states) const;
  /// True when some leaf in `states` overlaps `box`; stops at the first one (collision checks).
  [[nodiscard]] bool any_in_box(const Eigen::AlignedBox3d& box, StateMask states) const;
  [[nodiscard]] bool any_in_box(const OrientedBox& box, StateMask states) const;

  /// The first leaf in `states` along origin + t·direction for t in [0, max_distance_m];
  /// nullopt when there is none. `direction` need not be unit length (it is normalised).
  /// Throws std::invalid_argument for a non-finite origin or a zero direction.
  [[nodiscard]] std::optional<RayHit> first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                double max_distance_m, StateMask states) const;

  /// Number of leaves in each state. Leaves outside everything observed are one coarse unknown
  /// leaf each, so `unknown` counts cells, not volume.
  [[nodiscard]] StateCounts counts() const;
  /// Volume (m³) of the leaves in each state, summed per depth: `volume_by_depth(s)[d]`.
  [[nodiscard]] std::array<double, kMaxDepth + 1> volume_by_depth(CellState state) const;
  /// Smallest and largest edge of the leaves in `states` (0, 0 when there is none).
  [[nodiscard]] std::pair<double, double> leaf_size_range(StateMask states) const;
  /// Inner nodes (blocks).
  [[nodiscard]] std::size_t inner_nodes() const { return blocks_.size(); }
  /// Bytes held by the tree's storage.
  [[nodiscard]] std::size_t memory_bytes() const;

  // --- low level, for the builder and the OctoMap writer ---------------------------------
  /// An entry is a leaf state (< kInner) or kInner | block index.
  static constexpr std::uint32_t kInner = 0x80000000u;
  using Block = std::array<std::uint32_t, 8>;
  [[nodiscard]] std::uint32_t root() const { return root_; }
  [[nodiscard]] const std::vector<Block>& blocks() const { return blocks_; }
  /// Replaces the whole tree (the builder's output). `summaries[i]` must be the StateMask bits
  /// of block i's subtree. Throws std::invalid_argument for inconsistent input.
  void assign(std::uint32_t root, std::vector<Block> blocks, std::vector<std::uint8_t> summaries);

 private:
  double resolution_;
  std::uint32_t root_;
  std::vector<Block> blocks_;
  std::vector<std::uint8_t> summaries_;
};

}  // namespace wsm::octree
