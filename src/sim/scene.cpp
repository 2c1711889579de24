// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/scene.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/sim/textures.h"

namespace wsm::sim {

namespace {

core::Mesh transformed(core::Mesh m, const core::Pose& T) {
  for (auto& v : m.vertices) v = (T * v.cast<double>()).cast<float>();
  for (auto& n : m.normals) n = (T.linear() * n.cast<double>()).cast<float>();
  return m;
}

core::Pose translation(double x, double y, double z) {
  core::Pose p = core::Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace

const SceneObject& Scene::target() const {
  for (const auto& o : objects) {
    if (o.target) return o;
  }
  throw std::logic_error("[wsm::sim::Scene::target] the scene has no objects");
}

Scene generate_scene(const SceneParams& p) {
  if (p.known_objects < 0 || p.clutter_objects < 0 || !(p.table_size_m.minCoeff() > 0.2) ||
      !(p.table_height_m > 0.2) || !(p.gap_m >= 0)) {
    throw std::invalid_argument(core::format_message("wsm::sim::generate_scene", "known_objects=", p.known_objects,
                                                     " clutter_objects=", p.clutter_objects,
                                                     " need >= 0; the table must be > 0.2 m in each size"));
  }
  Random rng(p.seed);
  Scene s;
  s.seed = p.seed;
  s.textureless = p.textureless;
  s.table_size_m = p.table_size_m;
  s.table_height_m = p.table_height_m;
  // Room: floor, wall; table: a 4 cm top and four legs.
  const double wall_y = 1.5;
  s.floor = core::make_rectangle(6, 6);
  s.floor.texture = make_plain_texture(256, 256, {150, 130, 110}, rng);
  s.floor.uvs = {{0, 0}, {8, 0}, {8, 8}, {0, 8}};  // repeat the wood-ish tile
  core::Pose T_wall = core::Pose::Identity();
  T_wall.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_wall.translation() = Eigen::Vector3d(0, wall_y, 1.5);
  s.wall = transformed(core::make_rectangle(6, 3), T_wall);
  s.wall.texture = make_plain_texture(64, 64, {215, 215, 205}, rng);
  const double top = 0.04, h = p.table_height_m;
  s.table = transformed(core::make_box({p.table_size_m.x(), p.table_size_m.y(), top}), translation(0, 0, h - top / 2));
  for (int i = 0; i < 4; ++i) {
    const double x = (i % 2 ? 1 : -1) * (p.table_size_m.x() / 2 - 0.05), y = (i / 2 ? 1 : -1) * (p.table_size_m.y() / 2 - 0.05);
    core::append_mesh(s.table, transformed(core::make_box({0.05, 0.05, h - top}), translation(x, y, (h - top) / 2)));
  }
  // A printed cloth, tiled 4 × 4 over the top, gives the table texture for stereo and keypoints.
  s.table.texture = make_print_texture(256, 256, rng);
  for (auto& uv : s.table.uvs) uv *= 4.0f;
  s.floor_plane = core::Plane::from_point_normal({0, 0, 0}, {0, 0, 1});
  s.wall_plane = core::Plane::from_point_normal({0, wall_y, 0}, {0, -1, 0});
  s.table_plane = core::Plane::from_point_normal({0, 0, h}, {0, 0, 1});

  // Objects: models, then rejection-sampled non-overlapping footprints on the table top.
  Random model_rng = rng.split();
  std::vector<ObjectModel> models;
  for (const ModelFile& f : p.model_files) {
    const std::string stem = f.path.stem().string();
    models.push_back(load_object_model(f.path, f.scale, stem + "_" + std::to_string(models.size()), f.known));
  }
  // Known objects come from the fixed catalog (so one object database serves every scene): a
  // random order of its entries, repeated when more are asked for (several instances of one model).
  // The textureless catalog has the same shapes in the same order and draws nothing from the
  // generators, so both catalogs give the same placement for a seed.
  const std::vector<ObjectModel>& catalog = p.textureless ? textureless_catalog() : known_catalog();
  std::vector<std::size_t> order(catalog.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[model_rng.index(i)]);
  for (int i = 0; i < p.known_objects; ++i) models.push_back(catalog[order[static_cast<std::size_t>(i) % order.size()]]);
  for (ObjectModel& m : make_object_library(0, p.clutter_objects, model_rng)) models.push_back(std::move(m));
  std::vector<Eigen::Vector3d> placed;  // (x, y, footprint radius)
  for (std::size_t i = 0; i < models.size(); ++i) {
    const double r = models[i].footprint_radius_m;
    const double hx = p.table_size_m.x() / 2 - r - 0.02, hy = p.table_size_m.y() / 2 - r - 0.02;
    bool ok = false;
    double x = 0, y = 0;
    for (int attempt = 0; attempt < 2000 && !ok && hx > 0 && hy > 0; ++attempt) {
      x = rng.uniform(-hx, hx);
      y = rng.uniform(-hy, hy);
      ok = true;
      for (const auto& q : placed) {
        if (std::hypot(x - q.x(), y - q.y()) < r + q.z() + p.gap_m) {
          ok = false;
          break;
        }
      }
    }
    if (!ok) {
      throw std::runtime_error(core::format_message("wsm::sim::generate_scene", "object ", i, " (", models[i].name,
                                                    ") does not fit on the table: use fewer objects or a larger table"));
    }
    placed.emplace_back(x, y, r);
    SceneObject o;
    o.id = static_cast<int>(i);
    o.model = models[i].name;
    o.known = models[i].known;
    o.T_world_object.linear() = Eigen::AngleAxisd(rng.uniform(0, 2 * std::numbers::pi), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    o.T_world_object.translation() = Eigen::Vector3d(x, y, h);
    s.objects.push_back(o);
  }
  if (!s.objects.empty()) {
    std::size_t t = 0;
    while (t < s.objects.size() && !s.objects[t].known) ++t;
    s.objects[t < s.objects.size() ? t : 0].target = true;
  }
  s.models = std::move(models);
  return s;
}

}  // namespace wsm::sim
