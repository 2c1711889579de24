// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/access/accessibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "access/environment.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::access {

namespace {

using Clock = std::chrono::steady_clock;
constexpr float kInf = std::numeric_limits<float>::infinity();

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One gripper footprint in the orthographic image: every pixel the gripper covers, relative to
// the pixel corner under its origin, with how far its deepest surface lies ahead of the origin
// (≤ 0: the fingertips are the origin, the rest of the hand trails behind them).
struct Footprint {
  struct Px {
    int du, dv;
    float lead;  // far depth − origin depth
  };
  std::vector<Px> px;
};

// The square orthographic view of one direction, and the geometry to go between its pixels and
// the world. Pixel (u, v) has its centre at camera x = (u + 0.5 − W/2)·pixel, y likewise; the
// image is even-sized, so integer shifts of a pixel-corner position are exact.
struct DirectionView {
  render::View view;
  int size = 0;
  double pixel = 0;
  [[nodiscard]] Eigen::Vector3d camera_point(double u_corner, double v_corner, double depth) const {
    return {(u_corner - 0.5 * size) * pixel, (v_corner - 0.5 * size) * pixel, depth};
  }
};

// The camera axes of a direction: z along the view (−d), x along the target's own axis that
// is most orthogonal to d, so that a box's faces line up with the pixel grid and its closing
// axes are the image's rows and columns.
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

// The gripper's axes in the camera frame for closing axis `k` (0: along image y, 1: along
// image x); the approach is the view direction in both.
Eigen::Matrix3d gripper_in_camera(int k) {
  Eigen::Matrix3d R;
  if (k == 0) {
    R.setIdentity();
  } else {  // y_g = x_c, z_g = z_c, x_g = y_g × z_g = −y_c
    R.col(0) = -Eigen::Vector3d::UnitY();
    R.col(1) = Eigen::Vector3d::UnitX();
    R.col(2) = Eigen::Vector3d::UnitZ();
  }
  return R;
}

float finite_or_inf(float v) { return std::isfinite(v) ? v : kInf; }

struct Target {
  core::Pose T_world_object;
  core::Bounds3 bounds;  // object frame
  Eigen::Vector3d centre_world;
  double radius = 0;
};

}  // namespace

void AccessParams::validate(const char* where) const {
  gripper.validate(where);
  core::require_finite_positive(where, "pixel_m", pixel_m);
  if (max_image_px < 16 || max_image_px > 4096) {
    throw std::invalid_argument(core::format_message(where, "max_image_px=", max_image_px, " must be in [16, 4096]"));
  }
  if (samples_per_axis < 1 || samples_per_axis > 1000) {
    throw std::invalid_argument(core::format_message(where, "samples_per_axis=", samples_per_axis,
                                                     " must be in [1, 1000]"));
  }
  core::require_finite_nonnegative(where, "clearance_m", clearance_m);
  if (clearance_m >= gripper.finger_length_m) {
    throw std::invalid_argument(core::format_message(where, "clearance_m=", clearance_m,
                                                     " must be below finger_length_m=", gripper.finger_length_m));
  }
  core::require_finite_nonnegative(where, "contact_tolerance_m", contact_tolerance_m);
  core::require_finite_nonnegative(where, "min_overlap_m", min_overlap_m);
  core::require_finite_positive(where, "plane_thickness_m", plane_thickness_m);
  core::require_finite_nonnegative(where, "target_margin_m", target_margin_m);
  core::require_finite_nonnegative(where, "target_unknown_margin_m", target_unknown_margin_m);
  core::require_finite_nonnegative(where, "k_o", k_o);
  core::require_finite_nonnegative(where, "k_d", k_d);
  if (robot_base && !robot_base->allFinite()) {
    throw std::invalid_argument(core::format_message(where, "robot_base is not finite"));
  }
  if (gripper_mesh && (gripper_mesh->vertices.empty() || gripper_mesh->triangles.empty())) {
    throw std::invalid_argument(core::format_message(where, "gripper_mesh has no triangles"));
  }
}

AccessResult analyze_access(render::Renderer& renderer, const scene::WorkspaceModel& model, std::size_t target_index,
                            const AccessParams& params) {
  constexpr const char* kWhere = "wsm::access::analyze_access";
  const auto t_start = Clock::now();
  params.validate(kWhere);
  if (target_index >= model.objects.size()) {
    throw std::invalid_argument(core::format_message(kWhere, "target_index=", target_index, " is out of range (",
                                                     model.objects.size(), " objects)"));
  }
  const scene::ModelObject& obj = model.objects[target_index];
  if (obj.mesh.vertices.empty() || obj.mesh.triangles.empty()) {
    throw std::invalid_argument(core::format_message(kWhere, "target '", obj.name, "' has an empty mesh"));
  }
  obj.mesh.check_consistent(kWhere);
  if (!obj.T_world_object.matrix().allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "target '", obj.name, "' pose is not finite"));
  }

  Target target;
  target.T_world_object = obj.T_world_object;
  target.bounds = obj.mesh.bounds();
  target.centre_world = obj.T_world_object * (0.5 * (target.bounds.min + target.bounds.max));
  target.radius = 0.5 * (target.bounds.max - target.bounds.min).norm();
  const GripperParams& g = params.gripper;

  AccessResult result;
  detail::Uploads uploads(renderer);

  // --- the locality sphere (seed 000 §3.4) ---------------------------------------------------
  if (model.locality) {
    // The model's radius, centred on the target itself: the views stand on this sphere and the
    // access poses are where the lines leave it (a model's sphere may be centred on a point
    // given near the target, e.g. `wsm model --target`).
    model.locality->validate(kWhere);
    result.locality = {target.centre_world, model.locality->radius_m};
  } else {
    std::vector<Eigen::Vector3f> points;
    for (std::size_t i = 0; i < model.objects.size(); ++i) {
      if (i != target_index) detail::sample_surface(model.objects[i].mesh, model.objects[i].T_world_object, 0.01, points);
    }
    if (model.obstacles) {
      const double r = params.locality.max_radius_m;
      const Eigen::AlignedBox3d box(target.centre_world - Eigen::Vector3d::Constant(r),
                                    target.centre_world + Eigen::Vector3d::Constant(r));
      for (const octree::Cell& c : model.obstacles->cells_in_box(box, octree::CellState::occupied)) {
        points.push_back(c.centre.cast<float>());
      }
    }
    octree::LocalityParams lp = params.locality;
    lp.target_radius_m = std::max(lp.target_radius_m, target.radius);
    lp.min_radius_m = std::max(lp.min_radius_m, std::min(lp.max_radius_m, target.radius + 0.1));
    result.locality = octree::estimate_locality_sphere(target.centre_world, points, lp);
  }
  // The sphere must hold the target with room for the hand's approach.
  const double R = std::max(result.locality.radius_m, target.radius + g.finger_length_m + 0.02);
  result.locality.radius_m = R;

  // --- image geometry shared by all directions --------------------------------------------------
  const double hand_half = std::max({0.5 * g.max_opening_m + g.finger_thickness_m, 0.5 * g.palm_width_m,
                                     0.5 * g.wrist_size_m * std::sqrt(2.0)});
  const double half_extent = target.radius + hand_half + 0.01;
  DirectionView dv;
  dv.pixel = std::max(params.pixel_m, 2 * half_extent / params.max_image_px);
  dv.size = 2 * static_cast<int>(std::ceil(half_extent / dv.pixel));
  const double hand_length = g.finger_length_m + g.palm_depth_m + g.wrist_length_m;
  render::OrthographicCamera ortho;
  ortho.width = ortho.height = dv.size;
  ortho.width_m = ortho.height_m = dv.size * dv.pixel;
  ortho.near_m = 0;
  ortho.far_m = R + target.radius + hand_length + 0.05;
  dv.view.camera = ortho;
  const render::VisibilityParams vis{params.line_pass};
  // --- the environment, uploaded once ---------------------------------------------------------
  // Planes (as slabs) and the other objects' models, merged into one world-frame mesh: one
  // draw per view (llvmpipe pays about 0.1 ms per draw call, more than for its triangles).
  std::vector<const core::Plane*> supports;
  core::Mesh statics;
  for (const scene::ModelPlane& p : model.planes) {
    core::append_mesh(statics, scene::plane_slab(p.plane, params.plane_thickness_m, target.centre_world, 2 * R));
    supports.push_back(&p.plane);
  }
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    if (i == target_index) continue;
    const scene::ModelObject& o = model.objects[i];
    if (o.mesh.triangles.empty()) continue;
    o.mesh.check_consistent(kWhere);
    if (!o.T_world_object.matrix().allFinite()) {
      throw std::invalid_argument(core::format_message(kWhere, "object '", o.name, "' pose is not finite"));
    }
    core::Mesh placed;
    placed.triangles = o.mesh.triangles;
    placed.vertices.reserve(o.mesh.vertices.size());
    const Eigen::Isometry3f T = o.T_world_object.cast<float>();
    for (const Eigen::Vector3f& v : o.mesh.vertices) placed.vertices.push_back(T * v);
    core::append_mesh(statics, placed);
  }
  std::vector<render::Instance> env;
  if (!statics.triangles.empty()) env.push_back({uploads.add(statics), core::Pose::Identity(), 1});
  std::vector<detail::Quad> cell_faces;
  if (model.obstacles) {
    const scene::ObstacleCellFilter filter = scene::ObstacleCellFilter::around_target(
        target.bounds, target.T_world_object, result.locality, params.unknown_is_obstacle, params.target_margin_m,
        params.target_unknown_margin_m);
    // Grown by half a pixel's diagonal: the boundary offset without drawing the cells' edges.
    cell_faces = detail::octree_obstacle_faces(*model.obstacles, filter, params.line_pass ? dv.pixel * std::sqrt(0.5) : 0.0,
                                               result.obstacle_cells);
  }
  // Geometry only: the visibility renders need no texture (uploading one costs milliseconds).
  core::Mesh target_shape;
  target_shape.vertices = obj.mesh.vertices;
  target_shape.triangles = obj.mesh.triangles;
  const render::Instance target_instance{uploads.add(target_shape), target.T_world_object, 10};

  result.timing.prepare_ms = ms_since(t_start);

  // Gripper footprints per (closing axis, opening), rendered once and shifted to every sample.
  std::map<std::pair<int, long>, Footprint> footprints;
  auto footprint = [&](int k, double opening) -> const Footprint& {
    const long key = std::lround(opening * 1e5);
    auto it = footprints.find({k, key});
    if (it != footprints.end()) return it->second;
    const core::Mesh hand = params.gripper_mesh ? *params.gripper_mesh : parallel_jaw_mesh(g, opening);
    const render::MeshId id = uploads.add(hand);
    const double ref = hand_length + 0.02;  // the whole hand in front of the near plane
    core::Pose T_camera_gripper = core::Pose::Identity();
    T_camera_gripper.linear() = gripper_in_camera(k);
    T_camera_gripper.translation() = Eigen::Vector3d(0, 0, ref);
    render::View v = dv.view;
    v.T_world_camera = core::Pose::Identity();
    const render::Instance inst{id, T_camera_gripper, 1};
    const render::DepthGroup hand_group{{&inst, 1}, true};
    const core::ImageF32 far_depth = renderer.render_depth_groups(v, {&hand_group, 1}, vis).front();
    Footprint f;
    const int half = dv.size / 2;
    for (int vv = 0; vv < dv.size; ++vv) {
      for (int uu = 0; uu < dv.size; ++uu) {
        const float far = far_depth.at(uu, vv);
        if (std::isfinite(far)) f.px.push_back({uu - half, vv - half, static_cast<float>(far - ref)});
      }
    }
    return footprints.emplace(std::make_pair(k, key), std::move(f)).first->second;
  };

  const Eigen::Matrix3d R_wo = target.T_world_object.linear();
  std::vector<recognize::AccessDirection> directions = obj.access;
  if (directions.empty()) directions = recognize::default_access_directions(target.bounds, g.max_opening_m);
  const auto t_dirs = Clock::now();
  std::vector<core::ImageF32> depth;  // per direction: environment near, target near, target far
  std::vector<float> obstacle;        // per direction: what the gripper must pass, per pixel
  const int N = dv.size;
  for (std::size_t di = 0; di < directions.size(); ++di) {
    const auto t_dir = Clock::now();
    DirectionResult dr;
    dr.direction_object = directions[di].direction;
    dr.quality = directions[di].quality;
    if (!dr.direction_object.allFinite() || dr.direction_object.norm() < 1e-9) {
      throw std::invalid_argument(core::format_message(kWhere, "accessible direction ", di, " of '", obj.name,
                                                       "' is zero or not finite"));
    }
    const Eigen::Vector3d d = (R_wo * dr.direction_object).normalized();
    dr.direction_world = d;
    const Eigen::Matrix3d R_wc = camera_axes(d, R_wo);
    dv.view.T_world_camera = core::Pose::Identity();
    dv.view.T_world_camera.linear() = R_wc;
    dv.view.T_world_camera.translation() = target.centre_world + d * R;
    const core::Pose& T_wc = dv.view.T_world_camera;

    // Seed 000 §4.1: the environment once, then the target alone (m) and against it (n).
    // The obstacle cells in this view's column only: one small mesh per direction.
    std::vector<render::Instance> env_here = env;
    const core::Pose T_cw = T_wc.inverse();
    std::optional<render::MeshId> column;
    if (!cell_faces.empty()) {
      // Nothing beyond the target's far side can hide it or meet the fingers (they reach no
      // farther than its back), so the column ends there.
      const double column_far = R + target.radius + params.clearance_m;
      const core::Mesh m = detail::faces_in_view(cell_faces, T_cw, 0.5 * ortho.width_m, column_far);
      if (!m.triangles.empty()) {
        column = uploads.add(m);
        env_here.push_back({*column, core::Pose::Identity(), 3, false});
      }
    }
    // One render: the environment's nearest surface, the target's nearest and farthest.
    const render::DepthGroup groups[] = {{env_here, false}, {{&target_instance, 1}, false}, {{&target_instance, 1}, true}};
    renderer.render_depth_groups(dv.view, groups, depth, vis);
    if (column) uploads.remove(*column);
    // A slab the view's near plane cuts (a table reaching past the sphere, seen from the side)
    // shows no face there: rasterization draws surfaces, not insides. Rays that start inside
    // one are blocked from the start.
    detail::block_rays_inside_slabs(depth[0], T_wc, dv.pixel, supports, params.plane_thickness_m);
    const core::ImageF32 &env_near = depth[0], &tgt_near = depth[1], &tgt_far = depth[2];
    for (int v = 0; v < N; ++v) {
      for (int u = 0; u < N; ++u) {
        const float tn = tgt_near.at(u, v);
        if (!std::isfinite(tn)) continue;
        const Eigen::Vector3d pw = T_wc * dv.camera_point(u + 0.5, v + 0.5, tn);
        const bool contact = std::any_of(supports.begin(), supports.end(), [&](const core::Plane* pl) {
          return std::abs(pl->signed_distance(pw)) <= params.contact_tolerance_m;
        });
        if (contact) continue;
        ++dr.target_px;
        if (!(finite_or_inf(env_near.at(u, v)) < tn)) ++dr.visible_px;
      }
    }
    dr.accessible = dr.target_px > 0 && dr.visible_px == dr.target_px;

    if (dr.accessible || params.database_grasps) {
      // What the gripper must pass: the environment and the target itself (the palm stops at
      // the target's face; fingers too narrow for it would hit it). The baseline looks at the
      // target alone.
      obstacle.resize(static_cast<std::size_t>(N) * static_cast<std::size_t>(N));
      for (int v = 0; v < N; ++v) {
        for (int u = 0; u < N; ++u) {
          obstacle[static_cast<std::size_t>(v) * static_cast<std::size_t>(N) + static_cast<std::size_t>(u)] =
              params.database_grasps ? finite_or_inf(tgt_near.at(u, v))
                                     : std::min(finite_or_inf(env_near.at(u, v)), finite_or_inf(tgt_near.at(u, v)));
        }
      }
      for (int k = 0; k < 2; ++k) {
        // Image axes: a runs across the fingers (x_g), b along the closing axis (y_g).
        // k = 0: a = u, b = v; k = 1: a = −v, b = u.
        auto pixel_of = [&](int a, int b) { return k == 0 ? std::pair{a, b} : std::pair{b, -a - 1}; };
        // The target's pixels in (a, b): a-range of the silhouette.
        int a_lo = N, a_hi = -N;
        for (int v = 0; v < N; ++v) {
          for (int u = 0; u < N; ++u) {
            if (!std::isfinite(tgt_near.at(u, v))) continue;
            const int a = k == 0 ? u : -v - 1;
            a_lo = std::min(a_lo, a);
            a_hi = std::max(a_hi, a);
          }
        }
        if (a_lo > a_hi) continue;
        const int band = std::max(0, static_cast<int>(std::floor(0.5 * g.finger_width_m / dv.pixel)));
        struct Sample {
          int a, b_corner2;  // b_corner2: twice the pixel-corner coordinate of the jaws' midline
          double width, front, back;
        };
        std::vector<Sample> samples;
        const int K = params.samples_per_axis;
        for (int i = 0; i < K; ++i) {
          const int a0 = a_lo + static_cast<int>(std::floor((i + 0.5) * (a_hi - a_lo + 1) / K));
          int b_lo = N, b_hi = -N;
          float front = kInf, back = -kInf;
          for (int a = a0 - band; a <= a0 + band; ++a) {
            for (int b = -N; b < N; ++b) {
              const auto [u, v] = pixel_of(a, b);
              if (u < 0 || v < 0 || u >= N || v >= N) continue;
              const float tn = tgt_near.at(u, v);
              if (!std::isfinite(tn)) continue;
              b_lo = std::min(b_lo, b);
              b_hi = std::max(b_hi, b);
              front = std::min(front, tn);
              back = std::max(back, tgt_far.at(u, v));
            }
          }
          if (b_lo > b_hi) continue;
          const double width = (b_hi - b_lo + 1) * dv.pixel;
          // The jaws open by the clearance each side where the stroke allows, by at least a pixel.
          if (width + 2 * dv.pixel > g.max_opening_m) continue;
          samples.push_back({a0, b_lo + b_hi + 1, width, front, back});
        }
        if (samples.empty()) continue;
        double opening = 0;
        for (const Sample& s : samples) opening = std::max(opening, s.width + 2 * params.clearance_m);
        opening = std::min(opening, g.max_opening_m);
        const Footprint& fp = footprint(k, opening);
        const Eigen::Matrix3d R_cg = gripper_in_camera(k);
        for (const Sample& s : samples) {
          // The jaws' midline on a pixel corner (footprints shift by whole pixels only).
          const int b_shift = s.b_corner2 / 2;
          // The gripper origin's pixel corner in (u, v): a at the band's centre pixel corner.
          const auto [su, sv] = k == 0 ? std::pair{s.a, b_shift} : std::pair{b_shift, -s.a};
          // The palm stops a clearance short of the face; thin objects end before the fingertips do.
          const double reach = std::min(g.finger_length_m - params.clearance_m, static_cast<double>(s.back - s.front));
          const double full = s.front + reach;  // fingertip depth at the full grasp
          double limit = std::numeric_limits<double>::infinity();
          std::uint64_t free_at_full = 0;
          for (const Footprint::Px& p : fp.px) {
            const int u = su + p.du, v = sv + p.dv;
            double room = std::numeric_limits<double>::infinity();
            if (u >= 0 && v >= 0 && u < N && v < N) {
              room = obstacle[static_cast<std::size_t>(v) * static_cast<std::size_t>(N) + static_cast<std::size_t>(u)] -
                     p.lead - params.clearance_m;
            }
            limit = std::min(limit, room);
            if (room >= full) ++free_at_full;
          }
          const double tip = std::min(limit, full);
          const double overlap = tip - s.front;
          if (!(overlap >= params.min_overlap_m) || reach <= 0) continue;
          GraspCandidate c;
          c.direction = static_cast<int>(di);
          c.overlap_m = overlap;
          c.go = std::clamp(overlap / reach, 0.0, 1.0);
          double ad = dr.quality;
          if (params.robot_base) {
            Eigen::Vector3d to_base = *params.robot_base - target.centre_world;
            const double nb = to_base.norm();
            if (nb > 1e-9) ad *= 0.5 * (1 + d.dot(to_base / nb));
          }
          c.ad = std::clamp(ad, 0.0, 1.0);
          c.score = params.k_o * c.go + params.k_d * c.ad;
          c.opening_m = opening;
          c.gripper_px = fp.px.size();
          c.gripper_visible_px = free_at_full;
          c.shortfall_m = std::max(0.0, full - tip);
          core::Pose T_cg = core::Pose::Identity();
          T_cg.linear() = R_cg;
          T_cg.translation() = dv.camera_point(su, sv, tip);
          c.T_world_grasp = T_wc * T_cg;
          // Where the straight line through the grasp along d leaves the sphere.
          const Eigen::Vector3d r = c.T_world_grasp.translation() - result.locality.centre;
          const double bq = r.dot(d), cq = r.squaredNorm() - R * R;
          const double s_exit = -bq + std::sqrt(std::max(0.0, bq * bq - cq));
          c.T_world_access = c.T_world_grasp;
          c.T_world_access.translation() += s_exit * d;
          c.T_world_removal = c.T_world_access;
          result.grasps.push_back(c);
          ++dr.grasps;
        }
      }
    }
    dr.time_ms = ms_since(t_dir);
    result.directions.push_back(dr);
  }
  result.timing.directions_ms = ms_since(t_dirs);
  if (!params.database_grasps) {
    std::stable_sort(result.grasps.begin(), result.grasps.end(),
                     [](const GraspCandidate& a, const GraspCandidate& b) { return a.score > b.score; });
  }
  if (result.grasps.empty()) {
    const bool any = std::any_of(result.directions.begin(), result.directions.end(),
                                 [](const DirectionResult& r) { return r.accessible; });
    result.status = {core::StatusCode::not_found,
                     directions.empty() ? "the target has no accessible direction: it is wider than the jaws' "
                                          "opening across every side"
                     : any ? "the target is visible along some direction but no gripper sample reaches it"
                           : "the target is not fully visible along any accessible direction"};
  }
  result.timing.total_ms = ms_since(t_start);
  return result;
}

}  // namespace wsm::access
