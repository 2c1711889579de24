// SPDX-License-Identifier: BSD-3-Clause
#include "access/access_views.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::access::detail {

Eigen::Matrix3d camera_axes(const Eigen::Vector3d& d, const Eigen::Matrix3d& R_world_object) {
  const Eigen::Vector3d z = -d;
  int best = 0;
  double best_dot = 2;
  for (int i = 0; i < 3; ++i) {
    const double a = std::abs(R_world_object.col(i).dot(d));
    if (a < best_dot - 1e-9) {
      best_dot = a;
      best = i;
    }
  }
  Eigen::Vector3d x = R_world_object.col(best) - R_world_object.col(best).dot(d) * d;
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Eigen::Matrix3d gripper_roll(double roll_rad) {
  // Quarter turns exactly: the sampled grasps close along image rows or columns, and their
  // footprints must cover exactly the pixels they did before rolls were arbitrary.
  const double quarters = roll_rad / (0.5 * M_PI);
  const long q = std::lround(quarters);
  double c = std::cos(roll_rad), s = std::sin(roll_rad);
  if (std::abs(quarters - static_cast<double>(q)) < 1e-9) {
    const long k = ((q % 4) + 4) % 4;
    c = k == 0 ? 1 : k == 2 ? -1 : 0;
    s = k == 1 ? 1 : k == 3 ? -1 : 0;
  }
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = c;
  R(1, 0) = s;
  R(0, 1) = -s;
  R(1, 1) = c;
  return R;
}

AccessViews::AccessViews(render::Renderer& renderer, const scene::WorkspaceModel& model, std::size_t target_index,
                         const AccessParams& params, AccessResult& result, const char* where)
    : renderer_(renderer), params_(params), uploads_(renderer) {
  const scene::ModelObject& obj = model.objects[target_index];
  T_world_object_ = obj.T_world_object;
  bounds_ = obj.mesh.bounds();
  centre_ = T_world_object_ * (0.5 * (bounds_.min + bounds_.max));
  radius_ = 0.5 * (bounds_.max - bounds_.min).norm();
  const GripperParams& g = params.gripper;

  // --- the locality sphere (seed 000 §3.4) ---------------------------------------------------
  if (model.locality) {
    // The model's radius, centred on the target itself: the views stand on this sphere and the
    // access poses are where the lines leave it (a model's sphere may be centred on a point
    // given near the target, e.g. `wsm model --target`).
    model.locality->validate(where);
    result.locality = {centre_, model.locality->radius_m};
  } else {
    std::vector<Eigen::Vector3f> points;
    for (std::size_t i = 0; i < model.objects.size(); ++i) {
      if (i != target_index) sample_surface(model.objects[i].mesh, model.objects[i].T_world_object, 0.01, points);
    }
    if (model.obstacles) {
      const double r = params.locality.max_radius_m;
      const Eigen::AlignedBox3d box(centre_ - Eigen::Vector3d::Constant(r), centre_ + Eigen::Vector3d::Constant(r));
      for (const octree::Cell& c : model.obstacles->cells_in_box(box, octree::CellState::occupied)) {
        points.push_back(c.centre.cast<float>());
      }
    }
    octree::LocalityParams lp = params.locality;
    lp.target_radius_m = std::max(lp.target_radius_m, radius_);
    lp.min_radius_m = std::max(lp.min_radius_m, std::min(lp.max_radius_m, radius_ + 0.1));
    result.locality = octree::estimate_locality_sphere(centre_, points, lp);
  }
  // The sphere must hold the target with room for the hand's approach.
  const double R = std::max(result.locality.radius_m, radius_ + g.finger_length_m + 0.02);
  result.locality.radius_m = R;
  sphere_ = result.locality;

  // --- image geometry shared by all directions --------------------------------------------------
  const double hand_half = std::max({0.5 * g.max_opening_m + g.finger_thickness_m, 0.5 * g.palm_width_m,
                                     0.5 * g.wrist_size_m * std::sqrt(2.0)});
  const double half_extent = radius_ + hand_half + 0.01;
  dv_.pixel = std::max(params.pixel_m, 2 * half_extent / params.max_image_px);
  dv_.size = 2 * static_cast<int>(std::ceil(half_extent / dv_.pixel));
  hand_length_ = g.finger_length_m + g.palm_depth_m + g.wrist_length_m;
  ortho_.width = ortho_.height = dv_.size;
  ortho_.width_m = ortho_.height_m = dv_.size * dv_.pixel;
  ortho_.near_m = 0;
  ortho_.far_m = R + radius_ + hand_length_ + 0.05;
  dv_.view.camera = ortho_;

  // --- the environment, uploaded once ---------------------------------------------------------
  // Planes (as slabs) and the other objects' models, merged into one world-frame mesh: one
  // draw per view (llvmpipe pays about 0.1 ms per draw call, more than for its triangles).
  core::Mesh statics;
  for (const scene::ModelPlane& p : model.planes) {
    core::append_mesh(statics, scene::plane_slab(p.plane, params.plane_thickness_m, centre_, 2 * R));
    supports_.push_back(&p.plane);
  }
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    if (i == target_index) continue;
    const scene::ModelObject& o = model.objects[i];
    if (o.mesh.triangles.empty()) continue;
    o.mesh.check_consistent(where);
    if (!o.T_world_object.matrix().allFinite()) {
      throw std::invalid_argument(core::format_message(where, "object '", o.name, "' pose is not finite"));
    }
    core::Mesh placed;
    placed.triangles = o.mesh.triangles;
    placed.vertices.reserve(o.mesh.vertices.size());
    const Eigen::Isometry3f T = o.T_world_object.cast<float>();
    for (const Eigen::Vector3f& v : o.mesh.vertices) placed.vertices.push_back(T * v);
    core::append_mesh(statics, placed);
  }
  if (!statics.triangles.empty()) env_.push_back({uploads_.add(statics), core::Pose::Identity(), 1});
  if (model.obstacles) {
    const scene::ObstacleCellFilter filter = scene::ObstacleCellFilter::around_target(
        bounds_, T_world_object_, result.locality, params.unknown_is_obstacle, params.target_margin_m,
        params.target_unknown_margin_m);
    // Grown by half a pixel's diagonal: the boundary offset without drawing the cells' edges.
    cell_faces_ = octree_obstacle_faces(*model.obstacles, filter, params.line_pass ? dv_.pixel * std::sqrt(0.5) : 0.0,
                                        result.obstacle_cells);
  }
  // Geometry only: the visibility renders need no texture (uploading one costs milliseconds).
  core::Mesh target_shape;
  target_shape.vertices = obj.mesh.vertices;
  target_shape.triangles = obj.mesh.triangles;
  target_instance_ = {uploads_.add(target_shape), T_world_object_, 10};
}

void AccessViews::render(const Eigen::Matrix3d& R_wc, DirectionResult& dr) {
  const Eigen::Vector3d& d = dr.direction_world;
  const double R = sphere_.radius_m;
  dv_.view.T_world_camera = core::Pose::Identity();
  dv_.view.T_world_camera.linear() = R_wc;
  dv_.view.T_world_camera.translation() = centre_ + d * R;
  const core::Pose& T_wc = dv_.view.T_world_camera;
  const render::VisibilityParams vis{params_.line_pass};

  // Seed 000 §4.1: the environment once, then the target alone (m) and against it (n).
  // The obstacle cells in this view's column only: one small mesh per direction.
  std::vector<render::Instance> env_here = env_;
  const core::Pose T_cw = T_wc.inverse();
  std::optional<render::MeshId> column;
  if (!cell_faces_.empty()) {
    // Nothing beyond the target's far side can hide it or meet the fingers (they reach no
    // farther than its back), so the column ends there.
    const double column_far = R + radius_ + params_.clearance_m;
    const core::Mesh m = faces_in_view(cell_faces_, T_cw, 0.5 * ortho_.width_m, column_far);
    if (!m.triangles.empty()) {
      column = uploads_.add(m);
      env_here.push_back({*column, core::Pose::Identity(), 3, false});
    }
  }
  // One render: the environment's nearest surface, the target's nearest and farthest.
  const render::DepthGroup groups[] = {
      {env_here, false}, {{&target_instance_, 1}, false}, {{&target_instance_, 1}, true}};
  renderer_.render_depth_groups(dv_.view, groups, depth_, vis);
  if (column) uploads_.remove(*column);
  // A slab the view's near plane cuts (a table reaching past the sphere, seen from the side)
  // shows no face there: rasterization draws surfaces, not insides. Rays that start inside
  // one are blocked from the start.
  block_rays_inside_slabs(depth_[0], T_wc, dv_.pixel, supports_, params_.plane_thickness_m);
  const int N = dv_.size;
  // The line pass draws an edge that runs along the view (a box's vertical edge seen from above)
  // as a sub-pixel line whose depth is extrapolated past its ends: one or two silhouette corners
  // per view come out with a near depth in front of the target's bounding sphere (on the sim's
  // cereal box -0.05 to -0.11 m, in front of the near plane), where none of its surface can
  // be. Their far depth is a real surface's.
  const auto nearest = static_cast<float>(R - radius_ - 1e-4);
  std::vector<float>& near_data = depth_[1].data;
  for (std::size_t i = 0; i < near_data.size(); ++i) {
    if (std::isfinite(near_data[i]) && near_data[i] < nearest) near_data[i] = depth_[2].data[i];
  }
  const core::ImageF32 &env_near = depth_[0], &tgt_near = depth_[1];
  dr.target_px = dr.visible_px = 0;
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      const float tn = tgt_near.at(u, v);
      if (!std::isfinite(tn)) continue;
      const Eigen::Vector3d pw = T_wc * dv_.camera_point(u + 0.5, v + 0.5, tn);
      const bool contact = std::any_of(supports_.begin(), supports_.end(), [&](const core::Plane* pl) {
        return std::abs(pl->signed_distance(pw)) <= params_.contact_tolerance_m;
      });
      if (contact) continue;
      ++dr.target_px;
      if (!(finite_or_inf(env_near.at(u, v)) < tn)) ++dr.visible_px;
    }
  }
  dr.accessible = dr.target_px > 0 && dr.visible_px == dr.target_px;
}

const Footprint& AccessViews::footprint(double roll_rad, double opening) {
  const std::pair<long, long> key{std::lround(roll_rad * 1e6), std::lround(opening * 1e5)};
  auto it = footprints_.find(key);
  if (it != footprints_.end()) return it->second;
  const core::Mesh hand = params_.gripper_mesh ? *params_.gripper_mesh : parallel_jaw_mesh(params_.gripper, opening);
  const render::MeshId id = uploads_.add(hand);
  const double ref = hand_length_ + 0.02;  // the whole hand in front of the near plane
  core::Pose T_camera_gripper = core::Pose::Identity();
  T_camera_gripper.linear() = gripper_roll(roll_rad);
  T_camera_gripper.translation() = Eigen::Vector3d(0, 0, ref);
  render::View v = dv_.view;
  v.T_world_camera = core::Pose::Identity();
  const render::Instance inst{id, T_camera_gripper, 1};
  const render::DepthGroup hand_group{{&inst, 1}, true};
  const core::ImageF32 far_depth =
      renderer_.render_depth_groups(v, {&hand_group, 1}, render::VisibilityParams{params_.line_pass}).front();
  uploads_.remove(id);
  Footprint f;
  const int half = dv_.size / 2;
  for (int vv = 0; vv < dv_.size; ++vv) {
    for (int uu = 0; uu < dv_.size; ++uu) {
      const float far = far_depth.at(uu, vv);
      if (std::isfinite(far)) f.px.push_back({uu - half, vv - half, static_cast<float>(far - ref)});
    }
  }
  return footprints_.emplace(key, std::move(f)).first->second;
}

double AccessViews::direction_quality(const Eigen::Vector3d& d, double quality) const {
  double ad = quality;
  if (params_.robot_base) {
    const Eigen::Vector3d to_base = *params_.robot_base - centre_;
    const double nb = to_base.norm();
    if (nb > 1e-9) ad *= 0.5 * (1 + d.dot(to_base / nb));
  }
  return std::clamp(ad, 0.0, 1.0);
}

void AccessViews::set_line_ends(GraspCandidate& c, const Eigen::Vector3d& d) const {
  // Where the straight line through the grasp along d leaves the sphere.
  const double R = sphere_.radius_m;
  const Eigen::Vector3d r = c.T_world_grasp.translation() - sphere_.centre;
  const double bq = r.dot(d), cq = r.squaredNorm() - R * R;
  const double s_exit = -bq + std::sqrt(std::max(0.0, bq * bq - cq));
  c.T_world_access = c.T_world_grasp;
  c.T_world_access.translation() += s_exit * d;
  c.T_world_removal = c.T_world_access;
}

}  // namespace wsm::access::detail
