// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/objects.h"

#include <cmath>
#include <iterator>
#include <numbers>
#include <stdexcept>

#include "wsm/core/mesh_primitives.h"
#include "wsm/io/mesh_io.h"
#include "wsm/sim/textures.h"

namespace wsm::sim {

namespace {

core::Rgb8 paint(Random& rng) {
  return {static_cast<std::uint8_t>(40 + rng.index(200)), static_cast<std::uint8_t>(40 + rng.index(200)),
          static_cast<std::uint8_t>(40 + rng.index(200))};
}

// A tube of radius r along a polyline (closed ends are not needed: the handle's ends sit inside
// the mug body).
core::Mesh make_tube(const std::vector<Eigen::Vector3f>& path, float r, int sides) {
  core::Mesh m;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3f t = (path[std::min(i + 1, path.size() - 1)] - path[i == 0 ? 0 : i - 1]).normalized();
    const Eigen::Vector3f a = t.unitOrthogonal(), b = t.cross(a);
    for (int s = 0; s < sides; ++s) {
      const float ang = 2.0f * std::numbers::pi_v<float> * static_cast<float>(s) / static_cast<float>(sides);
      const Eigen::Vector3f n = std::cos(ang) * a + std::sin(ang) * b;
      m.vertices.push_back(path[i] + r * n);
      m.normals.push_back(n);
      m.uvs.emplace_back(static_cast<float>(s) / static_cast<float>(sides), static_cast<float>(i) / static_cast<float>(path.size()));
    }
  }
  const auto S = static_cast<std::uint32_t>(sides);
  for (std::uint32_t i = 0; i + 1 < path.size(); ++i) {
    for (std::uint32_t s = 0; s < S; ++s) {
      const std::uint32_t a = i * S + s, b = i * S + (s + 1) % S, c = a + S, d = b + S;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  }
  return m;
}

void texture_or_paint(ObjectModel& o, bool textured, Random& rng, int tw, int th) {
  o.mesh.texture = textured ? make_print_texture(tw, th, rng) : make_plain_texture(64, 64, paint(rng), rng);
}

}  // namespace

void canonicalize(ObjectModel& model) {
  const core::Bounds3 b = model.mesh.bounds();
  if (!b.valid) throw std::invalid_argument("[wsm::sim::canonicalize] mesh has no vertices");
  const Eigen::Vector3f shift(static_cast<float>(-(b.min.x() + b.max.x()) / 2),
                              static_cast<float>(-(b.min.y() + b.max.y()) / 2), static_cast<float>(-b.min.z()));
  double r2 = 0;
  for (auto& v : model.mesh.vertices) {
    v += shift;
    r2 = std::max(r2, static_cast<double>(v.x() * v.x() + v.y() * v.y()));
  }
  model.footprint_radius_m = std::sqrt(r2);
  model.height_m = b.max.z() - b.min.z();
}

ObjectModel make_box_object(const std::string& name, const Eigen::Vector3d& size_m, bool textured, Random& rng) {
  ObjectModel o{name, core::make_box(size_m), true, 0, 0};
  // make_box emits 6 faces of 4 vertices in order: give face f the atlas cell (f % 3, f / 3).
  for (std::size_t i = 0; i < o.mesh.uvs.size(); ++i) {
    const auto f = static_cast<float>(i / 4);
    const float col = std::fmod(f, 3.0f), row = std::floor(f / 3.0f);
    o.mesh.uvs[i] = {(col + o.mesh.uvs[i].x()) / 3.0f, (row + o.mesh.uvs[i].y()) / 2.0f};
  }
  texture_or_paint(o, textured, rng, 768, 512);
  canonicalize(o);
  return o;
}

ObjectModel make_can_object(const std::string& name, double radius_m, double height_m, bool textured, Random& rng) {
  ObjectModel o{name, core::make_cylinder(radius_m, height_m, 64), true, 0, 0};
  texture_or_paint(o, textured, rng, 512, 256);
  canonicalize(o);
  return o;
}

ObjectModel make_mug_object(const std::string& name, double radius_m, double height_m, bool textured, Random& rng) {
  ObjectModel o{name, core::make_cylinder(radius_m, height_m, 64), true, 0, 0};
  // Handle: a half circle in the xz-plane outside the body at +x.
  const auto hr = static_cast<float>(0.32 * height_m), tube = static_cast<float>(0.08 * radius_m + 0.002);
  const Eigen::Vector3f centre(static_cast<float>(radius_m) - 0.2f * hr, 0, static_cast<float>(height_m / 2));
  std::vector<Eigen::Vector3f> path;
  for (int i = 0; i <= 16; ++i) {
    const float a = std::numbers::pi_v<float> * (static_cast<float>(i) / 16.0f - 0.5f);
    path.push_back(centre + Eigen::Vector3f(hr * std::cos(a), 0, hr * std::sin(a)));
  }
  core::append_mesh(o.mesh, make_tube(path, tube, 12));
  texture_or_paint(o, textured, rng, 512, 256);
  canonicalize(o);
  return o;
}

ObjectModel make_blob_object(const std::string& name, double size_m, Random& rng) {
  ObjectModel o{name, core::make_sphere(size_m / 2, 48, 24), false, 0, 0};
  // Radial noise from a few random low-frequency terms keeps the surface smooth and closed.
  double a[4], fx[4], fy[4], fz[4];
  for (int k = 0; k < 4; ++k) {
    a[k] = rng.uniform(0.05, 0.15);
    fx[k] = rng.uniform(1, 3);
    fy[k] = rng.uniform(1, 3);
    fz[k] = rng.uniform(1, 3);
  }
  const double squash = rng.uniform(0.5, 0.9);
  for (auto& v : o.mesh.vertices) {
    const Eigen::Vector3d u = v.cast<double>().normalized();
    double s = 1;
    for (int k = 0; k < 4; ++k) s += a[k] * std::sin(fx[k] * u.x() * 3 + fy[k] * u.y() * 2 + fz[k] * u.z());
    v = (v.cast<double>() * s).cast<float>();
    v.z() *= static_cast<float>(squash);
  }
  o.mesh.compute_vertex_normals();
  texture_or_paint(o, false, rng, 64, 64);
  canonicalize(o);
  return o;
}

ObjectModel load_object_model(const std::filesystem::path& path, double scale, const std::string& name, bool known) {
  ObjectModel o{name, io::load_mesh(path, {.scale = scale}), known, 0, 0};
  canonicalize(o);
  return o;
}

std::vector<ObjectModel> make_object_library(int known, int clutter, Random& rng) {
  if (known < 0 || clutter < 0 || known > 1000 || clutter > 1000) {
    throw std::invalid_argument("[wsm::sim::make_object_library] counts must be in [0, 1000]");
  }
  std::vector<ObjectModel> lib;
  auto jitter = [&](double v) { return v * rng.uniform(0.85, 1.15); };
  for (int i = 0; i < known; ++i) {
    const std::string id = std::to_string(i);
    switch (i % 3) {
      case 0: lib.push_back(make_box_object("cereal_box_" + id, {jitter(0.19), jitter(0.07), jitter(0.27)}, true, rng)); break;
      case 1: lib.push_back(make_can_object("can_" + id, jitter(0.033), jitter(0.12), true, rng)); break;
      default: lib.push_back(make_mug_object("mug_" + id, jitter(0.041), jitter(0.095), true, rng)); break;
    }
  }
  for (int i = 0; i < clutter; ++i) {
    const std::string id = std::to_string(i);
    ObjectModel o;
    switch (i % 3) {
      case 0: o = make_box_object("clutter_box_" + id, {jitter(0.08), jitter(0.06), jitter(0.10)}, false, rng); break;
      case 1: o = make_can_object("clutter_cylinder_" + id, jitter(0.03), jitter(0.15), false, rng); break;
      default: o = make_blob_object("clutter_blob_" + id, jitter(0.09), rng); break;
    }
    o.known = false;
    lib.push_back(std::move(o));
  }
  return lib;
}

const std::vector<ObjectModel>& known_catalog() {
  // Built once (thread-safe static): the catalog's seed is part of its definition.
  static const std::vector<ObjectModel> catalog = [] {
    Random rng(0x5eed'ca7a'1095ULL);
    return make_object_library(kCatalogSize, 0, rng);
  }();
  return catalog;
}

const std::vector<ObjectModel>& textureless_catalog() {
  // Plain light household colours (a white mug, a cream box, ...), one per catalog index.
  static constexpr core::Rgb8 kPlain[kCatalogSize] = {
      {238, 228, 200},  // cream
      {200, 202, 204},  // light grey
      {245, 245, 242},  // white
      {190, 210, 232},  // pale blue
      {204, 226, 200},  // pale green
      {226, 214, 192},  // light beige
  };
  static const std::vector<ObjectModel> catalog = [] {
    std::vector<ObjectModel> plain = known_catalog();
    for (std::size_t i = 0; i < plain.size(); ++i) {
      core::Mesh& m = plain[i].mesh;
      m.texture = {};
      m.uvs.clear();
      m.colors.assign(m.vertices.size(), kPlain[i % std::size(kPlain)]);
    }
    return plain;
  }();
  return catalog;
}

}  // namespace wsm::sim
