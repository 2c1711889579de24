// SPDX-License-Identifier: BSD-3-Clause
// A database entry from a textured model: render many views, SIFT in each, back-project with
// the rendered depth into the object frame (seed 002 §IV-A's 3D SIFT model), merge.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/format.h"
#include "wsm/core/organized_normals.h"
#include "wsm/recognize/object_database.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/render/renderer.h"

namespace wsm::recognize {

namespace {

void check(const core::Mesh& mesh, const BuildParams& p) {
  constexpr const char* where = "wsm::recognize::build_object_entry";
  if (mesh.empty() || mesh.triangles.empty()) throw std::invalid_argument(core::format_message(where, "the mesh is empty"));
  mesh.check_consistent(where);
  bool distances_ok = !p.distances_m.empty() && p.distances_m.size() <= 8;
  for (const double d : p.distances_m) distances_ok = distances_ok && d > 0 && std::isfinite(d);
  if (p.views < 1 || p.views > 5000 || !distances_ok || !(p.focal_px > 10) || !(p.merge_distance_m >= 0) ||
      !(p.merge_descriptor_distance >= 0) || !(p.gripper_max_opening_m > 0) ||
      !(p.min_elevation_rad >= -std::numbers::pi / 2 && p.min_elevation_rad < std::numbers::pi / 2)) {
    throw std::invalid_argument(core::format_message(where, "bad parameters: views=", p.views, " (1..5000), ",
                                                     p.distances_m.size(), " distances (1..8, each > 0), focal_px=", p.focal_px,
                                                     ", min_elevation_rad in [-pi/2, pi/2)"));
  }
}

// Directions on the part of the sphere above min_elevation: a Fibonacci spiral in z (even area).
std::vector<Eigen::Vector3d> view_directions(int n, double min_elevation) {
  std::vector<Eigen::Vector3d> dirs;
  const double z_lo = std::sin(min_elevation), golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (1.0 - z_lo) * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z)), a = golden * i;
    dirs.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return dirs;
}

// Merges features of several views: one per (3D point, appearance). Grid of merge_distance cells.
class FeatureMerger {
 public:
  FeatureMerger(double cell, double descriptor_distance)
      : cell_(std::max(cell, 1e-4)), radius2_(static_cast<float>(cell * cell)), desc2_(descriptor_distance * descriptor_distance) {}

  void add(const features::KeypointSet& view, std::size_t i, ObjectEntry& e) {
    const Eigen::Vector3f& x = view.keypoints[i].position;
    const Eigen::Vector3i c = (x.cast<double>() / cell_).array().floor().cast<int>();
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = grid_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid_.end()) continue;
          for (const std::uint32_t j : it->second) {
            if ((e.features.keypoints[j].position - x).squaredNorm() <= radius2_ &&
                features::descriptor_distance2(e.features.descriptor(j), view.descriptor(i)) <= desc2_) {
              ++e.feature_views[j];
              return;
            }
          }
        }
      }
    }
    grid_[key(c)].push_back(static_cast<std::uint32_t>(e.features.size()));
    e.features.push_back(view, i);
    e.feature_views.push_back(1);
  }

 private:
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x() & 0x1fffff) << 42) | (static_cast<std::int64_t>(c.y() & 0x1fffff) << 21) |
           static_cast<std::int64_t>(c.z() & 0x1fffff);
  }
  double cell_;
  float radius2_;
  double desc2_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid_;
};

// One default access candidate: the direction, the closing axis across it, the width the jaws
// must span and the grasp height.
struct AccessCandidate {
  Eigen::Vector3d dir, closing;
  double width, height;
};

// Seed 000 Fig. 11: a small parallel-jaw gripper reaches a box along ±x or ±y of its frame when
// the width across (the other horizontal extent) fits its opening, and from the top when the
// narrower horizontal extent fits. Quality: the share of the opening left free.
std::vector<AccessCandidate> access_candidates(const core::Bounds3& b) {
  const Eigen::Vector3d lo = b.min, hi = b.max;
  const Eigen::Vector3d ext = hi - lo;
  const double side_h = lo.z() + 0.5 * ext.z();
  const bool x_narrow = ext.x() <= ext.y();
  return {{{1, 0, 0}, {0, 1, 0}, ext.y(), side_h},
          {{-1, 0, 0}, {0, 1, 0}, ext.y(), side_h},
          {{0, 1, 0}, {1, 0, 0}, ext.x(), side_h},
          {{0, -1, 0}, {1, 0, 0}, ext.x(), side_h},
          {{0, 0, 1}, x_narrow ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0), std::min(ext.x(), ext.y()),
           hi.z() - std::min(0.03, ext.z() / 3)}};
}

double access_quality(double width, double opening) { return std::clamp(1.0 - width / opening, 0.05, 1.0); }

void default_access(ObjectEntry& e, const core::Bounds3& b, double opening) {
  const Eigen::Vector3d mid = 0.5 * (b.min + b.max);
  for (const AccessCandidate& c : access_candidates(b)) {
    if (c.width > opening) continue;
    const double q = access_quality(c.width, opening);
    e.access.push_back({c.dir, q});
    core::Pose T = core::Pose::Identity();
    const Eigen::Vector3d z = -c.dir, y = c.closing.normalized();
    T.linear().col(0) = y.cross(z);
    T.linear().col(1) = y;
    T.linear().col(2) = z;
    T.translation() = Eigen::Vector3d(mid.x(), mid.y(), c.height);
    Grasp g;
    g.T_object_gripper = T;
    g.width_m = c.width;
    g.quality = q;
    e.grasps.push_back(std::move(g));
  }
}

}  // namespace

std::vector<AccessDirection> default_access_directions(const core::Bounds3& bounds, double gripper_max_opening_m) {
  if (!bounds.valid || !bounds.min.allFinite() || !bounds.max.allFinite()) {
    throw std::invalid_argument("[wsm::recognize::default_access_directions] bounds are empty or not finite");
  }
  if (!(std::isfinite(gripper_max_opening_m) && gripper_max_opening_m > 0)) {
    throw std::invalid_argument(core::format_message("wsm::recognize::default_access_directions",
                                                     "gripper_max_opening_m=", gripper_max_opening_m,
                                                     " must be finite and > 0"));
  }
  std::vector<AccessDirection> out;
  for (const AccessCandidate& c : access_candidates(bounds)) {
    if (c.width <= gripper_max_opening_m) out.push_back({c.dir, access_quality(c.width, gripper_max_opening_m)});
  }
  return out;
}

ObjectEntry build_object_entry(const std::string& name, const core::Mesh& mesh, const BuildParams& p) {
  check(mesh, p);
  ObjectEntry e;
  e.name = name;
  e.mesh = mesh;
  e.views = p.views * static_cast<int>(p.distances_m.size());
  const core::Bounds3 b = mesh.bounds();
  const Eigen::Vector3d centre = 0.5 * (b.min + b.max);
  e.height_m = b.max.z() - b.min.z();
  e.radius_m = 0.5 * (b.max - b.min).norm();
  default_access(e, b, p.gripper_max_opening_m);
  if (p.plan_grasps) {
    GraspPlanParams gp;
    gp.hand.max_opening_m = p.gripper_max_opening_m;
    e.grasps = plan_object_grasps(mesh, gp);
  }

  render::Renderer renderer;
  const render::MeshId id = renderer.add_mesh(mesh);
  const render::Instance inst{id, core::Pose::Identity(), 1};
  FeatureMerger merger(p.merge_distance_m, p.merge_descriptor_distance);
  for (const double distance : p.distances_m) {
  // A square image just covering the object at this distance, with the scenes' focal length so
  // that features are learnt at the scale they are seen.
  const double half = p.focal_px * e.radius_m / std::sqrt(std::max(1e-6, distance * distance - e.radius_m * e.radius_m));
  const int size = std::clamp(static_cast<int>(std::ceil(2.2 * half)) + 16, 64, 2048);
  const double c = 0.5 * size - 0.5;
  const core::PinholeCamera camera{p.focal_px, p.focal_px, c, c, size, size,
                                   std::max(0.01, distance - 2 * e.radius_m), distance + 2 * e.radius_m};
  for (const Eigen::Vector3d& dir : view_directions(p.views, p.min_elevation_rad)) {
    const core::Pose T_object_camera = core::look_at(centre + distance * dir, centre);
    const render::RenderResult r =
        renderer.render({camera, T_object_camera}, std::span<const render::Instance>(&inst, 1), {.shading = true});
    const features::KeypointSet kp = features::detect_sift(r.color, p.sift);
    const core::Cloud cloud = core::cloud_from_depth(r.depth, camera);
    features::KeypointSet kept;
    for (std::size_t i = 0; i < kp.size(); ++i) {
      const features::Keypoint3D& k = kp.keypoints[i];
      const int u = static_cast<int>(std::lround(k.pixel.x())), v = static_cast<int>(std::lround(k.pixel.y()));
      const int rad = std::max(2, static_cast<int>(std::lround(k.scale)));
      if (u - rad < 0 || v - rad < 0 || u + rad >= size || v + rad >= size) continue;
      bool inside = true;  // the keypoint's neighbourhood is all object: no silhouette features
      for (int dv = -rad; dv <= rad && inside; ++dv) {
        for (int du = -rad; du <= rad && inside; ++du) {
          if (du * du + dv * dv <= rad * rad) inside = r.labels.at(u + du, v + dv) != 0;
        }
      }
      const Eigen::Vector3f& x = cloud.positions[cloud.index(u, v)];
      if (!inside || !x.allFinite()) continue;
      kept.push_back(kp, i);
      features::Keypoint3D& o = kept.keypoints.back();
      const double z = x.z();
      const Eigen::Vector3d xc((k.pixel.x() - camera.cx) * z / camera.fx, (k.pixel.y() - camera.cy) * z / camera.fy, z);
      o.position = (T_object_camera * xc).cast<float>();
      o.metric_scale = static_cast<float>(k.scale * xc.norm() / camera.fx);
      const Eigen::Vector3f n = core::organized_normal(cloud, u, v, {.step_px = 1});
      o.normal = n.allFinite() ? (T_object_camera.linear().cast<float>() * n).eval() : n;
    }
    for (std::size_t i = 0; i < kept.size(); ++i) merger.add(kept, i, e);
  }
  }
  return e;
}

}  // namespace wsm::recognize
