// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/mesh_primitives.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

namespace {

void require(bool ok, const char* where, const char* what) {
  if (!ok) throw std::invalid_argument(format_message(where, what));
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

Mesh make_box(const Eigen::Vector3d& size_m) {
  require(positive(size_m.x()) && positive(size_m.y()) && positive(size_m.z()), "wsm::core::make_box",
          "every side must be finite and > 0");
  const Eigen::Vector3f h = (size_m / 2).cast<float>();
  Mesh m;
  // Each face: outward normal n and two in-face axes a, b with a × b = n.
  const Eigen::Vector3f axes[6][3] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& f : axes) {
    const Eigen::Vector3f n = f[0], a = f[1], b = f[2];
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : corners) {
      m.vertices.push_back((n + c[0] * a + c[1] * b).cwiseProduct(h));
      m.normals.push_back(n);
      m.uvs.emplace_back((c[0] + 1) / 2, (c[1] + 1) / 2);
    }
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

Mesh make_sphere(double radius_m, int segments, int rings) {
  require(positive(radius_m) && segments >= 3 && rings >= 2, "wsm::core::make_sphere",
          "needs radius > 0, segments >= 3, rings >= 2");
  Mesh m;
  const auto r = static_cast<float>(radius_m);
  for (int i = 0; i <= rings; ++i) {
    const double lat = std::numbers::pi * (static_cast<double>(i) / rings - 0.5);  // south → north
    for (int j = 0; j <= segments; ++j) {
      const double lon = 2 * std::numbers::pi * j / segments;
      const Eigen::Vector3f n(static_cast<float>(std::cos(lat) * std::cos(lon)),
                              static_cast<float>(std::cos(lat) * std::sin(lon)),
                              static_cast<float>(std::sin(lat)));
      m.vertices.push_back(r * n);
      m.normals.push_back(n);
      m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(segments),
                         static_cast<float>(i) / static_cast<float>(rings));
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rings); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(segments); ++j) {
      const std::uint32_t a = i * row + j, b = a + 1, c = a + row, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  }
  return m;
}

Mesh make_cylinder(double radius_m, double height_m, int segments) {
  require(positive(radius_m) && positive(height_m) && segments >= 3, "wsm::core::make_cylinder",
          "needs radius > 0, height > 0, segments >= 3");
  Mesh m;
  const auto r = static_cast<float>(radius_m), hz = static_cast<float>(height_m);
  // Side: two rings with a seam column so the label's UVs wrap once.
  for (int j = 0; j <= segments; ++j) {
    const double a = 2 * std::numbers::pi * j / segments;
    const Eigen::Vector3f n(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0);
    for (int k = 0; k < 2; ++k) {
      m.vertices.emplace_back(r * n.x(), r * n.y(), static_cast<float>(k) * hz);
      m.normals.push_back(n);
      m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(segments), static_cast<float>(k));
    }
  }
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(segments); ++j) {
    const std::uint32_t a = 2 * j, b = a + 1, c = a + 2, d = a + 3;
    m.triangles.push_back({a, c, d});
    m.triangles.push_back({a, d, b});
  }
  // Caps: a centre vertex and a ring each.
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3f n(0, 0, k ? 1.f : -1.f);
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.emplace_back(0, 0, static_cast<float>(k) * hz);
    m.normals.push_back(n);
    m.uvs.emplace_back(0.5f, 0.5f);
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * j / segments;
      const auto c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
      m.vertices.emplace_back(r * c, r * s, static_cast<float>(k) * hz);
      m.normals.push_back(n);
      m.uvs.emplace_back(0.5f + 0.5f * c, 0.5f + 0.5f * s);
    }
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(segments); ++j) {
      const std::uint32_t a = centre + 1 + j, b = centre + 1 + (j + 1) % segments;
      if (k) m.triangles.push_back({centre, a, b});
      else m.triangles.push_back({centre, b, a});
    }
  }
  return m;
}

Mesh make_rectangle(double size_x_m, double size_y_m) {
  require(positive(size_x_m) && positive(size_y_m), "wsm::core::make_rectangle", "sides must be > 0");
  Mesh m;
  const auto hx = static_cast<float>(size_x_m / 2), hy = static_cast<float>(size_y_m / 2);
  m.vertices = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  m.normals.assign(4, Eigen::Vector3f::UnitZ());
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void append_mesh(Mesh& mesh, const Mesh& part) {
  const bool first = mesh.vertices.empty();
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  auto merge = [&](auto& dst, const auto& src) {
    if (first) dst = src;
    else if (!dst.empty() && !src.empty()) dst.insert(dst.end(), src.begin(), src.end());
    else dst.clear();  // one side lacks the attribute: drop it rather than misalign
  };
  merge(mesh.normals, part.normals);
  merge(mesh.colors, part.colors);
  merge(mesh.uvs, part.uvs);
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& t : part.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace wsm::core
