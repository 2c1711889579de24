// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/robot/fcl_geometry.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::robot {

namespace {

constexpr const char* kMake = "wsm::robot::make_fcl_geometry";

void require_size(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0)) {
    throw std::invalid_argument(
        core::format_message(kMake, name, "=", value, " must be finite and > 0"));
  }
}

// Bounding sphere of a shape in its own frame: centre and radius.
std::pair<Eigen::Vector3d, double> bounding_sphere(const CollisionShape& s) {
  switch (s.kind) {
    case ShapeKind::sphere:
      return {Eigen::Vector3d::Zero(), s.size.x()};
    case ShapeKind::box:
      return {Eigen::Vector3d::Zero(), 0.5 * s.size.norm()};
    case ShapeKind::cylinder:
      return {Eigen::Vector3d::Zero(), std::hypot(s.size.x(), 0.5 * s.size.y())};
    case ShapeKind::mesh:
      break;
  }
  Eigen::Vector3f lo = s.mesh->vertices.front(), hi = lo;
  for (const Eigen::Vector3f& v : s.mesh->vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d c = (0.5f * (lo + hi)).cast<double>();
  double r = 0;
  for (const Eigen::Vector3f& v : s.mesh->vertices) r = std::max(r, (v.cast<double>() - c).norm());
  return {c, r};
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const CollisionShape& s) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (s.kind) {
    case ShapeKind::sphere:
      require_size(s.size.x(), "sphere radius");
      g = std::make_shared<fcl::Sphered>(s.size.x());
      break;
    case ShapeKind::box:
      for (int i = 0; i < 3; ++i) require_size(s.size[i], "box side");
      g = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
      break;
    case ShapeKind::cylinder:
      require_size(s.size.x(), "cylinder radius");
      require_size(s.size.y(), "cylinder length");
      g = std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
      break;
    case ShapeKind::mesh: {
      if (!s.mesh || s.mesh->vertices.empty() || s.mesh->triangles.empty()) {
        throw std::invalid_argument(
            core::format_message(kMake, "a mesh shape needs a mesh with triangles"));
      }
      std::vector<fcl::Vector3d> points;
      points.reserve(s.mesh->vertices.size());
      for (const Eigen::Vector3f& v : s.mesh->vertices) {
        if (!v.allFinite())
          throw std::invalid_argument(core::format_message(kMake, "a mesh vertex is not finite"));
        points.push_back(v.cast<double>());
      }
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(s.mesh->triangles.size());
      for (const auto& t : s.mesh->triangles) {
        if (std::max({t[0], t[1], t[2]}) >= points.size()) {
          throw std::invalid_argument(
              core::format_message(kMake, "a mesh triangle indexes past the vertices"));
        }
        triangles.emplace_back(t[0], t[1], t[2]);
      }
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
      bvh->addSubModel(points, triangles);
      bvh->endModel();
      g = bvh;
      break;
    }
  }
  g->computeLocalAABB();
  return g;
}

LinkGeometry make_link_geometry(const RobotLink& link) {
  LinkGeometry out;
  for (const CollisionShape& s : link.shapes) {
    ShapeGeometry g;
    g.geometry = make_fcl_geometry(s);
    g.T_link_shape = s.T_link_shape;
    g.kind = s.kind;
    const auto [centre, radius] = bounding_sphere(s);
    g.centre_link = s.T_link_shape * centre;
    g.radius_m = radius;
    out.shapes.push_back(std::move(g));
  }
  if (out.shapes.empty()) return out;
  // A sphere around the shapes' spheres: centred on their bounding box, large enough for each.
  Eigen::Vector3d lo = out.shapes.front().centre_link, hi = lo;
  for (const ShapeGeometry& g : out.shapes) {
    lo = lo.cwiseMin(g.centre_link - Eigen::Vector3d::Constant(g.radius_m));
    hi = hi.cwiseMax(g.centre_link + Eigen::Vector3d::Constant(g.radius_m));
  }
  out.centre_link = 0.5 * (lo + hi);
  for (const ShapeGeometry& g : out.shapes) {
    out.radius_m = std::max(out.radius_m, (g.centre_link - out.centre_link).norm() + g.radius_m);
  }
  return out;
}

std::vector<LinkGeometry> make_link_geometries(const std::vector<RobotLink>& links) {
  std::vector<LinkGeometry> out;
  out.reserve(links.size());
  for (const RobotLink& l : links) out.push_back(make_link_geometry(l));
  return out;
}

bool shapes_collide(const ShapeGeometry& a, const core::Pose& T_base_a, const ShapeGeometry& b,
                    const core::Pose& T_base_b) {
  const double reach = a.radius_m + b.radius_m;
  if ((T_base_a * a.centre_link - T_base_b * b.centre_link).squaredNorm() > reach * reach)
    return false;
  if (a.kind == ShapeKind::sphere && b.kind == ShapeKind::sphere)
    return true;                         // the spheres are exact
  const fcl::CollisionRequestd request;  // one contact, no penetration depth
  fcl::CollisionResultd result;
  fcl::collide(a.geometry.get(), T_base_a * a.T_link_shape, b.geometry.get(),
               T_base_b * b.T_link_shape, request, result);
  return result.isCollision();
}

bool links_collide(const LinkGeometry& a, const core::Pose& T_base_a, const LinkGeometry& b,
                   const core::Pose& T_base_b) {
  if (a.empty() || b.empty()) return false;
  const double reach = a.radius_m + b.radius_m;
  if ((T_base_a * a.centre_link - T_base_b * b.centre_link).squaredNorm() > reach * reach)
    return false;
  for (const ShapeGeometry& sa : a.shapes) {
    for (const ShapeGeometry& sb : b.shapes) {
      if (shapes_collide(sa, T_base_a, sb, T_base_b)) return true;
    }
  }
  return false;
}

}  // namespace wsm::robot
