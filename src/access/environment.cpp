// SPDX-License-Identifier: BSD-3-Clause
#include "access/environment.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace wsm::access::detail {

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

void append_box(core::Mesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(static_cast<float>((i & 1) ? hi.x() : lo.x()), static_cast<float>((i & 2) ? hi.y() : lo.y()),
                            static_cast<float>((i & 4) ? hi.z() : lo.z()));
  }
  // Corner index = x | y << 1 | z << 2; two triangles per face (winding does not matter: the
  // visibility renders do not cull).
  static constexpr std::array<std::array<std::uint32_t, 4>, 6> kFaces{
      {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}}};
  for (const auto& f : kFaces) {
    m.triangles.push_back({base + f[0], base + f[1], base + f[2]});
    m.triangles.push_back({base + f[0], base + f[2], base + f[3]});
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

core::Mesh octree_cells_mesh(const octree::Octree& tree, octree::StateMask states, const octree::LocalitySphere& sphere,
                             const core::Pose& T_world_exclude, const core::Bounds3& exclude, std::size_t& cells) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(sphere.radius_m);
  const Eigen::AlignedBox3d cube(sphere.centre - r, sphere.centre + r);
  const core::Pose T_exclude_world = T_world_exclude.inverse();
  core::Mesh m;
  cells = 0;
  for (const octree::Cell& c : tree.cells_in_box(cube, states)) {
    const Eigen::AlignedBox3d b = c.box();
    if (b.squaredExteriorDistance(sphere.centre) > sphere.radius_m * sphere.radius_m) continue;
    if (exclude.valid) {
      bool inside = true;
      for (int i = 0; i < 8 && inside; ++i) {
        const Eigen::Vector3d p = T_exclude_world * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
        inside = (p.array() >= exclude.min.array()).all() && (p.array() <= exclude.max.array()).all();
      }
      if (inside) continue;
    }
    const Eigen::AlignedBox3d clipped = b.intersection(cube);
    append_box(m, clipped.min(), clipped.max());
    ++cells;
  }
  return m;
}

void sample_surface(const core::Mesh& mesh, const core::Pose& T_world_mesh, double spacing_m,
                    std::vector<Eigen::Vector3f>& out) {
  const Eigen::Isometry3f T = T_world_mesh.cast<float>();
  for (const Eigen::Vector3f& v : mesh.vertices) out.push_back(T * v);
  constexpr int kMaxSteps = 20;  // bounds the points per triangle of a coarse mesh
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int steps = std::clamp(static_cast<int>(std::ceil(longest / spacing_m)), 1, kMaxSteps);
    for (int i = 1; i < steps; ++i) {
      for (int j = 1; i + j < steps; ++j) {
        const float wi = static_cast<float>(i) / static_cast<float>(steps);
        const float wj = static_cast<float>(j) / static_cast<float>(steps);
        out.push_back(T * (a + wi * (b - a) + wj * (c - a)));
      }
    }
  }
}

Uploads::~Uploads() {
  for (const render::MeshId id : ids_) {
    try {
      renderer_.remove_mesh(id);
    } catch (...) {  // a destructor must not throw; the renderer frees the rest with its context
    }
  }
}

render::MeshId Uploads::add(const core::Mesh& mesh) {
  ids_.push_back(renderer_.add_mesh(mesh));
  return ids_.back();
}

}  // namespace wsm::access::detail
