// SPDX-License-Identifier: BSD-3-Clause
// The obstacle octree against the simulator's ground truth (issue 6's evaluation). Scenes of
// seeds 1..N (3 known + 5 clutter objects), K RGB-D views of the target from 0.9 m spread over
// 1.2 rad (tests/support/octree_eval.h: obstacle points = the clutter pixels by truth), default
// OctreeParams, locality sphere r = 0.4 m at the target. Per scene and overall:
//   (a) ground-truth clutter surface samples (5 mm apart) in empty cells, inside the sphere
//       (must be 0) and outside it;
//   (b) the share of those samples in occupied and in unknown cells;
//   (c) occupied volume per depth level against the truth: the clutter meshes' own volume
//       (divergence theorem), and per level the volume of the cells of that level that hold
//       surface samples (a surface shell: at the finest level the least a tree of 1 cm cells
//       that covers the sampled surface can occupy); the occupied volume holding samples;
//   (d) points 3 cm past the true surface along object pixels' rays (every 7th pixel, above
//       the table top, as tests/octree BehindObjectsIsUnknown): with the first view alone,
//       the share unknown / empty / occupied; with all K views, the same over the points that
//       no view sees (behind the true surface, or outside the image, in every view);
//   (e) add_view and build times per view (the tree rebuilt after each view, as online).
//   eval_octree [--scenes N] [--views K] [--threads T] [--json]   (T = 0: one per hardware thread)
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_set>
#include <vector>

#include "support/octree_eval.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"

using namespace wsm;
using octree::CellState;

namespace {

constexpr int kLevels = octree::Octree::kMaxDepth + 1;
using Levels = std::array<double, kLevels>;

struct Shares {
  std::size_t n = 0, occupied = 0, empty = 0, unknown = 0;
  void add(CellState s) {
    ++n;
    occupied += s == CellState::occupied ? 1 : 0;
    empty += s == CellState::empty ? 1 : 0;
    unknown += s == CellState::unknown ? 1 : 0;
  }
  void add(const Shares& o) {
    n += o.n;
    occupied += o.occupied;
    empty += o.empty;
    unknown += o.unknown;
  }
  [[nodiscard]] double share(std::size_t k) const {
    return n == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(n);
  }
};

struct SceneResult {
  int seed = 0;
  std::size_t points = 0, memory_bytes = 0, inner_nodes = 0;
  octree::StateCounts counts;
  Shares inside, outside;     ///< (a), (b): surface samples by the sphere
  Shares behind_one, hidden;  ///< (d): first view alone; all views, points no view sees
  double mesh_m3 = 0;         ///< (c): clutter meshes' volume
  Levels occupied_m3{}, occupied_true_m3{}, shell_m3{};
  std::vector<double> add_ms, build_ms;  ///< (e): per view
};

// Volume enclosed by a closed mesh: Σ a · (b × c) / 6 over its triangles (divergence theorem).
double mesh_volume(const core::Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return std::abs(v) / 6;
}

// OctoMap's key of a coordinate at the finest resolution (16 bits per axis, 0 at key 32768).
std::array<std::uint32_t, 3> finest_key(const Eigen::Vector3d& p, double res) {
  std::array<std::uint32_t, 3> k{};
  for (int a = 0; a < 3; ++a)
    k[static_cast<std::size_t>(a)] = static_cast<std::uint32_t>(std::floor(p[a] / res) + 32768.0);
  return k;
}

std::uint64_t pack(const std::array<std::uint32_t, 3>& k, int depth) {
  const int shift = octree::Octree::kMaxDepth - depth;
  return static_cast<std::uint64_t>(k[0] >> shift) |
         (static_cast<std::uint64_t>(k[1] >> shift) << 16) |
         (static_cast<std::uint64_t>(k[2] >> shift) << 32) |
         (static_cast<std::uint64_t>(depth) << 48);
}

// (d): every 7th object pixel of `v`, 3 cm past the true surface, above the table top.
template <typename Visit>
void behind_points(const test::OctreeEvalView& v, const sim::Scene& scene, Visit&& visit) {
  const auto& cam = v.view.camera;
  for (int y = 0; y < cam.height; y += 7) {
    for (int x = 0; x < cam.width; x += 7) {
      const float z = v.frame.true_depth.at(x, y);
      if (v.frame.labels.at(x, y) < sim::kFirstObjectLabel || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = v.view.T_world_camera * cam.back_project(x, y, z + 0.03);
      if (p.z() < scene.table_height_m + 0.01) continue;
      visit(p);
    }
  }
}

// True when some view sees `p` (in the image, in front, and not behind its true surface).
bool seen_by_some_view(const Eigen::Vector3d& p, const std::vector<test::OctreeEvalView>& views) {
  for (const auto& v : views) {
    const Eigen::Vector3d q = v.view.T_world_camera.inverse() * p;
    const auto uv = v.view.camera.project(q);
    if (!uv || !v.view.camera.contains(*uv)) continue;
    const float z = v.frame.true_depth.at(static_cast<int>(std::floor(uv->x() + 0.5)),
                                          static_cast<int>(std::floor(uv->y() + 0.5)));
    if (!std::isfinite(z) || z >= q.z() - 0.005) return true;
  }
  return false;
}

SceneResult evaluate(int seed, int view_count, int threads) {
  SceneResult r;
  r.seed = seed;
  const sim::Scene scene = sim::generate_scene(
      {.seed = static_cast<std::uint64_t>(seed), .known_objects = 3, .clutter_objects = 5});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const auto views = test::simulate_octree_views(sr, scene, view_count, 0.9, 1.2,
                                                 static_cast<std::uint64_t>(100 + seed));
  const octree::LocalitySphere sphere{scene.target().T_world_object.translation(), 0.4};
  octree::OctreeParams params;
  params.threads = threads;
  octree::OctreeBuilder builder(params, sphere);
  octree::Octree tree(params.finest_leaf_m), first(params.finest_leaf_m);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const octree::AddStats a = builder.add_view(views[k].view);
    octree::BuildStats b;
    tree = builder.build(&b);
    r.add_ms.push_back(a.ms);
    r.build_ms.push_back(b.ms);
    if (k == 0) first = tree;
    r.points += a.points_added;
  }
  r.counts = tree.counts();
  r.memory_bytes = tree.memory_bytes();
  r.inner_nodes = tree.inner_nodes();

  // (a), (b), (c): surface samples.
  const double res = params.finest_leaf_m;
  std::unordered_set<std::uint64_t> shell, hit;
  for (const Eigen::Vector3d& p : test::clutter_surface_samples(scene, 0.005)) {
    const CellState s = tree.state_at(p);
    ((p - sphere.centre).norm() <= sphere.radius_m ? r.inside : r.outside).add(s);
    const auto key = finest_key(p, res);
    for (int d = 0; d < kLevels; ++d) {
      if (shell.insert(pack(key, d)).second) {
        const double size = res * std::ldexp(1.0, octree::Octree::kMaxDepth - d);
        r.shell_m3[static_cast<std::size_t>(d)] += size * size * size;
      }
    }
    if (s == CellState::occupied) {
      const auto cell = tree.cell_at(p);
      if (hit.insert(pack(key, cell->depth)).second)
        r.occupied_true_m3[static_cast<std::size_t>(cell->depth)] += std::pow(cell->size_m, 3);
    }
  }
  r.occupied_m3 = tree.volume_by_depth(CellState::occupied);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    if (!scene.objects[o].known) r.mesh_m3 += mesh_volume(scene.models[o].mesh);
  }

  // (d): behind objects.
  behind_points(views.front(), scene,
                [&](const Eigen::Vector3d& p) { r.behind_one.add(first.state_at(p)); });
  for (const auto& v : views) {
    behind_points(v, scene, [&](const Eigen::Vector3d& p) {
      if (!seen_by_some_view(p, views)) r.hidden.add(tree.state_at(p));
    });
  }
  return r;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double sum(const Levels& l) {
  double s = 0;
  for (double x : l) s += x;
  return s;
}

constexpr double kCm3 = 1e6;

void print_tables(const std::vector<SceneResult>& rs, const SceneResult& all, int views,
                  int threads) {
  std::printf(
      "Obstacle octree vs ground truth: %zu scenes (3 known + 5 clutter objects), %d RGB-D views "
      "from 0.9 m,\n"
      "default OctreeParams (finest 1 cm, threads %d), locality sphere r = 0.4 m at the "
      "target.\n\n",
      rs.size(), views, threads);
  std::printf(
      "(a, b) clutter surface samples (5 mm apart) by cell state; in empty cells inside the sphere "
      "must be 0\n");
  std::printf(
      "    points = obstacle points of all views; memory = Octree::memory_bytes (vector capacity), "
      "inner nodes\n");
  std::printf("%-7s %8s %8s %9s %8s | %8s %9s %8s %8s | %8s %10s %7s\n", "scene", "in", "in:empty",
              "in:occ", "in:unk", "out", "out:empty", "out:occ", "out:unk", "points", "memory",
              "inner");
  auto row_a = [](const char* name, const SceneResult& r) {
    std::printf(
        "%-7s %8zu %8zu %8.1f%% %7.1f%% | %8zu %8.2f%% %7.1f%% %7.1f%% | %8zu %6.0f KiB %7zu\n",
        name, r.inside.n, r.inside.empty, 100 * r.inside.share(r.inside.occupied),
        100 * r.inside.share(r.inside.unknown), r.outside.n, 100 * r.outside.share(r.outside.empty),
        100 * r.outside.share(r.outside.occupied), 100 * r.outside.share(r.outside.unknown),
        r.points, static_cast<double>(r.memory_bytes) / 1024, r.inner_nodes);
  };
  for (const auto& r : rs) row_a(std::to_string(r.seed).c_str(), r);
  row_a("all", all);

  std::printf(
      "\n(c) occupied volume (cm^3) against the clutter meshes' volume and the 1 cm surface "
      "shell;\n"
      "    occ:true = occupied volume in leaves that hold surface samples\n");
  std::printf("%-7s %10s %10s %10s %10s %10s %10s %10s\n", "scene", "occupied", "occ:true", "mesh",
              "shell1cm", "occ/mesh", "occ/shell", "leaves o/e/u");
  auto row_c = [](const char* name, const SceneResult& r) {
    const double occ = sum(r.occupied_m3), shell = r.shell_m3[octree::Octree::kMaxDepth];
    std::printf("%-7s %10.0f %10.0f %10.0f %10.0f %10.2f %10.2f %6zu/%zu/%zu\n", name, occ * kCm3,
                sum(r.occupied_true_m3) * kCm3, r.mesh_m3 * kCm3, shell * kCm3,
                r.mesh_m3 > 0 ? occ / r.mesh_m3 : 0.0, shell > 0 ? occ / shell : 0.0,
                r.counts.occupied, r.counts.empty, r.counts.unknown);
  };
  for (const auto& r : rs) row_c(std::to_string(r.seed).c_str(), r);
  row_c("all", all);

  std::printf(
      "\n(c) per depth level, all scenes (cm^3): occupied leaves of that size, of which holding "
      "samples, and\n"
      "    the cells of that size that hold surface samples (the shell a tree of only that size "
      "would occupy)\n");
  std::printf("%-6s %8s %12s %12s %12s\n", "depth", "edge", "occupied", "occ:true", "shell");
  for (int d = 0; d < kLevels; ++d) {
    const auto i = static_cast<std::size_t>(d);
    if (all.occupied_m3[i] == 0 && d < octree::Octree::kMaxDepth - 4) continue;
    const double edge_mm =
        1e3 * octree::OctreeParams{}.finest_leaf_m * std::ldexp(1.0, octree::Octree::kMaxDepth - d);
    std::printf("%-6d %6.0f mm %12.0f %12.0f %12.0f\n", d, edge_mm, all.occupied_m3[i] * kCm3,
                all.occupied_true_m3[i] * kCm3, all.shell_m3[i] * kCm3);
  }

  std::printf(
      "\n(d) points 3 cm behind the true surface on object pixels: first view alone; all views, "
      "the points\n"
      "    no view sees. Shares unknown / empty / occupied\n");
  std::printf("%-7s %7s %8s %8s %8s | %7s %8s %8s %8s\n", "scene", "n", "unknown", "empty",
              "occupied", "n", "unknown", "empty", "occupied");
  auto row_d = [](const char* name, const SceneResult& r) {
    const Shares &a = r.behind_one, &b = r.hidden;
    std::printf("%-7s %7zu %7.1f%% %7.1f%% %7.1f%% | %7zu %7.1f%% %7.1f%% %7.1f%%\n", name, a.n,
                100 * a.share(a.unknown), 100 * a.share(a.empty), 100 * a.share(a.occupied), b.n,
                100 * b.share(b.unknown), 100 * b.share(b.empty), 100 * b.share(b.occupied));
  };
  for (const auto& r : rs) row_d(std::to_string(r.seed).c_str(), r);
  row_d("all", all);

  std::printf(
      "\n(e) time per view (ms): add_view (keys, sort, depth pyramid) and build (the subdivision "
      "over all views\n"
      "    so far) after view 1, ..., %d\n",
      views);
  std::printf("%-7s %8s", "scene", "add");
  for (int k = 1; k <= views; ++k) std::printf("   build%-2d", k);
  std::printf("\n");
  auto row_e = [views](const char* name, const SceneResult& r) {
    std::printf("%-7s %8.2f", name, mean(r.add_ms));
    for (int k = 0; k < views; ++k) std::printf(" %9.2f", r.build_ms[static_cast<std::size_t>(k)]);
    std::printf("\n");
  };
  for (const auto& r : rs) row_e(std::to_string(r.seed).c_str(), r);
  row_e("mean", all);
}

void print_shares_json(const char* name, const Shares& s) {
  std::printf("\"%s\": {\"n\": %zu, \"occupied\": %zu, \"empty\": %zu, \"unknown\": %zu}", name,
              s.n, s.occupied, s.empty, s.unknown);
}

void print_levels_json(const char* name, const Levels& l) {
  std::printf("\"%s\": [", name);
  for (int d = 0; d < kLevels; ++d)
    std::printf("%s%.9g", d ? ", " : "", l[static_cast<std::size_t>(d)]);
  std::printf("]");
}

void print_json(const std::vector<SceneResult>& rs, const SceneResult& all, int views,
                int threads) {
  auto one = [](const SceneResult& r) {
    std::printf("{\"seed\": %d, \"points\": %zu, \"memory_bytes\": %zu, \"inner_nodes\": %zu, ",
                r.seed, r.points, r.memory_bytes, r.inner_nodes);
    std::printf("\"leaves\": {\"occupied\": %zu, \"empty\": %zu, \"unknown\": %zu}, ",
                r.counts.occupied, r.counts.empty, r.counts.unknown);
    print_shares_json("samples_inside", r.inside);
    std::printf(", ");
    print_shares_json("samples_outside", r.outside);
    std::printf(", ");
    print_shares_json("behind_first_view", r.behind_one);
    std::printf(", ");
    print_shares_json("hidden_all_views", r.hidden);
    std::printf(", \"mesh_volume_m3\": %.9g, ", r.mesh_m3);
    print_levels_json("occupied_m3_by_depth", r.occupied_m3);
    std::printf(", ");
    print_levels_json("occupied_with_samples_m3_by_depth", r.occupied_true_m3);
    std::printf(", ");
    print_levels_json("shell_m3_by_depth", r.shell_m3);
    std::printf(", \"add_ms\": [");
    for (std::size_t k = 0; k < r.add_ms.size(); ++k)
      std::printf("%s%.4g", k ? ", " : "", r.add_ms[k]);
    std::printf("], \"build_ms\": [");
    for (std::size_t k = 0; k < r.build_ms.size(); ++k)
      std::printf("%s%.4g", k ? ", " : "", r.build_ms[k]);
    std::printf("]}");
  };
  std::printf(
      "{\"views\": %d, \"threads\": %d, \"distance_m\": 0.9, \"sphere_radius_m\": 0.4, "
      "\"finest_leaf_m\": 0.01, \"scenes\": [",
      views, threads);
  for (std::size_t i = 0; i < rs.size(); ++i) {
    std::printf(i ? ",\n  " : "\n  ");
    one(rs[i]);
  }
  std::printf("],\n \"overall\": ");
  one(all);
  std::printf("}\n");
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 10, views = 3, threads = 0;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--scenes") == 0 && has_value)
      scenes = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--views") == 0 && has_value)
      views = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--threads") == 0 && has_value)
      threads = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--json") == 0)
      json = true;
    else {
      std::fprintf(stderr, "usage: eval_octree [--scenes N] [--views K] [--threads T] [--json]\n");
      return 2;
    }
  }
  if (scenes < 1 || views < 1 || threads < 0) {
    std::fprintf(stderr, "eval_octree: --scenes and --views must be >= 1, --threads >= 0\n");
    return 2;
  }
  std::vector<SceneResult> rs;
  SceneResult all;
  all.seed = 0;
  all.build_ms.assign(static_cast<std::size_t>(views), 0.0);
  for (int s = 1; s <= scenes; ++s) {
    rs.push_back(evaluate(s, views, threads));
    const SceneResult& r = rs.back();
    all.points += r.points;
    all.memory_bytes += r.memory_bytes / static_cast<std::size_t>(scenes);  // the means
    all.inner_nodes += r.inner_nodes / static_cast<std::size_t>(scenes);
    all.counts.occupied += r.counts.occupied;
    all.counts.empty += r.counts.empty;
    all.counts.unknown += r.counts.unknown;
    all.inside.add(r.inside);
    all.outside.add(r.outside);
    all.behind_one.add(r.behind_one);
    all.hidden.add(r.hidden);
    all.mesh_m3 += r.mesh_m3;
    for (std::size_t d = 0; d < all.occupied_m3.size(); ++d) {
      all.occupied_m3[d] += r.occupied_m3[d];
      all.occupied_true_m3[d] += r.occupied_true_m3[d];
      all.shell_m3[d] += r.shell_m3[d];
    }
    all.add_ms.insert(all.add_ms.end(), r.add_ms.begin(), r.add_ms.end());
    for (std::size_t k = 0; k < r.build_ms.size(); ++k) all.build_ms[k] += r.build_ms[k] / scenes;
  }
  if (json) {
    print_json(rs, all, views, threads);
  } else {
    print_tables(rs, all, views, threads);
  }
  return 0;
}
