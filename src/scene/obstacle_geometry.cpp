// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/scene/obstacle_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace wsm::scene {

namespace {

// Appends a closed prism over the convex polygon `top` (counter-clockwise seen from +normal)
// extruded by `-offset`.
void append_prism(core::Mesh& m, const std::vector<Eigen::Vector3d>& top, const Eigen::Vector3d& offset) {
  const auto n = static_cast<std::uint32_t>(top.size());
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (const Eigen::Vector3d& p : top) m.vertices.push_back(p.cast<float>());
  for (const Eigen::Vector3d& p : top) m.vertices.push_back((p - offset).cast<float>());
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({base, base + i, base + i + 1});               // top
    m.triangles.push_back({base + n, base + n + i + 1, base + n + i});   // bottom
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({base + i, base + n + i, base + n + j});
    m.triangles.push_back({base + i, base + n + j, base + j});
  }
}

}  // namespace

core::Mesh plane_slab(const core::Plane& plane, double thickness_m, const Eigen::Vector3d& near_point,
                      double half_size_m) {
  std::vector<Eigen::Vector3d> top;
  if (plane.has_bounds && plane.bounds.hull.size() >= 3) {
    top = plane.bounds.hull;
    // The hull is counter-clockwise seen from the normal side; keep it so, whatever its source.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < top.size(); ++i) area += top[i].cross(top[(i + 1) % top.size()]);
    if (area.dot(plane.normal) < 0) std::reverse(top.begin(), top.end());
  } else {
    const Eigen::Vector3d c = plane.project(near_point);
    const Eigen::Vector3d helper = std::abs(plane.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = plane.normal.cross(helper).normalized(), v = plane.normal.cross(u);
    top = {c - half_size_m * u - half_size_m * v, c + half_size_m * u - half_size_m * v,
           c + half_size_m * u + half_size_m * v, c - half_size_m * u + half_size_m * v};
  }
  core::Mesh m;
  append_prism(m, top, plane.normal * thickness_m);
  return m;
}

ObstacleCellFilter ObstacleCellFilter::around_target(const core::Bounds3& target_bounds,
                                                     const core::Pose& T_world_target,
                                                     const octree::LocalitySphere& sphere, bool unknown_is_obstacle,
                                                     double occupied_margin_m, double unknown_margin_m) {
  auto grown = [&](double margin) {
    core::Bounds3 b = target_bounds;
    b.min.array() -= margin;
    b.max.array() += margin;
    return b;
  };
  ObstacleCellFilter f;
  f.states = unknown_is_obstacle ? (octree::CellState::occupied | octree::CellState::unknown)
                                 : octree::StateMask(octree::CellState::occupied);
  f.sphere = sphere;
  f.T_target_world = T_world_target.inverse();
  f.exclude_occupied = grown(occupied_margin_m);
  f.exclude_unknown = grown(unknown_margin_m);
  return f;
}

int ObstacleCellFilter::inside(const Eigen::AlignedBox3d& b, const core::Bounds3& box) const {
  if (!box.valid) return 0;
  int in = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = T_target_world * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    in += (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (in == 8) return 2;
  const bool overlap = (hi.array() >= box.min.array()).all() && (lo.array() <= box.max.array()).all();
  return overlap ? 1 : 0;
}

CellUse ObstacleCellFilter::use(const octree::Cell& c) const {
  if (!states.has(c.state)) return CellUse::none;
  if (c.box().squaredExteriorDistance(sphere.centre) > sphere.radius_m * sphere.radius_m) return CellUse::none;
  const int in = inside(c.box(), exclude(c.state));
  return in == 2 ? CellUse::none : in == 1 ? CellUse::part : CellUse::whole;
}

void ObstacleCellFilter::split(const Eigen::AlignedBox3d& b, octree::CellState state, double finest_m,
                               const Eigen::AlignedBox3d& clip, std::vector<Eigen::AlignedBox3d>& out) const {
  const int in = inside(b, exclude(state));
  if (in == 2) return;
  const double size = b.max().x() - b.min().x();
  if (in == 0 || size <= finest_m * 1.5) {
    const Eigen::AlignedBox3d clipped = b.intersection(clip);
    if (!clipped.isEmpty()) out.push_back(clipped);
    return;
  }
  const Eigen::Vector3d c = b.center();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner = b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    split(Eigen::AlignedBox3d(c.cwiseMin(corner), c.cwiseMax(corner)), state, finest_m, clip, out);
  }
}

}  // namespace wsm::scene
