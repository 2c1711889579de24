// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Hand-made workspace models with known geometry for the plan tests: a bounded table, boxes
// at chosen poses, octrees with chosen cells, FCL query spheres, and the built-in arm
// stretched out in chosen directions.
#include <fcl/fcl.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wsm/core/mesh_primitives.h"
#include "wsm/core/plane.h"
#include "wsm/octree/octree.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::test {

/// A horizontal plane at height z, normal +z, bounded by the square [x0, x1] × [y0, y1].
inline core::Plane table_plane(double z, double x0, double x1, double y0, double y1) {
  core::Plane p = core::Plane::from_point_normal(Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ());
  p.has_bounds = true;
  p.bounds.hull = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  p.bounds.half_extents_m = {0.5 * (x1 - x0), 0.5 * (y1 - y0)};
  p.bounds.area_m2 = (x1 - x0) * (y1 - y0);
  return p;
}

/// An unbounded horizontal plane at height z (a floor).
inline core::Plane floor_plane(double z) {
  return core::Plane::from_point_normal(Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ());
}

/// A floor 1 m below the base and the given objects.
inline scene::WorkspaceModel floor_and(std::vector<scene::ModelObject> objects) {
  scene::WorkspaceModel m;
  m.planes.push_back({"floor", floor_plane(-1.0)});
  m.objects = std::move(objects);
  return m;
}

inline core::Pose pose_at(const Eigen::Vector3d& t, double yaw_rad = 0) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

/// A box of full sides `size` centred on its object frame at `T_world_object`.
inline scene::ModelObject box_object(int id, const std::string& name, const Eigen::Vector3d& size,
                                     const core::Pose& T_world_object) {
  scene::ModelObject o;
  o.id = id;
  o.name = name;
  o.mesh = core::make_box(size);
  o.T_world_object = T_world_object;
  return o;
}

/// An FCL sphere of radius r at p, its AABB computed.
inline std::unique_ptr<fcl::CollisionObjectd> sphere_at(double r, const Eigen::Vector3d& p) {
  auto o = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(r), Eigen::Matrix3d::Identity(), p);
  o->computeAABB();
  return o;
}

/// One leaf of a hand-made octree: the leaf at `depth` holding `point`, in `state`.
struct CellSpec {
  Eigen::Vector3d point;
  int depth = octree::Octree::kMaxDepth;
  octree::CellState state = octree::CellState::occupied;
};

/// An octree of resolution `res` whose leaves are `background` everywhere except the given
/// cells, built with Octree::assign on OctoMap's grid (key 32768 at coordinate 0, child
/// index bit 0 x, bit 1 y, bit 2 z), independently of the builder.
inline octree::Octree tree_with_cells(double res, octree::CellState background, const std::vector<CellSpec>& cells) {
  using Key = std::array<std::int64_t, 3>;
  constexpr int kDepth = octree::Octree::kMaxDepth;
  struct Spec {
    Key key;  // finest key of the point
    int depth;
    octree::CellState state;
  };
  std::vector<Spec> specs;
  for (const CellSpec& c : cells) {
    Key k;
    for (int a = 0; a < 3; ++a) k[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(std::floor(c.point[a] / res)) + 32768;
    specs.push_back({k, c.depth, c.state});
  }
  std::vector<octree::Octree::Block> blocks;
  std::vector<std::uint8_t> summaries;
  auto bit = [](octree::CellState s) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(s)); };
  // Returns the entry of the node at `origin`, `depth`, and the states of its subtree.
  std::function<std::uint32_t(const Key&, int, std::uint8_t&)> node = [&](const Key& origin, int depth,
                                                                          std::uint8_t& states) -> std::uint32_t {
    const std::int64_t span = std::int64_t{1} << (kDepth - depth);
    bool split = false;
    for (const Spec& s : specs) {
      bool inside = true;
      for (std::size_t a = 0; a < 3; ++a) inside = inside && s.key[a] >= origin[a] && s.key[a] < origin[a] + span;
      if (!inside) continue;
      if (s.depth == depth) {
        states = bit(s.state);
        return static_cast<std::uint32_t>(s.state);
      }
      if (s.depth > depth) split = true;
    }
    if (!split) {
      states = bit(background);
      return static_cast<std::uint32_t>(background);
    }
    const std::size_t b = blocks.size();
    blocks.emplace_back();
    summaries.push_back(0);
    std::uint8_t all = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const std::int64_t half = span / 2;
      const Key child{origin[0] + ((i & 1u) ? half : 0), origin[1] + ((i & 2u) ? half : 0), origin[2] + ((i & 4u) ? half : 0)};
      std::uint8_t s = 0;
      const std::uint32_t e = node(child, depth + 1, s);
      blocks[b][i] = e;
      all = static_cast<std::uint8_t>(all | s);
    }
    summaries[b] = all;
    states = all;
    return octree::Octree::kInner | static_cast<std::uint32_t>(b);
  };
  std::uint8_t root_states = 0;
  const std::uint32_t root = node(Key{0, 0, 0}, 0, root_states);
  octree::Octree t(res, background);
  t.assign(root, std::move(blocks), std::move(summaries));
  return t;
}

/// The built-in arm stretched out horizontally (joint 2 at π/2 lays the straight arm along
/// the base's +x) and turned by `yaw` about joint 1.
inline Eigen::VectorXd stretched(double yaw) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[0] = yaw;
  q[1] = M_PI / 2;
  return q;
}

}  // namespace wsm::test

namespace wsm::test {

/// A wall 4 mm thick in the xz-plane of the base (y = 0), over x in [x0, x1] and z in
/// [z0, z1]: what the built-in arm stretched out horizontally (shoulder at z = 0.36) sweeps
/// through when joint 1 turns across 0.
inline scene::ModelObject thin_wall(int id, double x0, double x1, double z0, double z1) {
  return box_object(id, "wall", Eigen::Vector3d(x1 - x0, 0.004, z1 - z0),
                    pose_at(Eigen::Vector3d(0.5 * (x0 + x1), 0, 0.5 * (z0 + z1))));
}

}  // namespace wsm::test
