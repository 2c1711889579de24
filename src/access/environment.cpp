// SPDX-License-Identifier: BSD-3-Clause
#include "access/environment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

namespace wsm::access::detail {

namespace {

// A box face on an integer grid of `unit`: axis `a`, side `s`, the plane's coordinate `p` and
// its extent [b0, b1] × [c0, c1] along the other two axes (b = a + 1, c = a + 2, mod 3).
struct Rect {
  int a, s;
  long p, b0, b1, c0, c1;
};

Rect rect_of(const Eigen::AlignedBox3d& box, int a, int s, double unit) {
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  auto q = [unit](double x) { return std::lround(x / unit); };
  return {a, s, q(s ? box.max()[a] : box.min()[a]), q(box.min()[b]), q(box.max()[b]), q(box.min()[c]), q(box.max()[c])};
}

// Merges coplanar faces that continue each other into larger rectangles: runs along b, then
// runs of equal strips along c (greedy meshing). Fewer, larger triangles: a wall of unknown
// cells becomes a few quads.
void merge_rects(std::vector<Rect>& rects) {
  auto sweep = [&rects](auto key, auto same_strip, auto extend) {
    std::sort(rects.begin(), rects.end(), [&](const Rect& x, const Rect& y) { return key(x) < key(y); });
    std::vector<Rect> out;
    for (const Rect& r : rects) {
      if (!out.empty() && same_strip(out.back(), r) && extend(out.back(), r)) continue;
      out.push_back(r);
    }
    rects.swap(out);
  };
  auto same_plane = [](const Rect& x, const Rect& y) { return x.a == y.a && x.s == y.s && x.p == y.p; };
  sweep([](const Rect& r) { return std::tuple(r.a, r.s, r.p, r.c0, r.c1, r.b0); },
        [&](const Rect& x, const Rect& y) { return same_plane(x, y) && x.c0 == y.c0 && x.c1 == y.c1; },
        [](Rect& x, const Rect& y) {
          if (y.b0 > x.b1) return false;
          x.b1 = std::max(x.b1, y.b1);
          return true;
        });
  sweep([](const Rect& r) { return std::tuple(r.a, r.s, r.p, r.b0, r.b1, r.c0); },
        [&](const Rect& x, const Rect& y) { return same_plane(x, y) && x.b0 == y.b0 && x.b1 == y.b1; },
        [](Rect& x, const Rect& y) {
          if (y.c0 > x.c1) return false;
          x.c1 = std::max(x.c1, y.c1);
          return true;
        });
}

// The face as a quad, pushed out of its box by `grow` and grown by it in its plane.
Quad quad_of(const Rect& r, double unit, double grow) {
  const int b = (r.a + 1) % 3, c = (r.a + 2) % 3;
  Quad q;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector3d p;
    p[r.a] = static_cast<double>(r.p) * unit + (r.s ? grow : -grow);
    p[b] = (k == 1 || k == 2) ? static_cast<double>(r.b1) * unit + grow : static_cast<double>(r.b0) * unit - grow;
    p[c] = (k >= 2) ? static_cast<double>(r.c1) * unit + grow : static_cast<double>(r.c0) * unit - grow;
    q[static_cast<std::size_t>(k)] = p.cast<float>();
  }
  return q;
}

}  // namespace

namespace {

// All six faces of a box, for a leaf split near the target (its neighbours are not looked up).
void append_box(std::vector<Rect>& rects, const Eigen::AlignedBox3d& b, double unit) {
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < 2; ++s) rects.push_back(rect_of(b, a, s, unit));
  }
}

}  // namespace

std::vector<Quad> octree_obstacle_faces(const octree::Octree& tree, const scene::ObstacleCellFilter& filter,
                                        double grow_m, std::size_t& cells) {
  const octree::LocalitySphere& sphere = filter.sphere;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(sphere.radius_m);
  const Eigen::AlignedBox3d cube(sphere.centre - r, sphere.centre + r);
  std::vector<Quad> m;
  std::vector<Rect> rects;
  const double unit = tree.resolution() / 1024;  // exact for the grid, fine for clipped edges
  cells = 0;
  std::vector<Eigen::AlignedBox3d> pieces;
  for (const octree::Cell& c : tree.cells_in_box(cube, filter.states)) {
    const scene::CellUse d = filter.use(c);
    if (d == scene::CellUse::none) continue;
    ++cells;
    const Eigen::AlignedBox3d b = c.box();
    if (d == scene::CellUse::part) {
      // Split pieces draw all six faces: their neighbours are not looked up.
      pieces.clear();
      filter.split(b, c.state, tree.resolution(), cube, pieces);
      for (const Eigen::AlignedBox3d& piece : pieces) append_box(rects, piece, unit);
      continue;
    }
    const Eigen::AlignedBox3d clipped = b.intersection(cube);
    // Only the faces on the obstacles' boundary: a face whose neighbour across it is a wholly
    // drawn leaf at least as large covers nothing that neighbour does not (the grids are
    // aligned, so such a leaf spans the whole face). A solid block then costs its surface, not
    // its volume, in triangles and in fill, which is what the rasterizer pays for on a CPU.
    for (int a = 0; a < 3; ++a) {
      for (int s = 0; s < 2; ++s) {
        const bool clipped_here = s ? clipped.max()[a] < b.max()[a] : clipped.min()[a] > b.min()[a];
        if (!clipped_here) {
          Eigen::Vector3d across = c.centre;
          across[a] += (s ? 1 : -1) * 0.5 * (c.size_m + tree.resolution());
          const std::optional<octree::Cell> n = tree.cell_at(across);
          if (n && n->size_m >= c.size_m - 1e-12 && filter.use(*n) == scene::CellUse::whole) continue;
        }
        rects.push_back(rect_of(clipped, a, s, unit));
      }
    }
  }
  merge_rects(rects);
  for (const Rect& face : rects) m.push_back(quad_of(face, unit, grow_m));
  return m;
}

core::Mesh faces_in_view(const std::vector<Quad>& faces, const core::Pose& T_camera_world, double half_extent_m,
                         double far_m) {
  const Eigen::Isometry3f T = T_camera_world.cast<float>();
  const auto h = static_cast<float>(half_extent_m), f = static_cast<float>(far_m);
  core::Mesh m;
  for (const Quad& q : faces) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    std::array<Eigen::Vector3f, 4> c;
    for (std::size_t k = 0; k < 4; ++k) {
      c[k] = T * q[k];
      lo = lo.cwiseMin(c[k]);
      hi = hi.cwiseMax(c[k]);
    }
    if (hi.x() < -h || lo.x() > h || hi.y() < -h || lo.y() > h || hi.z() < 0 || lo.z() > f) continue;
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (const Eigen::Vector3f& p : q) m.vertices.push_back(p);
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

void block_rays_inside_slabs(core::ImageF32& depth, const core::Pose& T_world_camera, double pixel_m,
                             const std::vector<const core::Plane*>& planes, double thickness_m) {
  const int w = depth.width, h = depth.height;
  for (const core::Plane* plane : planes) {
    // Signed distance and hull test are affine in the pixel position: step them per pixel.
    const Eigen::Vector3d ex = T_world_camera.linear().col(0) * pixel_m, ey = T_world_camera.linear().col(1) * pixel_m;
    const Eigen::Vector3d origin = T_world_camera * Eigen::Vector3d((0.5 - 0.5 * w) * pixel_m, (0.5 - 0.5 * h) * pixel_m, 0);
    const std::vector<Eigen::Vector3d>& hull = plane->bounds.hull;
    const bool bounded = plane->has_bounds && hull.size() >= 3;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d p = origin + u * ex + v * ey;
        const double sd = plane->signed_distance(p);
        if (sd > 0 || sd < -thickness_m) continue;
        bool inside = true;
        for (std::size_t i = 0; bounded && inside && i < hull.size(); ++i) {
          const Eigen::Vector3d& a = hull[i];
          const Eigen::Vector3d& b = hull[(i + 1) % hull.size()];
          inside = (b - a).cross(p - a).dot(plane->normal) >= 0;
        }
        if (inside) depth.at(u, v) = 0.f;
      }
    }
  }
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

void Uploads::remove(render::MeshId id) {
  const auto it = std::find(ids_.begin(), ids_.end(), id);
  if (it == ids_.end()) return;
  ids_.erase(it);
  renderer_.remove_mesh(id);
}

render::MeshId Uploads::add(const core::Mesh& mesh) {
  ids_.push_back(renderer_.add_mesh(mesh));
  return ids_.back();
}

}  // namespace wsm::access::detail
