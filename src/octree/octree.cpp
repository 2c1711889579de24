// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/octree/octree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "keys.h"
#include "wsm/core/format.h"

namespace wsm::octree {

using detail::Key;

const char* to_string(CellState state) {
  switch (state) {
    case CellState::unknown: return "unknown";
    case CellState::empty: return "empty";
    case CellState::occupied: return "occupied";
  }
  return "invalid";
}

Octree::Octree(double resolution_m, CellState root_state)
    : resolution_(resolution_m), root_(static_cast<std::uint32_t>(root_state)) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    throw std::invalid_argument(
        core::format_message("wsm::octree::Octree", "resolution_m = ", resolution_m, " must be finite and > 0"));
  }
}

namespace {

bool is_inner(std::uint32_t e) { return (e & Octree::kInner) != 0; }
std::uint32_t block_of(std::uint32_t e) { return e & ~Octree::kInner; }
CellState state_of(std::uint32_t e) { return static_cast<CellState>(e); }

Cell make_cell(const Key& origin, int depth, double res, CellState s) {
  Cell c;
  c.size_m = res * detail::span(depth);
  c.centre = detail::corner(origin, res) + Eigen::Vector3d::Constant(c.size_m / 2);
  c.depth = depth;
  c.state = s;
  return c;
}

/// Walks the tree, visiting only subtrees that may hold `states`; `enter(origin, depth)`
/// says whether to descend into a node (or report a leaf), `leaf(cell)` returns true to stop.
template <typename Enter, typename Leaf>
bool walk(const Octree& t, std::uint32_t entry, const Key& origin, int depth, StateMask states,
          const std::vector<std::uint8_t>& summaries, Enter&& enter, Leaf&& leaf) {
  if (is_inner(entry)) {
    if ((summaries[block_of(entry)] & states.bits) == 0) return false;
  } else if (!states.has(state_of(entry))) {
    return false;
  }
  if (!enter(origin, depth)) return false;
  if (!is_inner(entry)) return leaf(make_cell(origin, depth, t.resolution(), state_of(entry)));
  const auto& block = t.blocks()[block_of(entry)];
  for (unsigned i = 0; i < 8; ++i) {
    if (walk(t, block[i], detail::child_origin(origin, depth, i), depth + 1, states, summaries, enter, leaf))
      return true;
  }
  return false;
}

const Key kRootOrigin{0, 0, 0};

/// Integer key range [lo, hi] (inclusive) covered by an axis-aligned box; false when the box
/// misses the root cube or is not finite.
bool key_range(const Eigen::AlignedBox3d& box, double res, Key& lo, Key& hi) {
  if (!box.min().allFinite() || !box.max().allFinite() || (box.min().array() > box.max().array()).any())
    return false;
  const double inv = 1.0 / res;
  for (int a = 0; a < 3; ++a) {
    const double kl = std::floor(box.min()[a] * inv) + detail::kKeyOffset;
    const double kh = std::floor(box.max()[a] * inv) + detail::kKeyOffset;
    if (kh < 0 || kl >= detail::kKeyCount) return false;
    lo[a] = static_cast<std::uint32_t>(std::max(0.0, kl));
    hi[a] = static_cast<std::uint32_t>(std::min<double>(detail::kKeyCount - 1, kh));
  }
  return true;
}

bool keys_overlap(const Key& origin, int depth, const Key& lo, const Key& hi) {
  const std::uint32_t s = detail::span(depth);
  for (int a = 0; a < 3; ++a) {
    if (origin[a] > hi[a] || origin[a] + s - 1 < lo[a]) return false;
  }
  return true;
}

/// Separating-axis test of an axis-aligned cube against an oriented box. With `all_axes`
/// false only the six face normals are tried: conservative (may report overlap), cheaper,
/// used to prune inner nodes; leaves use all fifteen axes.
struct ObbTester {
  Eigen::Vector3d c;          // box centre, world
  Eigen::Matrix3d R;          // columns: box axes in world
  Eigen::Vector3d e;          // half extents
  Eigen::Matrix3d absR;
  explicit ObbTester(const OrientedBox& b)
      : c(b.T_world_box.translation()), R(b.T_world_box.linear()), e(b.half_extents_m) {
    absR = R.cwiseAbs().array() + 1e-12;
  }
  bool overlaps(const Eigen::Vector3d& cube_centre, double half, bool all_axes) const {
    const Eigen::Vector3d d = c - cube_centre;  // world
    // World axes (cube faces): box radius along world axis a = Σ_j |R(a,j)| e_j.
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) > half + absR.row(a).dot(e)) return false;
    }
    // Box axes: cube radius along box axis j = half · Σ_a |R(a,j)|.
    for (int j = 0; j < 3; ++j) {
      if (std::abs(d.dot(R.col(j))) > half * absR.col(j).sum() + e[j]) return false;
    }
    if (!all_axes) return true;
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a).cross(R.col(j));
        if (axis.squaredNorm() < 1e-12) continue;
        const double rc = half * axis.cwiseAbs().sum();
        const double rb = e[0] * std::abs(axis.dot(R.col(0))) + e[1] * std::abs(axis.dot(R.col(1))) +
                          e[2] * std::abs(axis.dot(R.col(2)));
        if (std::abs(d.dot(axis)) > rc + rb) return false;
      }
    }
    return true;
  }
};

}  // namespace

void Octree::assign(std::uint32_t root, std::vector<Block> blocks, std::vector<std::uint8_t> summaries) {
  const char* where = "wsm::octree::Octree::assign";
  if (summaries.size() != blocks.size())
    throw std::invalid_argument(core::format_message(where, blocks.size(), " blocks but ", summaries.size(), " summaries"));
  auto check = [&](std::uint32_t e) {
    if (is_inner(e) ? block_of(e) >= blocks.size() : e > static_cast<std::uint32_t>(CellState::occupied))
      throw std::invalid_argument(core::format_message(where, "entry ", e, " is neither a state nor a block"));
  };
  check(root);
  for (const auto& b : blocks)
    for (auto e : b) check(e);
  root_ = root;
  blocks_ = std::move(blocks);
  summaries_ = std::move(summaries);
}

std::optional<Cell> Octree::cell_at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const auto key = detail::key_of(p, 1.0 / resolution_);
  if (!key) return std::nullopt;
  std::uint32_t e = root_;
  Key origin = kRootOrigin;
  int depth = 0;
  while (is_inner(e)) {
    const unsigned i = detail::child_index(*key, depth);
    origin = detail::child_origin(origin, depth, i);
    e = blocks_[block_of(e)][i];
    ++depth;
  }
  return make_cell(origin, depth, resolution_, state_of(e));
}

CellState Octree::state_at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return CellState::unknown;
  const auto key = detail::key_of(p, 1.0 / resolution_);
  if (!key) return CellState::unknown;
  std::uint32_t e = root_;
  int depth = 0;
  while (is_inner(e)) e = blocks_[block_of(e)][detail::child_index(*key, depth++)];
  return state_of(e);
}

void Octree::for_each_leaf(StateMask states, const std::function<void(const Cell&)>& visit) const {
  walk(*this, root_, kRootOrigin, 0, states, summaries_, [](const Key&, int) { return true; },
       [&](const Cell& c) {
         visit(c);
         return false;
       });
}

std::vector<Cell> Octree::leaves(StateMask states) const {
  std::vector<Cell> out;
  for_each_leaf(states, [&](const Cell& c) { out.push_back(c); });
  return out;
}

std::vector<Cell> Octree::cells_in_box(const Eigen::AlignedBox3d& box, StateMask states) const {
  std::vector<Cell> out;
  Key lo{}, hi{};
  if (!key_range(box, resolution_, lo, hi)) return out;
  walk(*this, root_, kRootOrigin, 0, states, summaries_,
       [&](const Key& o, int d) { return keys_overlap(o, d, lo, hi); },
       [&](const Cell& c) {
         out.push_back(c);
         return false;
       });
  return out;
}

bool Octree::any_in_box(const Eigen::AlignedBox3d& box, StateMask states) const {
  Key lo{}, hi{};
  if (!key_range(box, resolution_, lo, hi)) return false;
  return walk(*this, root_, kRootOrigin, 0, states, summaries_,
              [&](const Key& o, int d) { return keys_overlap(o, d, lo, hi); }, [](const Cell&) { return true; });
}

namespace {
template <typename Leaf>
bool walk_obb(const Octree& t, const std::vector<std::uint8_t>& summaries, const OrientedBox& box, StateMask states,
              Leaf&& leaf) {
  const char* where = "wsm::octree::Octree::cells_in_box";
  if (!box.T_world_box.matrix().allFinite() || !box.half_extents_m.allFinite() ||
      (box.half_extents_m.array() < 0).any()) {
    throw std::invalid_argument(core::format_message(where, "the oriented box must be finite with half extents >= 0"));
  }
  // Prune by the box's axis-aligned bounds in keys first, then by the face axes.
  const Eigen::Vector3d r = box.T_world_box.linear().cwiseAbs() * box.half_extents_m;
  const Eigen::AlignedBox3d aabb(box.T_world_box.translation() - r, box.T_world_box.translation() + r);
  Key lo{}, hi{};
  if (!key_range(aabb, t.resolution(), lo, hi)) return false;
  const ObbTester obb(box);
  const double res = t.resolution();
  return walk(t, t.root(), kRootOrigin, 0, states, summaries,
              [&](const Key& o, int d) {
                if (!keys_overlap(o, d, lo, hi)) return false;
                const double half = res * detail::span(d) / 2;
                return obb.overlaps(detail::corner(o, res) + Eigen::Vector3d::Constant(half), half, false);
              },
              [&](const Cell& c) { return obb.overlaps(c.centre, c.size_m / 2, true) && leaf(c); });
}
}  // namespace

std::vector<Cell> Octree::cells_in_box(const OrientedBox& box, StateMask states) const {
  std::vector<Cell> out;
  walk_obb(*this, summaries_, box, states, [&](const Cell& c) {
    out.push_back(c);
    return false;
  });
  return out;
}

bool Octree::any_in_box(const OrientedBox& box, StateMask states) const {
  return walk_obb(*this, summaries_, box, states, [](const Cell&) { return true; });
}

namespace {
/// Entry and exit of a ray in a cube (slab test); false when it misses.
bool ray_cube(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_dir, const Eigen::Vector3d& lo, double size,
              double& t0, double& t1) {
  t0 = 0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    double ta = (lo[a] - o[a]) * inv_dir[a];
    double tb = (lo[a] + size - o[a]) * inv_dir[a];
    if (std::isnan(ta) || std::isnan(tb)) {  // ray parallel to the slab, on its boundary plane
      if (o[a] < lo[a] || o[a] > lo[a] + size) return false;
      continue;
    }
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

struct RayWalk {
  const Octree& t;
  const std::vector<std::uint8_t>& summaries;
  Eigen::Vector3d o, inv_dir;
  double max_t;
  StateMask states;

  std::optional<RayHit> visit(std::uint32_t e, const Key& origin, int depth, double t0) const {
    const bool inner = (e & Octree::kInner) != 0;
    if (!inner) {
      if (!states.has(static_cast<CellState>(e))) return std::nullopt;
      return RayHit{t0, make_cell(origin, depth, t.resolution(), static_cast<CellState>(e))};
    }
    const std::uint32_t b = e & ~Octree::kInner;
    if ((summaries[b] & states.bits) == 0) return std::nullopt;
    const double child_size = t.resolution() * detail::span(depth + 1);
    std::array<std::pair<double, unsigned>, 8> order{};
    int n = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const Key co = detail::child_origin(origin, depth, i);
      double c0 = 0, c1 = 0;
      if (ray_cube(o, inv_dir, detail::corner(co, t.resolution()), child_size, c0, c1) && c0 <= max_t)
        order[static_cast<std::size_t>(n++)] = {c0, i};
    }
    for (int k = 1; k < n; ++k) {  // insertion sort of at most eight entries by entry distance
      for (int j = k; j > 0 && order[static_cast<std::size_t>(j)].first < order[static_cast<std::size_t>(j - 1)].first; --j)
        std::swap(order[static_cast<std::size_t>(j)], order[static_cast<std::size_t>(j - 1)]);
    }
    for (int k = 0; k < n; ++k) {
      const unsigned i = order[static_cast<std::size_t>(k)].second;
      if (auto hit = visit(t.blocks()[b][i], detail::child_origin(origin, depth, i), depth + 1,
                           order[static_cast<std::size_t>(k)].first))
        return hit;
    }
    return std::nullopt;
  }
};
}  // namespace

std::optional<RayHit> Octree::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                        double max_distance_m, StateMask states) const {
  const char* where = "wsm::octree::Octree::first_hit";
  if (!origin.allFinite() || !direction.allFinite() || direction.norm() < 1e-12)
    throw std::invalid_argument(core::format_message(where, "the ray needs a finite origin and a non-zero direction"));
  if (std::isnan(max_distance_m) || max_distance_m < 0)
    throw std::invalid_argument(core::format_message(where, "max_distance_m = ", max_distance_m, " must be >= 0"));
  const Eigen::Vector3d d = direction.normalized();
  const Eigen::Vector3d inv = d.cwiseInverse();
  const double root_size = resolution_ * detail::span(0);
  double t0 = 0, t1 = 0;
  if (!ray_cube(origin, inv, detail::corner(kRootOrigin, resolution_), root_size, t0, t1) || t0 > max_distance_m)
    return std::nullopt;
  RayWalk w{*this, summaries_, origin, inv, max_distance_m, states};
  return w.visit(root_, kRootOrigin, 0, t0);
}

StateCounts Octree::counts() const {
  StateCounts c;
  for_each_leaf(CellState::occupied | CellState::empty | CellState::unknown, [&](const Cell& cell) {
    switch (cell.state) {
      case CellState::occupied: ++c.occupied; break;
      case CellState::empty: ++c.empty; break;
      case CellState::unknown: ++c.unknown; break;
    }
  });
  return c;
}

std::array<double, Octree::kMaxDepth + 1> Octree::volume_by_depth(CellState state) const {
  std::array<double, kMaxDepth + 1> v{};
  for_each_leaf(state, [&](const Cell& c) { v[static_cast<std::size_t>(c.depth)] += c.size_m * c.size_m * c.size_m; });
  return v;
}

std::pair<double, double> Octree::leaf_size_range(StateMask states) const {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for_each_leaf(states, [&](const Cell& c) {
    lo = std::min(lo, c.size_m);
    hi = std::max(hi, c.size_m);
  });
  return hi == 0 ? std::pair{0.0, 0.0} : std::pair{lo, hi};
}

std::size_t Octree::memory_bytes() const {
  return sizeof(*this) + blocks_.capacity() * sizeof(Block) + summaries_.capacity();
}

}  // namespace wsm::octree
