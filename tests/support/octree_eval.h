// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The obstacle octree against the simulator's ground truth, shared by the octree tests and the
// evaluation program (benchmarks/octree): simulated RGB-D views of a scene around its target,
// obstacle points = the pixels the ground-truth labels give to unknown clutter (planes and
// known objects masked by truth), and ground-truth obstacle surfaces sampled on the meshes.

#include <cmath>
#include <vector>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/octree/build.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::test {

inline const core::PinholeCamera kOctreeCamera{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

struct OctreeEvalView {
  sim::SensorFrame frame;
  octree::ObservedView view;
};

/// `count` RGB-D views around the scene's target from `distance_m`, each turned into an
/// ObservedView whose obstacle points are the clutter objects' pixels (by truth).
inline std::vector<OctreeEvalView> simulate_octree_views(sim::SceneRenderer& sr, const sim::Scene& scene, int count,
                                                         double distance_m, double spread_rad, std::uint64_t seed,
                                                         bool noise = true) {
  const Eigen::Vector3d target = scene.target().T_world_object.translation();
  const auto poses = sim::views_around(target, count, distance_m, 0.6, spread_rad, Eigen::Vector3d(0, -2, 0));
  std::vector<OctreeEvalView> out;
  sim::Random rng(seed);
  for (const auto& T : poses) {
    OctreeEvalView v;
    v.frame = sim::simulate_view(sr, kOctreeCamera, T, {.kind = sim::SensorKind::rgbd, .noise = noise}, rng);
    const core::Cloud cloud = core::cloud_from_depth(v.frame.depth, kOctreeCamera);
    std::vector<std::uint8_t> keep(cloud.size(), 0);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const std::uint32_t label = v.frame.labels.data[i];
      if (label >= sim::kFirstObjectLabel && !scene.objects[label - sim::kFirstObjectLabel].known) keep[i] = 1;
    }
    v.view = octree::make_view(cloud, kOctreeCamera, T, keep);
    out.push_back(std::move(v));
  }
  return out;
}

/// Points spread over the surfaces of the scene's unknown (clutter) objects, world frame,
/// about `spacing_m` apart (triangle areas sampled on a regular barycentric grid).
inline std::vector<Eigen::Vector3d> clutter_surface_samples(const sim::Scene& scene, double spacing_m) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    if (scene.objects[o].known) continue;
    const core::Mesh& m = scene.models[o].mesh;
    const core::Pose& T = scene.objects[o].T_world_object;
    for (const auto& tri : m.triangles) {
      const Eigen::Vector3d a = T * m.vertices[tri[0]].cast<double>();
      const Eigen::Vector3d b = T * m.vertices[tri[1]].cast<double>();
      const Eigen::Vector3d c = T * m.vertices[tri[2]].cast<double>();
      const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(edge / spacing_m)));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const double u = static_cast<double>(i) / n, w = static_cast<double>(j) / n;
          out.push_back(a + u * (b - a) + w * (c - a));
        }
      }
    }
  }
  return out;
}

}  // namespace wsm::test
