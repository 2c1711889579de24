// SPDX-License-Identifier: BSD-3-Clause
// Obstacle octree timings (issue 6, "Performance"): one VGA RGB-D frame into the octree, against
// OctoMap's insertPointCloud on the same points at the same finest resolution (ray casting, and
// ray casting with discretize); fusion of 2 and 5 views; point, box, oriented-box and ray queries
// on the built trees, against the same queries on OctoMap's tree.
//
// Scene: sim seed 1 (3 known + 5 clutter objects), 640x480 RGB-D views (Kinect-like noise) of
// the target from 0.9 m, 34° down, five of them spread over 1.2 rad of azimuth (the first case
// uses the middle one). Point sets:
//   clutter  the obstacle points wsm really inserts: the clutter objects' pixels (table, room
//            and known objects masked by the simulator's labels);
//   all      every valid pixel as an obstacle point.
// wsm also gets each view's free depth (every valid pixel, masked or not) and derives free space
// from it; OctoMap gets only the points and derives free space from the rays to them. So with
// "clutter" OctoMap knows free space only along the rays to the clutter; "all" gives both the
// whole frame. Both at finest 1 cm (wsm's default) and 5 mm, maximum range 4 m (wsm's
// max_range_m), locality sphere r = 0.4 m at the target for wsm. OctoMap here is Debian's
// liboctomap (single-threaded build).
//
// Names: <case>/<library>; after the runs a summary prints each case's median time and memory
// against wsm's. Counters: points given; wsm's leaves by state (occupied, empty, unknown), tree
// memory_bytes, inner nodes, occupied leaf edge min/max (mm), add_view and build ms; OctoMap's
// memoryUsage(), leaves, occupied and free leaves. Query counters: hit share, mean cells.
//   bench_octree --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   bench_octree --benchmark_filter=vga/
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "support/octree_eval.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"
#include "wsm/sim/random.h"

#ifdef WSM_BENCH_OCTOMAP
#include <octomap/OcTree.h>
#endif

namespace {

using namespace wsm;
using octree::CellState;

constexpr int kViews = 5;
constexpr int kQueries = 1024;

// One simulated view, as the two point sets.
struct Frame {
  octree::ObservedView clutter;  ///< obstacle points: clutter pixels (what wsm inserts)
  octree::ObservedView all;      ///< obstacle points: every valid pixel
#ifdef WSM_BENCH_OCTOMAP
  octomap::Pointcloud clutter_pc, all_pc;
  octomap::point3d origin;
#endif
};

struct SceneData {
  sim::Scene scene;
  octree::LocalitySphere sphere;
  std::vector<Frame> frames;  ///< frames[0] the middle view, then the others outward
};

const SceneData& scene_data() {
  static const SceneData d = [] {
    SceneData x;
    x.scene = sim::generate_scene({.seed = 1, .known_objects = 3, .clutter_objects = 5});
    x.sphere = {x.scene.target().T_world_object.translation(), 0.4};
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, x.scene);
    auto views = test::simulate_octree_views(sr, x.scene, kViews, 0.9, 1.2, 11);
    for (const int i : {2, 1, 3, 0, 4}) {
      test::OctreeEvalView& v = views[static_cast<std::size_t>(i)];
      Frame f;
      f.clutter = std::move(v.view);
      const core::Cloud cloud = core::cloud_from_depth(v.frame.depth, test::kOctreeCamera);
      f.all = octree::make_view(cloud, test::kOctreeCamera, v.frame.T_world_camera);
#ifdef WSM_BENCH_OCTOMAP
      for (const auto& p : f.clutter.points) f.clutter_pc.push_back(p.x(), p.y(), p.z());
      for (const auto& p : f.all.points) f.all_pc.push_back(p.x(), p.y(), p.z());
      const Eigen::Vector3d o = v.frame.T_world_camera.translation();
      f.origin = octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                  static_cast<float>(o.z()));
#endif
      x.frames.push_back(std::move(f));
    }
    return x;
  }();
  return d;
}

enum class Points { clutter, all };

const octree::ObservedView& view_of(const Frame& f, Points pts) {
  return pts == Points::clutter ? f.clutter : f.all;
}

// Default params but the finest leaf and the threads (0 = one per hardware thread, the default).
octree::OctreeParams params_at(double finest_m, int threads) {
  octree::OctreeParams p;
  p.finest_leaf_m = finest_m;
  p.threads = threads;
  return p;
}

void wsm_counters(benchmark::State& state, const octree::Octree& t, std::size_t points) {
  const octree::StateCounts c = t.counts();
  const auto [lo, hi] = t.leaf_size_range(CellState::occupied);
  state.counters["points"] = static_cast<double>(points);
  state.counters["occupied"] = static_cast<double>(c.occupied);
  state.counters["empty"] = static_cast<double>(c.empty);
  state.counters["unknown"] = static_cast<double>(c.unknown);
  state.counters["memory_bytes"] = static_cast<double>(t.memory_bytes());
  // What the blocks need without the vectors' spare capacity (memory_bytes counts capacity).
  state.counters["used_bytes"] =
      static_cast<double>(t.inner_nodes() * (sizeof(octree::Octree::Block) + 1));
  state.counters["inner_nodes"] = static_cast<double>(t.inner_nodes());
  state.counters["occ_leaf_min_mm"] = lo * 1e3;
  state.counters["occ_leaf_max_mm"] = hi * 1e3;
}

// OctreeBuilder + add_view of the first `views` frames + build, from scratch each iteration.
void bm_wsm_build(benchmark::State& state, Points pts, double finest_m, int views, int threads) {
  const SceneData& d = scene_data();
  const octree::OctreeParams p = params_at(finest_m, threads);
  std::optional<octree::Octree> tree;
  double add_ms = 0, build_ms = 0;
  std::size_t points = 0, visited = 0;
  for (auto _ : state) {
    octree::OctreeBuilder b(p, d.sphere);
    points = 0;
    for (int i = 0; i < views; ++i) {
      const octree::ObservedView& v = view_of(d.frames[static_cast<std::size_t>(i)], pts);
      add_ms += b.add_view(v).ms;
      points += v.points.size();
    }
    octree::BuildStats st;
    tree.emplace(b.build(&st));
    build_ms += st.ms;
    visited = st.cells_visited;
    benchmark::DoNotOptimize(tree->root());
  }
  wsm_counters(state, *tree, points);
  state.counters["cells_visited"] = static_cast<double>(visited);
  state.counters["add_ms"] = benchmark::Counter(add_ms, benchmark::Counter::kAvgIterations);
  state.counters["build_ms"] = benchmark::Counter(build_ms, benchmark::Counter::kAvgIterations);
}

// The online step: a builder holding views 1..k-1 (prepared untimed) takes view k and rebuilds.
void bm_wsm_add_one(benchmark::State& state, Points pts, int k, int threads) {
  const SceneData& d = scene_data();
  const octree::OctreeParams p = params_at(0.01, threads);
  std::optional<octree::Octree> tree;
  for (auto _ : state) {
    state.PauseTiming();
    octree::OctreeBuilder b(p, d.sphere);
    for (int i = 0; i + 1 < k; ++i) b.add_view(view_of(d.frames[static_cast<std::size_t>(i)], pts));
    state.ResumeTiming();
    b.add_view(view_of(d.frames[static_cast<std::size_t>(k - 1)], pts));
    tree.emplace(b.build());
    benchmark::DoNotOptimize(tree->root());
    state.PauseTiming();
    tree.reset();  // the destruction of the builder and tree stays untimed
    b = octree::OctreeBuilder(p, d.sphere);
    state.ResumeTiming();
  }
}

// Ready-built trees for the queries: default params, all five views.
const octree::Octree& wsm_tree(Points pts) {
  auto make = [](Points which) {
    const SceneData& d = scene_data();
    octree::OctreeBuilder b(octree::OctreeParams{}, d.sphere);
    for (const Frame& f : d.frames) b.add_view(view_of(f, which));
    return b.build();
  };
  static const octree::Octree clutter = make(Points::clutter);
  static const octree::Octree all = make(Points::all);
  return pts == Points::clutter ? clutter : all;
}

#ifdef WSM_BENCH_OCTOMAP
const octomap::Pointcloud& cloud_of(const Frame& f, Points pts) {
  return pts == Points::clutter ? f.clutter_pc : f.all_pc;
}

constexpr double kMaxRange = 4.0;  // wsm's OctreeParams::max_range_m

void octomap_counters(benchmark::State& state, const octomap::OcTree& t, std::size_t points) {
  std::size_t occupied = 0, free = 0;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    (t.isNodeOccupied(*it) ? occupied : free)++;
  state.counters["points"] = static_cast<double>(points);
  state.counters["occupied"] = static_cast<double>(occupied);
  state.counters["free"] = static_cast<double>(free);
  state.counters["leaves"] = static_cast<double>(t.getNumLeafNodes());
  state.counters["memory_bytes"] = static_cast<double>(t.memoryUsage());
}

// insertPointCloud of the first `views` frames into a new OcTree of the same finest resolution.
void bm_octomap_build(benchmark::State& state, Points pts, double finest_m, int views,
                      bool discretize) {
  const SceneData& d = scene_data();
  std::unique_ptr<octomap::OcTree> tree;
  std::size_t points = 0;
  for (auto _ : state) {
    tree = std::make_unique<octomap::OcTree>(finest_m);
    points = 0;
    for (int i = 0; i < views; ++i) {
      const Frame& f = d.frames[static_cast<std::size_t>(i)];
      tree->insertPointCloud(cloud_of(f, pts), f.origin, kMaxRange, false, discretize);
      points += cloud_of(f, pts).size();
    }
    benchmark::DoNotOptimize(tree.get());
  }
  octomap_counters(state, *tree, points);
}

// OctoMap's online step: a tree holding views 1..k-1 (copied untimed) takes view k.
void bm_octomap_add_one(benchmark::State& state, Points pts, int k) {
  const SceneData& d = scene_data();
  static std::map<std::pair<Points, int>, std::unique_ptr<octomap::OcTree>>
      cache;  // across repetitions
  std::unique_ptr<octomap::OcTree>& cached = cache[{pts, k}];
  if (!cached) {
    cached = std::make_unique<octomap::OcTree>(0.01);
    for (int i = 0; i + 1 < k; ++i) {
      const Frame& f = d.frames[static_cast<std::size_t>(i)];
      cached->insertPointCloud(cloud_of(f, pts), f.origin, kMaxRange);
    }
  }
  const octomap::OcTree& before = *cached;
  const Frame& f = d.frames[static_cast<std::size_t>(k - 1)];
  for (auto _ : state) {
    state.PauseTiming();
    auto tree = std::make_unique<octomap::OcTree>(before);
    state.ResumeTiming();
    tree->insertPointCloud(cloud_of(f, pts), f.origin, kMaxRange);
    benchmark::DoNotOptimize(tree.get());
    state.PauseTiming();
    tree.reset();
    state.ResumeTiming();
  }
}

const octomap::OcTree& octomap_tree(Points pts) {
  auto make = [](Points which) {
    auto t = std::make_unique<octomap::OcTree>(0.01);
    for (const Frame& f : scene_data().frames)
      t->insertPointCloud(cloud_of(f, which), f.origin, kMaxRange);
    return t;
  };
  if (pts == Points::clutter) {
    static const auto clutter = make(Points::clutter);
    return *clutter;
  }
  static const auto all = make(Points::all);
  return *all;
}
#endif

// ---- queries ------------------------------------------------------------------------------

struct QuerySet {
  std::vector<Eigen::AlignedBox3d> gripper, link;          ///< axis-aligned boxes
  std::vector<octree::OrientedBox> gripper_obb, link_obb;  ///< the same sizes, random rotations
  std::vector<Eigen::Vector3d> points, ray_origins, ray_dirs;
};

// Random poses over the table top (centres within its extent), each box wholly above it with its
// lowest point 5 mm to 30 cm over the top (the arm's workspace); points and ray origins up to
// 40 cm over it, ray directions uniform on the sphere.
const QuerySet& queries() {
  static const QuerySet q = [] {
    const sim::Scene& s = scene_data().scene;
    sim::Random rng(2024);
    const Eigen::Vector2d half = s.table_size_m / 2;
    auto over_table = [&](double lowest, double highest) {
      return Eigen::Vector3d(rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y()),
                             s.table_height_m + rng.uniform(lowest, highest));
    };
    auto rotation = [&] {
      Eigen::Quaterniond r(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      return r.normalized().toRotationMatrix();
    };
    auto obb = [&](const Eigen::Vector3d& half_extents) {
      octree::OrientedBox b;
      b.T_world_box.linear() = rotation();
      const double rz = (b.T_world_box.linear().cwiseAbs() * half_extents).z();
      b.T_world_box.translation() = over_table(rz + 0.005, rz + 0.3);
      b.half_extents_m = half_extents;
      return b;
    };
    const Eigen::Vector3d gripper_half(0.05, 0.015, 0.1), link_half(0.05, 0.05, 0.2);
    QuerySet x;
    for (int i = 0; i < kQueries; ++i) {
      Eigen::Vector3d c = over_table(gripper_half.z() + 0.005, gripper_half.z() + 0.3);
      x.gripper.emplace_back(c - gripper_half, c + gripper_half);
      c = over_table(link_half.z() + 0.005, link_half.z() + 0.3);
      x.link.emplace_back(c - link_half, c + link_half);
      x.gripper_obb.push_back(obb(gripper_half));
      x.link_obb.push_back(obb(link_half));
      x.points.push_back(over_table(0.005, 0.4));
      x.ray_origins.push_back(over_table(0.005, 0.4));
      x.ray_dirs.push_back(Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized());
    }
    return x;
  }();
  return q;
}

enum class Query {
  state_at,
  any_aabb,
  cells_aabb,
  any_obb,
  cells_obb,
  any_aabb_unknown,
  first_hit
};
enum class Size { gripper, link };

const std::vector<Eigen::AlignedBox3d>& aabbs(Size s) {
  return s == Size::gripper ? queries().gripper : queries().link;
}
const std::vector<octree::OrientedBox>& obbs(Size s) {
  return s == Size::gripper ? queries().gripper_obb : queries().link_obb;
}

// One query per iteration, cycling through the 1024 poses. Counters: share of queries that hit
// (any / first_hit / state_at occupied), mean cells returned (cells_*).
void bm_wsm_query(benchmark::State& state, Points pts, Query kind, Size size) {
  const octree::Octree& t = wsm_tree(pts);
  const QuerySet& q = queries();
  const auto& boxes = aabbs(size);
  const auto& oboxes = obbs(size);
  const octree::StateMask occ = CellState::occupied;
  auto run = [&](std::size_t i) -> std::size_t {
    switch (kind) {
      case Query::state_at:
        return t.state_at(q.points[i]) == CellState::occupied ? 1 : 0;
      case Query::any_aabb:
        return t.any_in_box(boxes[i], occ) ? 1 : 0;
      case Query::cells_aabb:
        return t.cells_in_box(boxes[i], occ).size();
      case Query::any_obb:
        return t.any_in_box(oboxes[i], occ) ? 1 : 0;
      case Query::cells_obb:
        return t.cells_in_box(oboxes[i], occ).size();
      case Query::any_aabb_unknown:
        return t.any_in_box(boxes[i], CellState::occupied | CellState::unknown) ? 1 : 0;
      case Query::first_hit:
        return t.first_hit(q.ray_origins[i], q.ray_dirs[i], 1.0, occ) ? 1 : 0;
    }
    return 0;
  };
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run(i));
    i = (i + 1) % kQueries;
  }
  double sum = 0;
  for (std::size_t k = 0; k < kQueries; ++k) sum += static_cast<double>(run(k));
  const bool counts_cells = kind == Query::cells_aabb || kind == Query::cells_obb;
  state.counters[counts_cells ? "mean_cells" : "hit_share"] = sum / kQueries;
}

#ifdef WSM_BENCH_OCTOMAP
// Separating-axis test of a cube (centre, half edge) against an oriented box: the 3 + 3 face
// axes and the 9 edge cross products.
bool cube_overlaps_obb(const Eigen::Vector3d& centre, double half, const octree::OrientedBox& b) {
  const Eigen::Matrix3d& R = b.T_world_box.linear();
  const Eigen::Vector3d d = b.T_world_box.translation() - centre;
  const Eigen::Vector3d& e = b.half_extents_m;
  auto separated = [&](const Eigen::Vector3d& axis) {
    const double rc = half * axis.cwiseAbs().sum();
    const double rb = e[0] * std::abs(axis.dot(R.col(0))) + e[1] * std::abs(axis.dot(R.col(1))) +
                      e[2] * std::abs(axis.dot(R.col(2)));
    return std::abs(d.dot(axis)) > rc + rb;
  };
  for (int a = 0; a < 3; ++a)
    if (separated(Eigen::Vector3d::Unit(a)) || separated(R.col(a))) return false;
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a).cross(R.col(j));
      if (axis.squaredNorm() > 1e-12 && separated(axis)) return false;
    }
  }
  return true;
}

octomap::point3d to_point3d(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// The same queries with OctoMap's own means: search() for a point, begin_leafs_bbx over the box
// (occupied leaves; for an oriented box over its bounds, then the separating-axis test per
// leaf), and for "occupied or unknown" the leaves' coverage of the box's key range (an unknown
// cell is an absent node: the box holds one when the known leaves do not cover all its finest
// cells). Rays: castRay with unknown cells ignored, 1 m.
void bm_octomap_query(benchmark::State& state, Points pts, Query kind, Size size) {
  const octomap::OcTree& t = octomap_tree(pts);
  const QuerySet& q = queries();
  const auto& boxes = aabbs(size);
  const auto& oboxes = obbs(size);
  auto key_box = [&](const Eigen::AlignedBox3d& b, octomap::OcTreeKey& lo, octomap::OcTreeKey& hi) {
    return t.coordToKeyChecked(to_point3d(b.min()), lo) &&
           t.coordToKeyChecked(to_point3d(b.max()), hi);
  };
  auto obb_bounds = [](const octree::OrientedBox& b) {
    const Eigen::Vector3d r = b.T_world_box.linear().cwiseAbs() * b.half_extents_m;
    return Eigen::AlignedBox3d(b.T_world_box.translation() - r, b.T_world_box.translation() + r);
  };
  auto run = [&](std::size_t i) -> std::size_t {
    octomap::OcTreeKey lo, hi;
    switch (kind) {
      case Query::state_at: {
        const octomap::OcTreeNode* n = t.search(to_point3d(q.points[i]));
        return n && t.isNodeOccupied(n) ? 1 : 0;
      }
      case Query::any_aabb:
      case Query::cells_aabb: {
        if (!key_box(boxes[i], lo, hi)) return 0;
        std::size_t n = 0;
        for (auto it = t.begin_leafs_bbx(lo, hi), end = t.end_leafs_bbx(); it != end; ++it) {
          if (!t.isNodeOccupied(*it)) continue;
          if (kind == Query::any_aabb) return 1;
          ++n;
        }
        return n;
      }
      case Query::any_obb:
      case Query::cells_obb: {
        if (!key_box(obb_bounds(oboxes[i]), lo, hi)) return 0;
        std::size_t n = 0;
        for (auto it = t.begin_leafs_bbx(lo, hi), end = t.end_leafs_bbx(); it != end; ++it) {
          if (!t.isNodeOccupied(*it)) continue;
          const octomap::point3d c = it.getCoordinate();
          if (!cube_overlaps_obb(Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize() / 2, oboxes[i]))
            continue;
          if (kind == Query::any_obb) return 1;
          ++n;
        }
        return n;
      }
      case Query::any_aabb_unknown: {
        if (!key_box(boxes[i], lo, hi)) return 1;
        std::size_t covered = 0;
        for (auto it = t.begin_leafs_bbx(lo, hi), end = t.end_leafs_bbx(); it != end; ++it) {
          if (t.isNodeOccupied(*it)) return 1;
          const unsigned span = 1u << (16 - it.getDepth());
          const octomap::OcTreeKey& k = it.getKey();
          std::size_t cells = 1;
          for (unsigned a = 0; a < 3; ++a) {
            const unsigned first = k[a] & ~(span - 1u), last = first + span - 1u;
            cells *= std::min<unsigned>(last, hi[a]) - std::max<unsigned>(first, lo[a]) + 1u;
          }
          covered += cells;
        }
        std::size_t total = 1;
        for (unsigned a = 0; a < 3; ++a) total *= static_cast<std::size_t>(hi[a] - lo[a]) + 1u;
        return covered < total ? 1 : 0;
      }
      case Query::first_hit: {
        octomap::point3d end;
        return t.castRay(to_point3d(q.ray_origins[i]), to_point3d(q.ray_dirs[i]), end, true, 1.0)
                   ? 1
                   : 0;
      }
    }
    return 0;
  };
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run(i));
    i = (i + 1) % kQueries;
  }
  double sum = 0;
  for (std::size_t k = 0; k < kQueries; ++k) sum += static_cast<double>(run(k));
  const bool counts_cells = kind == Query::cells_aabb || kind == Query::cells_obb;
  state.counters[counts_cells ? "mean_cells" : "hit_share"] = sum / kQueries;
}
#endif

// ---- registration and the summary ---------------------------------------------------------

const char* name_of(Points p) { return p == Points::clutter ? "clutter" : "all"; }

void register_all() {
  using benchmark::kMicrosecond;
  using benchmark::kMillisecond;
  for (const double finest : {0.01, 0.005}) {
    const std::string mm = finest == 0.01 ? "10mm" : "5mm";
    for (const Points pts : {Points::clutter, Points::all}) {
      const std::string c = std::string("vga/") + name_of(pts) + "/" + mm;
      benchmark::RegisterBenchmark((c + "/wsm").c_str(), bm_wsm_build, pts, finest, 1, 0)
          ->Unit(kMillisecond);
      benchmark::RegisterBenchmark((c + "/wsm_1thread").c_str(), bm_wsm_build, pts, finest, 1, 1)
          ->Unit(kMillisecond);
#ifdef WSM_BENCH_OCTOMAP
      benchmark::RegisterBenchmark((c + "/octomap_rays").c_str(), bm_octomap_build, pts, finest, 1,
                                   false)
          ->Unit(kMillisecond);
      benchmark::RegisterBenchmark((c + "/octomap_discretize").c_str(), bm_octomap_build, pts,
                                   finest, 1, true)
          ->Unit(kMillisecond);
#endif
    }
  }
  for (const int views : {2, 5}) {
    for (const Points pts : {Points::clutter, Points::all}) {
      const std::string c = "fusion" + std::to_string(views) + "/" + name_of(pts) + "/10mm";
      benchmark::RegisterBenchmark((c + "/wsm").c_str(), bm_wsm_build, pts, 0.01, views, 0)
          ->Unit(kMillisecond);
      benchmark::RegisterBenchmark((c + "/wsm_1thread").c_str(), bm_wsm_build, pts, 0.01, views, 1)
          ->Unit(kMillisecond);
#ifdef WSM_BENCH_OCTOMAP
      benchmark::RegisterBenchmark((c + "/octomap_rays").c_str(), bm_octomap_build, pts, 0.01,
                                   views, false)
          ->Unit(kMillisecond);
#endif
      const std::string a = "add_view" + std::to_string(views) + "/" + name_of(pts) + "/10mm";
      benchmark::RegisterBenchmark((a + "/wsm").c_str(), bm_wsm_add_one, pts, views, 0)
          ->Unit(kMillisecond);
      benchmark::RegisterBenchmark((a + "/wsm_1thread").c_str(), bm_wsm_add_one, pts, views, 1)
          ->Unit(kMillisecond);
#ifdef WSM_BENCH_OCTOMAP
      benchmark::RegisterBenchmark((a + "/octomap_rays").c_str(), bm_octomap_add_one, pts, views)
          ->Unit(kMillisecond);
#endif
    }
  }
  struct Q {
    const char* name;
    Query kind;
    Size size;
  };
  const Q qs[] = {{"state_at", Query::state_at, Size::gripper},
                  {"any_aabb_gripper", Query::any_aabb, Size::gripper},
                  {"any_aabb_link", Query::any_aabb, Size::link},
                  {"cells_aabb_gripper", Query::cells_aabb, Size::gripper},
                  {"cells_aabb_link", Query::cells_aabb, Size::link},
                  {"any_obb_gripper", Query::any_obb, Size::gripper},
                  {"any_obb_link", Query::any_obb, Size::link},
                  {"cells_obb_gripper", Query::cells_obb, Size::gripper},
                  {"cells_obb_link", Query::cells_obb, Size::link},
                  {"any_occ_or_unknown_gripper", Query::any_aabb_unknown, Size::gripper},
                  {"any_occ_or_unknown_link", Query::any_aabb_unknown, Size::link},
                  {"first_hit_1m", Query::first_hit, Size::gripper}};
  for (const Points pts : {Points::clutter, Points::all}) {
    for (const Q& x : qs) {
      const std::string c = std::string("query/") + x.name + "/" + name_of(pts) + "5";
      benchmark::RegisterBenchmark((c + "/wsm").c_str(), bm_wsm_query, pts, x.kind, x.size)
          ->Unit(kMicrosecond);
#ifdef WSM_BENCH_OCTOMAP
      benchmark::RegisterBenchmark((c + "/octomap").c_str(), bm_octomap_query, pts, x.kind, x.size)
          ->Unit(kMicrosecond);
#endif
    }
  }
}

// The console output, plus each case's median (or only) time and memory, for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = r.run_name.str();
      Entry& e = entries_[name];
      if (e.median && !median) continue;
      e.median = median;
      e.time = r.GetAdjustedRealTime();
      e.unit = benchmark::GetTimeUnitString(r.time_unit);
      const auto m = r.counters.find("memory_bytes");
      e.memory = m == r.counters.end() ? 0 : static_cast<double>(m->second);
      if (std::find(order_.begin(), order_.end(), name) == order_.end()) order_.push_back(name);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nSummary (median of the repetitions when there are several). x wsm = time / the time of\n"
        "wsm (all hardware threads), x 1t = time / wsm's with one thread (OctoMap runs on one);\n"
        "mem wsm/this = wsm's tree memory over this one's. wsm uses each view's free depth image\n"
        "besides the points; OctoMap gets only the points and casts rays to them.\n");
    std::printf("%-36s %-20s %12s %8s %8s %12s %13s\n", "case", "library", "time", "x wsm", "x 1t",
                "memory", "mem wsm/this");
    for (const std::string& name : order_) {
      const std::size_t slash = name.rfind('/');
      const std::string group = name.substr(0, slash), lib = name.substr(slash + 1);
      const Entry& e = entries_[name];
      const Entry* w = find(group + "/wsm");
      const Entry* w1 = find(group + "/wsm_1thread");
      char ratio[32] = "", ratio1[32] = "", mem[32] = "", mem_ratio[32] = "";
      if (w && lib != "wsm") std::snprintf(ratio, sizeof ratio, "%.1f", e.time / w->time);
      if (w1 && lib.rfind("wsm", 0) != 0)
        std::snprintf(ratio1, sizeof ratio1, "%.1f", e.time / w1->time);
      if (e.memory > 0) std::snprintf(mem, sizeof mem, "%.1f KiB", e.memory / 1024);
      if (w && lib.rfind("wsm", 0) != 0 && e.memory > 0 && w->memory > 0)
        std::snprintf(mem_ratio, sizeof mem_ratio, "%.3f", w->memory / e.memory);
      std::printf("%-36s %-20s %9.3f %-2s %8s %8s %12s %13s\n", group.c_str(), lib.c_str(), e.time,
                  e.unit.c_str(), ratio, ratio1, mem, mem_ratio);
    }
    // wsm as it is used (clutter points + the free depth) against OctoMap given the whole frame,
    // its only way to learn the frame's free space.
    bool header = false;
    for (const std::string& name : order_) {
      const std::size_t at = name.find("/all/"), slash = name.rfind('/');
      const std::string lib = name.substr(slash + 1);
      if (at == std::string::npos || lib.rfind("octomap", 0) != 0) continue;
      std::string group = name.substr(0, slash);
      group.replace(at, 5, "/clutter/");
      const Entry* w = find(group + "/wsm");
      const Entry* w1 = find(group + "/wsm_1thread");
      if (!w || !w1) continue;
      if (!header) {
        std::printf(
            "\nwsm as used (clutter points + free depth) against OctoMap given every pixel:\n");
        std::printf("%-36s %-20s %12s %12s %12s %8s %8s %11s %12s %13s\n", "case", "library", "wsm",
                    "wsm 1t", "this", "x wsm", "x 1t", "wsm memory", "memory", "mem wsm/this");
        header = true;
      }
      const Entry& e = entries_[name];
      std::printf(
          "%-36s %-20s %9.3f %-2s %9.3f %-2s %9.3f %-2s %8.1f %8.1f %7.0f KiB %8.0f KiB %13.3f\n",
          name.substr(0, slash).c_str(), lib.c_str(), w->time, w->unit.c_str(), w1->time,
          w1->unit.c_str(), e.time, e.unit.c_str(), e.time / w->time, e.time / w1->time,
          w->memory / 1024, e.memory / 1024, e.memory > 0 ? w->memory / e.memory : 0.0);
    }
  }

 private:
  struct Entry {
    double time = 0, memory = 0;
    std::string unit;
    bool median = false;
  };
  [[nodiscard]] const Entry* find(const std::string& name) const {
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

}  // namespace

int main(int argc, char** argv) {
  bool console = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark_format=", 19) == 0 &&
        std::strcmp(argv[i] + 19, "console") != 0)
      console = false;
  }
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#ifndef WSM_BENCH_OCTOMAP
  std::fprintf(
      stderr, "bench_octree: built without OctoMap (apt install liboctomap-dev): wsm cases only\n");
#endif
  if (console) {
    SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
