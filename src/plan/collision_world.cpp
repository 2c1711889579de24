// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/collision_world.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plan/fcl_mesh.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/scene/obstacle_geometry.h"

namespace wsm::plan {

void WorldParams::validate(const char* where) const {
  core::require_finite_nonnegative(where, "plane_thickness_m", plane_thickness_m);
  core::require_finite_positive(where, "unbounded_plane_half_size_m", unbounded_plane_half_size_m);
  core::require_finite_nonnegative(where, "target_margin_m", target_margin_m);
  core::require_finite_nonnegative(where, "target_unknown_margin_m", target_unknown_margin_m);
}

namespace {

// What an FCL object of the world stands for, kept in its user data.
struct Tag {
  WorldContact::Kind kind;
  int index;
};

struct CollideData {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  const fcl::CollisionObjectd* hit = nullptr;
};

bool collide_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* raw) {
  auto* data = static_cast<CollideData*>(raw);
  if (data->hit) return true;
  data->result.clear();
  fcl::collide(a, b, data->request, data->result);
  if (data->result.isCollision()) {
    data->hit = a->getUserData() ? a : b;
    return true;
  }
  return false;
}

// Beyond this, a model's bounding-box distance stands for its mesh's (a lower bound).
constexpr double kBoxEnough = 0.01;

struct DistanceData {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  double stop_below = 0;
  double best = std::numeric_limits<double>::infinity();
};

// FCL's distance between convex shapes (GJK/EPA through libccd) can throw on near-touching
// pairs (fcl issues 319, 390): such a pair counts as touching, which only makes checks stricter.
double pair_distance(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, const fcl::DistanceRequestd& request,
                     fcl::DistanceResultd& result) {
  result.clear();
  try {
    fcl::distance(a, b, request, result);
  } catch (const std::exception&) {
    return 0;
  }
  return result.min_distance;
}

bool distance_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* raw, double& dist) {
  auto* data = static_cast<DistanceData*>(raw);
  data->best = std::min(data->best, pair_distance(a, b, data->request, data->result));
  dist = data->best;
  return data->best <= data->stop_below;
}

// The least signed distance of the query's geometry to the plane n·x + d = 0 (positive: wholly
// on the side the normal points to), from its support point along −n; -inf for geometry whose
// support is not computed here. A query wholly above a plane's top is at least this far from
// its slab, whatever the slab's bounds: a cheap and exact test where FCL would run GJK on every
// triangle of a mesh.
double height_above(const fcl::CollisionObjectd& q, const Eigen::Vector3d& n, double d) {
  const fcl::Transform3d& T = q.getTransform();
  const Eigen::Vector3d n_local = T.linear().transpose() * n;  // the normal in the geometry's frame
  const double centre = n.dot(T.translation()) + d;
  const fcl::CollisionGeometryd* g = q.collisionGeometry().get();
  switch (g->getNodeType()) {
    case fcl::GEOM_SPHERE: return centre - static_cast<const fcl::Sphered*>(g)->radius;
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d h = 0.5 * static_cast<const fcl::Boxd*>(g)->side;
      return centre - h.cwiseProduct(n_local.cwiseAbs()).sum();
    }
    case fcl::GEOM_CYLINDER: {
      const auto* c = static_cast<const fcl::Cylinderd*>(g);
      const double axial = std::abs(n_local.z()), radial = std::hypot(n_local.x(), n_local.y());
      return centre - 0.5 * c->lz * axial - c->radius * radial;
    }
    case fcl::BV_OBBRSS: {
      const auto* m = static_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(g);
      double low = std::numeric_limits<double>::infinity();
      for (int i = 0; i < m->num_vertices; ++i) low = std::min(low, n_local.dot(m->vertices[i]));
      return centre + low;
    }
    default: return -std::numeric_limits<double>::infinity();
  }
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<Tag> tags;  // stable storage: objects point into it
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;  // in the manager: cells
  // The models (but the target): exact meshes, and their bounding boxes in the object frame,
  // whose distance bounds the mesh's from below at the cost of one GJK pair instead of one per
  // triangle (FCL's mesh-shape distance).
  struct Model {
    std::unique_ptr<fcl::CollisionObjectd> mesh, box;
  };
  std::vector<Model> models;
  // The same meshes as triangles in the world frame, for the inside test (FCL's meshes are
  // surfaces: a body wholly inside one touches nothing). Index: the object's.
  struct Solid {
    int object = -1;
    Eigen::AlignedBox3d bounds;
    std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  };
  std::vector<Solid> solids;
  std::unique_ptr<fcl::CollisionObjectd> target, target_box;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> planes;
  std::vector<core::Plane> plane_equations;  // of the slabs' tops
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::string> plane_names, object_names;
  std::vector<Eigen::Vector3d> cell_centres;
  WorldSize size;
  int target_index = -1;

  void add(std::shared_ptr<fcl::CollisionGeometryd> geometry, const core::Pose& T_world, std::size_t tag) {
    auto object = std::make_unique<fcl::CollisionObjectd>(std::move(geometry), T_world.linear(), T_world.translation());
    object->setUserData(&tags[tag]);
    object->computeAABB();
    objects.push_back(std::move(object));
  }

  [[nodiscard]] WorldContact describe(const fcl::CollisionObjectd* hit) const {
    WorldContact c;
    const Tag* tag = hit ? static_cast<const Tag*>(hit->getUserData()) : nullptr;
    if (!tag) return c;
    c.kind = tag->kind;
    c.index = tag->index;
    const auto i = static_cast<std::size_t>(tag->index);
    switch (tag->kind) {
      case WorldContact::Kind::plane: c.name = plane_names[i]; break;
      case WorldContact::Kind::object: c.name = object_names[i]; break;
      case WorldContact::Kind::cell: {
        const Eigen::Vector3d& p = cell_centres[i];
        c.name = core::format_message("", "octree cell at (", p.x(), ", ", p.y(), ", ", p.z(), ")");
        break;
      }
      case WorldContact::Kind::none: break;
    }
    return c;
  }
};

CollisionWorld::CollisionWorld(const scene::WorkspaceModel& model, int target_index,
                               const octree::LocalitySphere& sphere, const WorldParams& params)
    : impl_(std::make_unique<Impl>()) {
  constexpr const char* kWhere = "wsm::plan::CollisionWorld";
  params.validate(kWhere);
  sphere.validate(kWhere);
  if (target_index < -1 || target_index >= static_cast<int>(model.objects.size())) {
    throw std::invalid_argument(core::format_message(kWhere, "target_index=", target_index, " is not an object of the model (",
                                                     model.objects.size(), " objects)"));
  }
  Impl& w = *impl_;
  w.target_index = target_index;

  // Every tag first: the objects keep pointers into the vector.
  std::vector<Eigen::AlignedBox3d> cells;
  std::vector<scene::ObstacleCellFilter> filters;
  if (model.obstacles) {
    core::Bounds3 target_bounds;  // invalid: nothing excluded
    core::Pose T_world_target = core::Pose::Identity();
    if (target_index >= 0) {
      const scene::ModelObject& t = model.objects[static_cast<std::size_t>(target_index)];
      target_bounds = t.mesh.bounds();
      T_world_target = t.T_world_object;
    }
    // Occupied leaves anywhere; unknown ones (by the policy) inside the sphere only.
    octree::LocalitySphere everywhere{sphere.centre, std::numeric_limits<double>::max()};
    filters.push_back(scene::ObstacleCellFilter::around_target(target_bounds, T_world_target, everywhere, false,
                                                               params.target_margin_m, params.target_unknown_margin_m));
    if (params.unknown_is_obstacle) {
      scene::ObstacleCellFilter f = scene::ObstacleCellFilter::around_target(
          target_bounds, T_world_target, sphere, true, params.target_margin_m, params.target_unknown_margin_m);
      f.states = octree::StateMask(octree::CellState::unknown);
      filters.push_back(f);
    }
    const Eigen::AlignedBox3d all(Eigen::Vector3d::Constant(-1e9), Eigen::Vector3d::Constant(1e9));
    for (const scene::ObstacleCellFilter& f : filters) {
      model.obstacles->for_each_leaf(f.states, [&](const octree::Cell& c) {
        const scene::CellUse use = f.use(c);
        if (use == scene::CellUse::none) return;
        ++w.size.cells;
        if (use == scene::CellUse::whole) {
          cells.push_back(c.box());
        } else {
          f.split(c.box(), c.state, model.obstacles->resolution(), all, cells);
        }
      });
    }
  }
  w.tags.reserve(model.planes.size() + model.objects.size() + cells.size());
  for (std::size_t i = 0; i < model.planes.size(); ++i) w.tags.push_back({WorldContact::Kind::plane, static_cast<int>(i)});
  for (std::size_t i = 0; i < model.objects.size(); ++i) w.tags.push_back({WorldContact::Kind::object, static_cast<int>(i)});
  for (std::size_t i = 0; i < cells.size(); ++i) w.tags.push_back({WorldContact::Kind::cell, static_cast<int>(i)});

  for (std::size_t i = 0; i < model.planes.size(); ++i) {
    const scene::ModelPlane& p = model.planes[i];
    const core::Mesh slab = scene::plane_slab(p.plane, std::max(params.plane_thickness_m, 1e-4), sphere.centre,
                                              params.unbounded_plane_half_size_m);
    auto plane = std::make_unique<fcl::CollisionObjectd>(detail::convex_of(slab));
    plane->setUserData(&w.tags[i]);
    plane->computeAABB();
    w.planes.push_back(std::move(plane));
    w.plane_equations.push_back(p.plane);
    w.plane_names.push_back(p.name.empty() ? core::format_message("", "plane ", i) : p.name);
    ++w.size.planes;
  }
  const std::size_t object_tag0 = model.planes.size();
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    const scene::ModelObject& o = model.objects[i];
    w.object_names.push_back(core::format_message("", "object ", o.id, " (", o.name, ")"));
    if (o.mesh.triangles.empty()) continue;
    o.mesh.check_consistent(kWhere);
    if (!o.T_world_object.matrix().allFinite() || !core::is_rigid(o.T_world_object, 1e-5)) {
      throw std::invalid_argument(core::format_message(kWhere, "object ", o.id, " (", o.name, ") has a pose that is not rigid"));
    }
    auto geometry = detail::bvh_of(o.mesh);
    Impl::Solid solid;
    solid.object = static_cast<int>(i);
    for (const auto& t : o.mesh.triangles) {
      std::array<Eigen::Vector3d, 3> tw;
      for (std::size_t k = 0; k < 3; ++k) {
        tw[k] = o.T_world_object * o.mesh.vertices[t[k]].cast<double>();
        solid.bounds.extend(tw[k]);
      }
      solid.triangles.push_back(tw);
    }
    w.solids.push_back(std::move(solid));
    const core::Bounds3 b = o.mesh.bounds();
    const Eigen::Vector3d side = (b.max - b.min).cwiseMax(Eigen::Vector3d::Constant(1e-4));
    const core::Pose T_box = o.T_world_object * Eigen::Translation3d(0.5 * (b.min + b.max));
    auto box = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(side.x(), side.y(), side.z()),
                                                      T_box.linear(), T_box.translation());
    box->setUserData(&w.tags[object_tag0 + i]);
    box->computeAABB();
    if (static_cast<int>(i) == target_index) {
      w.target = std::make_unique<fcl::CollisionObjectd>(geometry, o.T_world_object.linear(), o.T_world_object.translation());
      w.target->setUserData(&w.tags[object_tag0 + i]);
      w.target->computeAABB();
      w.target_box = std::move(box);
      continue;
    }
    auto mesh = std::make_unique<fcl::CollisionObjectd>(geometry, o.T_world_object.linear(), o.T_world_object.translation());
    mesh->setUserData(&w.tags[object_tag0 + i]);
    mesh->computeAABB();
    w.models.push_back({std::move(mesh), std::move(box)});
    ++w.size.objects;
  }
  const std::size_t cell_tag0 = object_tag0 + model.objects.size();
  w.cell_centres.reserve(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Eigen::AlignedBox3d& b = cells[i];
    const Eigen::Vector3d s = b.sizes();
    core::Pose T = core::Pose::Identity();
    T.translation() = b.center();
    w.add(std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z()), T, cell_tag0 + i);
    w.cell_centres.push_back(b.center());
  }
  w.size.cell_boxes = cells.size();
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(w.objects.size());
  for (auto& o : w.objects) raw.push_back(o.get());
  w.manager.registerObjects(raw);
  w.manager.setup();
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

bool CollisionWorld::collides(const fcl::CollisionObjectd& query, const WorldFilter& filter,
                              WorldContact* contact) const {
  // FCL's queries take non-const objects but do not change them.
  auto* q = const_cast<fcl::CollisionObjectd*>(&query);
  CollideData data;
  auto pair = [&](fcl::CollisionObjectd* o) {
    if (data.hit || !o->getAABB().overlap(q->getAABB())) return;
    data.result.clear();
    fcl::collide(q, o, data.request, data.result);
    if (data.result.isCollision()) data.hit = o;
  };
  if (filter.planes) {
    for (std::size_t i = 0; i < impl_->planes.size(); ++i) {
      const core::Plane& e = impl_->plane_equations[i];
      if (height_above(query, e.normal, e.offset) > 0) continue;  // wholly above the slab's top
      pair(impl_->planes[i].get());
    }
  }
  if (filter.target && impl_->target) pair(impl_->target.get());
  for (const Impl::Model& m : impl_->models) pair(m.mesh.get());
  if (!data.hit && !impl_->objects.empty()) impl_->manager.collide(q, &data, collide_callback);
  if (contact) *contact = impl_->describe(data.hit);
  return data.hit != nullptr;
}

double CollisionWorld::distance(const fcl::CollisionObjectd& query, const WorldFilter& filter,
                                double stop_below_m) const {
  auto* q = const_cast<fcl::CollisionObjectd*>(&query);
  DistanceData data;
  data.stop_below = stop_below_m;
  auto pair = [&](fcl::CollisionObjectd* o) {
    if (data.best <= stop_below_m) return;
    data.best = std::min(data.best, pair_distance(q, o, data.request, data.result));
  };
  if (filter.planes) {
    for (std::size_t i = 0; i < impl_->planes.size(); ++i) {
      const core::Plane& e = impl_->plane_equations[i];
      const double h = height_above(query, e.normal, e.offset);
      if (h > 0) {
        data.best = std::min(data.best, h);  // a lower bound on the distance to the slab
      } else {
        pair(impl_->planes[i].get());
      }
    }
  }
  // A model's bounding box first: far enough, it bounds the mesh's distance well enough.
  auto model = [&](fcl::CollisionObjectd* mesh, fcl::CollisionObjectd* box) {
    if (data.best <= stop_below_m) return;
    const double d_box = pair_distance(q, box, data.request, data.result);
    if (d_box >= data.best) return;
    data.best = std::min(data.best, d_box > kBoxEnough ? d_box : pair_distance(q, mesh, data.request, data.result));
  };
  if (filter.target && impl_->target) model(impl_->target.get(), impl_->target_box.get());
  for (const Impl::Model& m : impl_->models) model(m.mesh.get(), m.box.get());
  if (data.best > stop_below_m && !impl_->objects.empty()) impl_->manager.distance(q, &data, distance_callback);
  return data.best;
}

bool CollisionWorld::inside_object(const Eigen::Vector3d& p, const WorldFilter& filter, WorldContact* contact) const {
  // Ray parity along a direction no table-top mesh is aligned with: an odd number of crossings
  // means inside a closed mesh.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.0123, 0.0457, 1.0).normalized();
  for (const Impl::Solid& s : impl_->solids) {
    if (s.object == impl_->target_index && !filter.target) continue;
    if (!s.bounds.contains(p)) continue;
    int crossings = 0;
    for (const auto& t : s.triangles) {
      // Möller–Trumbore.
      const Eigen::Vector3d e1 = t[1] - t[0], e2 = t[2] - t[0], h = dir.cross(e2);
      const double a = e1.dot(h);
      if (std::abs(a) < 1e-14) continue;
      const Eigen::Vector3d sp = p - t[0];
      const double u = sp.dot(h) / a;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d qv = sp.cross(e1);
      const double v = dir.dot(qv) / a;
      if (v < 0 || u + v > 1) continue;
      if (e2.dot(qv) / a > 0) ++crossings;
    }
    if (crossings % 2 == 1) {
      if (contact) {
        contact->kind = WorldContact::Kind::object;
        contact->index = s.object;
        contact->name = impl_->object_names[static_cast<std::size_t>(s.object)];
      }
      return true;
    }
  }
  return false;
}

const WorldSize& CollisionWorld::size() const { return impl_->size; }
int CollisionWorld::target_index() const { return impl_->target_index; }

}  // namespace wsm::plan
