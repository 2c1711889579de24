// SPDX-License-Identifier: BSD-3-Clause
// Obstacle octree leaves as collision geometry for the planner (issue 9: "as boxes or through
// FCL's octree support; choose by measurement"): the same leaves queried as boxes in an AABB
// tree (plan::CollisionWorld, what wsm uses) and as an fcl::OcTree over an octomap::OcTree.
//
// Octree: sim seed 12 (3 known + 2 clutter objects), the clutter seen by 3 simulated 640x480
// RGB-D views of the target from 0.9 m (support/octree_eval.h), finest leaf 10 mm, built for a
// locality sphere r = 0.4 m at the target. Obstacles: occupied leaves anywhere and unknown ones
// inside the sphere, minus the target's own (scene::ObstacleCellFilter, as the planner's world);
// the model holds nothing else (no planes, no objects), so both sides answer for the same cells.
// The OcTree holds those leaves at the finest resolution (every 10 mm voxel of a coarser leaf
// set occupied, then pruned back), occupancy threshold 0.5.
// Queries: 2000 spheres of radius 5 cm (a link's size) at uniform random centres in the
// sphere's bounding cube (seed 7), each one collide() and one distance() per iteration.
// Counters: items_per_second (queries), hits (queries in collision, per side), agree (fraction
// of queries both sides answer alike), boxes (AABB-tree side), voxels (occupied OcTree leaves
// after pruning).
//   bench_collision_world --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <fcl/fcl.h>
#include <octomap/octomap.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "support/octree_eval.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"
#include "wsm/plan/collision_world.h"
#include "wsm/scene/obstacle_geometry.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct Setup {
  scene::WorkspaceModel model;  // the octree alone
  octree::LocalitySphere sphere;
  std::unique_ptr<plan::CollisionWorld> world;
  std::shared_ptr<octomap::OcTree> octomap_tree;
  std::unique_ptr<fcl::CollisionObjectd> fcl_tree;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> queries;
  std::size_t voxels = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup x;
    const sim::Scene scene = sim::generate_scene({.seed = 12, .known_objects = 3, .clutter_objects = 2});
    x.sphere = {scene.target().T_world_object.translation(), 0.4};
    octree::OctreeParams bp;
    bp.finest_leaf_m = 0.01;
    octree::OctreeBuilder builder(bp, x.sphere);
    {
      render::Renderer renderer;
      sim::SceneRenderer sr(renderer, scene);
      for (auto& v : test::simulate_octree_views(sr, scene, 3, 0.9, 1.2, 11)) builder.add_view(v.view);
    }
    x.model.obstacles = builder.build();
    const octree::Octree& tree = *x.model.obstacles;
    // The target, for its own leaves to be left out on both sides.
    scene::ModelObject target;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (!scene.objects[i].target) continue;
      target.mesh = scene.models[i].mesh;
      target.T_world_object = scene.objects[i].T_world_object;
      target.name = scene.objects[i].model;
    }
    x.model.objects.push_back(target);
    x.world = std::make_unique<plan::CollisionWorld>(x.model, 0, x.sphere);

    // The same leaves (plan::WorldParams defaults) as 10 mm voxels of an OctoMap.
    const double res = tree.resolution();
    x.octomap_tree = std::make_shared<octomap::OcTree>(res);
    const core::Bounds3 tb = target.mesh.bounds();
    octree::LocalitySphere everywhere{x.sphere.centre, 1e9};
    std::vector<scene::ObstacleCellFilter> filters = {
        scene::ObstacleCellFilter::around_target(tb, target.T_world_object, everywhere, false, 0.015, 0.03),
        scene::ObstacleCellFilter::around_target(tb, target.T_world_object, x.sphere, true, 0.015, 0.03)};
    filters[1].states = octree::StateMask(octree::CellState::unknown);
    const Eigen::AlignedBox3d all(Eigen::Vector3d::Constant(-1e9), Eigen::Vector3d::Constant(1e9));
    for (const scene::ObstacleCellFilter& f : filters) {
      tree.for_each_leaf(f.states, [&](const octree::Cell& c) {
        const scene::CellUse use = f.use(c);
        if (use == scene::CellUse::none) return;
        std::vector<Eigen::AlignedBox3d> pieces;
        if (use == scene::CellUse::whole) {
          pieces.push_back(c.box());
        } else {
          f.split(c.box(), c.state, res, all, pieces);
        }
        for (const Eigen::AlignedBox3d& b : pieces) {
          for (double z = b.min().z() + res / 2; z < b.max().z(); z += res) {
            for (double y = b.min().y() + res / 2; y < b.max().y(); y += res) {
              for (double xx = b.min().x() + res / 2; xx < b.max().x(); xx += res) {
                x.octomap_tree->updateNode(octomap::point3d(static_cast<float>(xx), static_cast<float>(y), static_cast<float>(z)),
                                           true, true);
              }
            }
          }
        }
      });
    }
    x.octomap_tree->updateInnerOccupancy();
    x.octomap_tree->prune();
    for (auto it = x.octomap_tree->begin_leafs(); it != x.octomap_tree->end_leafs(); ++it) {
      if (x.octomap_tree->isNodeOccupied(*it)) ++x.voxels;
    }
    x.fcl_tree = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(x.octomap_tree));
    x.fcl_tree->computeAABB();

    std::mt19937_64 engine(7);
    std::uniform_real_distribution<double> u(-x.sphere.radius_m, x.sphere.radius_m);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = x.sphere.centre + Eigen::Vector3d(u(engine), u(engine), u(engine));
      auto q = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(0.05), Eigen::Matrix3d::Identity(), p);
      q->computeAABB();
      x.queries.push_back(std::move(q));
    }
    return x;
  }();
  return s;
}

bool octree_collides(const Setup& s, fcl::CollisionObjectd* q) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(q, s.fcl_tree.get(), request, result);
  return result.isCollision();
}

void BM_Collide_Boxes(benchmark::State& state) {
  const Setup& s = setup();
  int hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const auto& q : s.queries) hits += s.world->collides(*q, {false, true});
  }
  state.counters["hits"] = hits;
  state.counters["boxes"] = static_cast<double>(s.world->size().cell_boxes);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.queries.size()));
}

void BM_Collide_FclOcTree(benchmark::State& state) {
  const Setup& s = setup();
  int hits = 0, agree = 0;
  for (auto _ : state) {
    hits = 0;
    for (const auto& q : s.queries) hits += octree_collides(s, q.get());
  }
  for (const auto& q : s.queries) agree += octree_collides(s, q.get()) == s.world->collides(*q, {false, true});
  state.counters["hits"] = hits;
  state.counters["agree"] = static_cast<double>(agree) / static_cast<double>(s.queries.size());
  state.counters["voxels"] = static_cast<double>(s.voxels);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.queries.size()));
}

void BM_Distance_Boxes(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) {
    double sum = 0;
    for (const auto& q : s.queries) sum += s.world->distance(*q, {false, true});
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.queries.size()));
}

void BM_Distance_FclOcTree(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) {
    double sum = 0;
    for (const auto& q : s.queries) {
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      fcl::distance(q.get(), s.fcl_tree.get(), request, result);
      sum += result.min_distance;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.queries.size()));
}

BENCHMARK(BM_Collide_Boxes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Collide_FclOcTree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Distance_Boxes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Distance_FclOcTree)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
