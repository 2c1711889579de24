// SPDX-License-Identifier: BSD-3-Clause
// Unknown objects as bounding volumes (scene::cluster_objects, scene::VoxelPoints and the
// pipeline's use of them; seed 002 §IV-B). Checked against truth that does not come from the
// code under test:
//  - analytic point sets: boxes of known size standing on a known plane, a wall, a recognized
//    object's box;
//  - simulated tables with unknown clutter (sim::generate_scene): every view's points with the
//    scene's true table, walls and known objects; each clutter object that the views saw well
//    must get one volume whose centre is within 2 cm of the object's true centre and that holds
//    95 % of the object's visible surface — the pixels its label covers in the views, lifted
//    with the renderer's exact depth;
//  - the whole pipeline on seed 2's table (PipelineSim.*, slow under the sanitizers): the same,
//    plus no recognized object modelled twice;
//  - bad inputs: no table, NaN points, nothing at all, bad parameters.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "support/recognition_eval.h"
#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/grasp/primitives.h"
#include "wsm/scene/cluster_objects.h"
#include "wsm/scene/pipeline.h"
#include "wsm/scene/voxel_points.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace wsm::scene {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- analytic point sets ----------------------------------------------------------------------

/// The surface an overhead sensor sees of an axis-aligned box standing on z = 0 (its four sides
/// and its top, not its bottom), on a grid of `step`, world frame.
std::vector<Eigen::Vector3f> box_surface(const Eigen::Vector3d& centre_xy,
                                         const Eigen::Vector3d& size, double step) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3d lo(centre_xy.x() - size.x() / 2, centre_xy.y() - size.y() / 2, 0);
  const Eigen::Vector3d hi = lo + size;
  const auto n = [&](double len) { return static_cast<int>(std::round(len / step)); };
  for (int i = 0; i <= n(size.x()); ++i) {
    for (int j = 0; j <= n(size.y()); ++j) {
      out.emplace_back(static_cast<float>(lo.x() + i * step), static_cast<float>(lo.y() + j * step),
                       static_cast<float>(hi.z()));
    }
  }
  for (int k = 0; k <= n(size.z()); ++k) {
    const double z = lo.z() + k * step;
    for (int i = 0; i <= n(size.x()); ++i) {
      out.emplace_back(static_cast<float>(lo.x() + i * step), static_cast<float>(lo.y()),
                       static_cast<float>(z));
      out.emplace_back(static_cast<float>(lo.x() + i * step), static_cast<float>(hi.y()),
                       static_cast<float>(z));
    }
    for (int j = 0; j <= n(size.y()); ++j) {
      out.emplace_back(static_cast<float>(lo.x()), static_cast<float>(lo.y() + j * step),
                       static_cast<float>(z));
      out.emplace_back(static_cast<float>(hi.x()), static_cast<float>(lo.y() + j * step),
                       static_cast<float>(z));
    }
  }
  return out;
}

/// A 1 × 1 m table at z = 0, normal up, with its square hull.
core::Plane unit_table() {
  core::Plane t = core::Plane::from_point_normal({0, 0, 0}, {0, 0, 1});
  t.has_bounds = true;
  t.bounds.hull = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  t.bounds.area_m2 = 1;
  return t;
}

ViewPoints one_view(std::vector<Eigen::Vector3f> p) { return {std::move(p), {}}; }

/// The points of `points` that lie outside `o`'s volume by more than `tolerance_m`.
std::size_t outside(const ModelObject& o, const std::vector<Eigen::Vector3d>& points,
                    double tolerance_m) {
  std::size_t n = 0;
  const core::Pose T_object_world = o.T_world_object.inverse();
  for (const Eigen::Vector3d& p : points)
    n += grasp::signed_distance(*o.volume, T_object_world * p) > tolerance_m ? 1 : 0;
  return n;
}

TEST(ClusterObjects, TwoBoxesOnATableGiveTwoBoxesOfTheirSize) {
  // A 6 × 4 × 10 cm box at (0.1, 0) and an 8 × 8 × 5 cm one at (-0.2, 0.1), 2 mm grid: two
  // clusters (26 cm apart), each an upright box of its size (within a voxel), standing on the
  // table (centre at half its height).
  std::vector<Eigen::Vector3f> points = box_surface({0.1, 0, 0}, {0.06, 0.04, 0.10}, 0.002);
  const std::vector<Eigen::Vector3f> b = box_surface({-0.2, 0.1, 0}, {0.08, 0.08, 0.05}, 0.002);
  points.insert(points.end(), b.begin(), b.end());
  const ClusterObjects r = cluster_objects(one_view(points), unit_table(), {}, {}, 7);
  ASSERT_TRUE(r.stats.status.ok()) << r.stats.status.detail;
  ASSERT_EQ(r.objects.size(), 2u);
  const struct {
    Eigen::Vector3d centre, size;
  } truth[] = {{{0.1, 0, 0.05}, {0.06, 0.04, 0.10}}, {{-0.2, 0.1, 0.025}, {0.08, 0.08, 0.05}}};
  for (std::size_t k = 0; k < 2; ++k) {
    const ModelObject& o = r.objects[k];
    EXPECT_EQ(o.id, 7 + static_cast<int>(k));
    EXPECT_EQ(o.name, "cluster_" + std::to_string(k));
    EXPECT_FALSE(o.known);
    EXPECT_FALSE(o.target);
    ASSERT_TRUE(o.volume.has_value());
    EXPECT_TRUE(o.volume->T_frame_primitive.isApprox(core::Pose::Identity()))
        << "the volume is in the object frame";
    EXPECT_FALSE(o.mesh.empty());
    EXPECT_EQ(o.provenance.source, "measured");
    EXPECT_EQ(o.provenance.views, 1);
    EXPECT_EQ(o.provenance.first_view, 0);
    EXPECT_EQ(o.provenance.last_view, 0);
    EXPECT_GT(o.provenance.points, 40u);
    EXPECT_GT(o.provenance.confidence, 0.0);
    EXPECT_LE(o.provenance.confidence, 1.0);
    // Largest first: the tall box has more surface. Which truth a volume is: the nearer.
    const auto& t =
        (o.T_world_object.translation() - truth[0].centre).norm() < 0.05 ? truth[0] : truth[1];
    EXPECT_LT((o.T_world_object.translation() - t.centre).norm(), 0.003)
        << o.name << " at " << o.T_world_object.translation().transpose();
    EXPECT_EQ(o.volume->type, grasp::PrimitiveType::box) << o.name;
    // The box's edges (sorted, as its x and y may come either way) within a voxel of the truth.
    Eigen::Vector3d got = o.volume->size, want = t.size;
    std::sort(got.data(), got.data() + 2);
    std::sort(want.data(), want.data() + 2);
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 0.005)
        << o.name << ": " << got.transpose() << " vs " << want.transpose();
    // Its fitted surface, where grasps are planned: the same box inside it, on the truth too.
    ASSERT_TRUE(o.surface.has_value());
    EXPECT_EQ(o.surface->type, o.volume->type);
    Eigen::Vector3d surface = o.surface->size;
    std::sort(surface.data(), surface.data() + 2);
    EXPECT_TRUE((surface.array() <= got.array() + 1e-9).all()) << surface.transpose();
    EXPECT_LT((surface - want).cwiseAbs().maxCoeff(), 0.005)
        << o.name << ": " << surface.transpose() << " vs " << want.transpose();
    EXPECT_LT(o.surface->T_frame_primitive.translation().head<2>().norm(), 0.003);
    // z of the object frame along the table normal.
    EXPECT_GT(o.T_world_object.linear().col(2).z(), 0.999);
  }
  EXPECT_EQ(r.stats.clusters, 2u);
  EXPECT_EQ(r.stats.volume_ms.size(), 2u);
}

TEST(ClusterObjects, TableWallAndKnownObjectGiveNoCluster) {
  // The table's own points (1 mm noise-free layer), a wall standing at y = 0.45 and a recognized
  // 6 × 6 × 12 cm object's surface: nothing is unknown. The box beside them is.
  const core::Plane table = unit_table();
  std::vector<Eigen::Vector3f> points;
  for (double x = -0.4; x <= 0.4; x += 0.004) {
    for (double y = -0.4; y <= 0.4; y += 0.004)
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.003f);
  }
  core::Plane wall = core::Plane::from_point_normal({0, 0.45, 0}, {0, -1, 0});
  wall.has_bounds = true;
  wall.bounds.hull = {{-0.5, 0.45, 0}, {0.5, 0.45, 0}, {0.5, 0.45, 0.6}, {-0.5, 0.45, 0.6}};
  for (double x = -0.4; x <= 0.4; x += 0.004) {
    for (double z = 0.0; z <= 0.4; z += 0.004)
      points.emplace_back(static_cast<float>(x), 0.452f, static_cast<float>(z));
  }
  const std::vector<Eigen::Vector3f> mug = box_surface({-0.2, -0.1, 0}, {0.06, 0.06, 0.12}, 0.002);
  points.insert(points.end(), mug.begin(), mug.end());
  ModelObject known;
  known.name = "mug";
  known.T_world_object = core::Pose::Identity();
  known.T_world_object.translation() = Eigen::Vector3d(-0.2, -0.1, 0.06);
  // Its model 5 mm off the measured surface on each side: what a recognized pose leaves.
  known.mesh.vertices = {{-0.025f, -0.025f, -0.055f}, {0.025f, 0.025f, 0.055f}};
  known.mesh.triangles = {};
  const std::vector<Eigen::Vector3f> other = box_surface({0.2, -0.1, 0}, {0.05, 0.05, 0.08}, 0.002);
  points.insert(points.end(), other.begin(), other.end());
  // The wall's hull run clockwise seen from its normal (a plane turned to face the cameras).
  core::Plane flipped = wall;
  std::reverse(flipped.bounds.hull.begin(), flipped.bounds.hull.end());
  for (const core::Plane& w : {wall, flipped}) {
    const ClusterObjects r =
        cluster_objects(one_view(points), table, std::span<const core::Plane>(&w, 1),
                        std::span<const ModelObject>(&known, 1), 0);
    ASSERT_EQ(r.objects.size(), 1u) << r.stats.status.detail;
    EXPECT_LT((r.objects[0].T_world_object.translation() - Eigen::Vector3d(0.2, -0.1, 0.04)).norm(),
              0.003);
    EXPECT_GT(r.stats.on_planes, 1000u) << "the wall's points";
    EXPECT_GT(r.stats.on_known, 1000u) << "the recognized object's points";
    EXPECT_GT(r.stats.off_table, 1000u) << "the table's own points";
  }
  // Without the wall and the known object both become clusters (the wall's foot stands on the
  // table's hull).
  const ClusterObjects all = cluster_objects(one_view(points), table, {}, {}, 0);
  EXPECT_EQ(all.objects.size(), 3u);
}

TEST(ClusterObjects, NeighboursTwoCentimetresApartStaySeparate) {
  // Two boxes whose facing sides are 2 cm apart (as close as the sim places objects, 1.5 cm
  // between footprint circles): two volumes, each holding its own box's points only.
  const std::vector<Eigen::Vector3f> a = box_surface({0, 0, 0}, {0.06, 0.06, 0.10}, 0.002);
  const std::vector<Eigen::Vector3f> b = box_surface({0.08, 0, 0}, {0.06, 0.06, 0.10}, 0.002);
  std::vector<Eigen::Vector3f> points = a;
  points.insert(points.end(), b.begin(), b.end());
  const ClusterObjects r = cluster_objects(one_view(points), unit_table(), {}, {}, 0);
  ASSERT_EQ(r.objects.size(), 2u);
  for (const ModelObject& o : r.objects) {
    EXPECT_LT(o.volume->size.x() * o.volume->size.y(), 0.0045) << "a volume holding both boxes";
  }
}

TEST(ClusterObjects, PiecesOverOneFootprintAreOneVolume) {
  // A 6 × 6 × 10 cm box whose sides were not measured between 5 and 9.5 cm up (a dark band):
  // its top and the lower sides are 4.5 cm apart, two pieces for the 1.5 cm linkage, but the
  // top's footprint covers the sides': one box of the whole size.
  std::vector<Eigen::Vector3f> points = box_surface({0, 0, 0}, {0.06, 0.06, 0.10}, 0.002);
  std::erase_if(points, [](const Eigen::Vector3f& p) { return p.z() > 0.05f && p.z() < 0.095f; });
  const ClusterObjects r = cluster_objects(one_view(points), unit_table(), {}, {}, 0);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_LT((r.objects[0].T_world_object.translation() - Eigen::Vector3d(0, 0, 0.05)).norm(),
            0.003);
  EXPECT_NEAR(r.objects[0].volume->size.z(), 0.10, 0.004);
  EXPECT_NEAR(r.objects[0].volume->size.x() * r.objects[0].volume->size.y(), 0.0036, 0.0005);
}

TEST(ClusterObjects, ViewsOfTheVoxelsAreTheProvenance) {
  VoxelPoints grid;
  const std::vector<Eigen::Vector3f> box = box_surface({0, 0, 0}, {0.05, 0.05, 0.05}, 0.002);
  grid.add(box, 2);
  grid.add(box, 5);
  const ClusterObjects r = cluster_objects(grid.points(), unit_table(), {}, {}, 0);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].provenance.first_view, 2);
  EXPECT_EQ(r.objects[0].provenance.last_view, 5);
  EXPECT_EQ(r.objects[0].provenance.views, 2);
}

// ---- simulated tables
// ----------------------------------------------------------------------------

/// What the views measured of each scene object: the pixels its label covers where the sensor
/// gave a depth, lifted with the renderer's exact depth into the world (the object's true
/// surface that was measured), their count on the clustering's voxels, and the true centre (its
/// mesh's box at its true pose).
struct Visible {
  std::vector<Eigen::Vector3d> points;
  std::size_t voxels = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  /// Some view holds the whole object in its frame (none of its pixels on the image's border): an
  /// object the frames cut is measured only in part, and no volume can know its true centre.
  bool in_frame = false;
};

std::vector<Visible> visible_surfaces(const sim::Scene& scene,
                                      const std::vector<sim::SensorFrame>& frames) {
  std::vector<Visible> out(scene.objects.size());
  for (const sim::SensorFrame& f : frames) {
    const core::Cloud exact = core::cloud_from_depth(f.true_depth, f.camera);
    const core::Cloud measured = core::cloud_from_depth(f.depth, f.camera);
    std::vector<int> seen(out.size(), 0);  // 0 not seen, 1 seen, 2 seen on the border
    for (std::size_t i = 0; i < exact.size(); ++i) {
      const std::uint32_t label = f.labels.data[i];
      if (label < sim::kFirstObjectLabel || !exact.is_finite(i)) continue;
      const std::size_t k = label - sim::kFirstObjectLabel;
      if (k >= out.size()) continue;
      const std::size_t u = i % exact.width, v = i / exact.width;
      const bool border = u == 0 || v == 0 || u + 1 == exact.width || v + 1 == exact.height;
      seen[k] = std::max(seen[k], border ? 2 : 1);
      if (!measured.is_finite(i)) continue;  // the sensor gave nothing there: not measured
      out[k].points.push_back(f.T_world_camera * exact.positions[i].cast<double>());
    }
    for (std::size_t k = 0; k < out.size(); ++k) out[k].in_frame = out[k].in_frame || seen[k] == 1;
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    ViewPoints v;
    for (const Eigen::Vector3d& p : out[k].points) v.positions.push_back(p.cast<float>());
    out[k].voxels = voxel_downsample(v).positions.size();
    const core::Bounds3 b = scene.models[k].mesh.bounds();
    out[k].centre = scene.objects[k].T_world_object * (0.5 * (b.min + b.max));
  }
  return out;
}

/// Every view's measured points (noisy depth, true camera poses) in the world, NaN where the
/// sensor gave nothing, each with its view: one cloud of the views as they came.
ViewPoints measured_points(const std::vector<sim::SensorFrame>& frames) {
  ViewPoints out;
  for (std::size_t v = 0; v < frames.size(); ++v) {
    const core::Cloud c = core::cloud_from_depth(frames[v].depth, frames[v].camera);
    for (const Eigen::Vector3f& p : c.positions) {
      out.positions.push_back((frames[v].T_world_camera * p.cast<double>()).cast<float>());
      out.views.push_back(std::uint64_t{1} << v);
    }
  }
  return out;
}

// A clutter object is seen well enough for a volume from this many voxels of its surface (2.5
// times the clusters' minimum; less is a sliver behind a neighbour), when a view holds all of it.
constexpr std::size_t kEnoughVoxels = 100;
// Measured points are voxel means (an extreme point is pulled in by up to half a voxel) with
// the sensor's noise: the true surface may lie this far outside a volume that holds them all.
constexpr double kContainTolerance_m = 0.003;

/// How the clusters of one model compare with the truth.
struct Score {
  int clutter = 0;        ///< clutter objects on the table
  int with_volume = 0;    ///< ... that own at least one volume
  int enough = 0;         ///< clutter objects seen in kEnoughVoxels or more
  int one_volume = 0;     ///< ... of which modelled by exactly one volume
  int false_volumes = 0;  ///< volumes holding no scene object's visible surface
  int duplicates = 0;     ///< volumes of a recognized object (or one given as known)
  std::vector<double> centre_m, contained;  ///< per clutter object with one volume
  std::vector<double> contained_strictly;   ///< ... with no tolerance: inside or on the volume
  std::vector<std::string> failures;
};

/// `objects`: the model's clusters (volume set); `recognized[k]`: scene object k is in the model
/// as a known object, so no volume may be its.
Score score(const sim::Scene& scene, const std::vector<Visible>& visible,
            const std::vector<const ModelObject*>& clusters, const std::vector<bool>& recognized) {
  Score s;
  // Each volume belongs to the scene object whose visible surface it holds most of.
  std::vector<std::vector<const ModelObject*>> owned(scene.objects.size());
  for (const ModelObject* o : clusters) {
    std::size_t best = 0, owner = scene.objects.size();
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      const std::size_t in =
          visible[k].points.size() - outside(*o, visible[k].points, kContainTolerance_m);
      if (in > best) best = in, owner = k;
    }
    if (owner == scene.objects.size()) {
      ++s.false_volumes;
      s.failures.push_back(o->name + " at " + std::to_string(o->T_world_object.translation().x()) +
                           ", " + std::to_string(o->T_world_object.translation().y()) +
                           " holds no object");
      continue;
    }
    owned[owner].push_back(o);
    if (recognized[owner]) {
      ++s.duplicates;
      s.failures.push_back(o->name + " models " + scene.objects[owner].model + " a second time");
    }
  }
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    if (scene.objects[k].known) continue;
    ++s.clutter;
    s.with_volume += owned[k].empty() ? 0 : 1;
    if (visible[k].voxels < kEnoughVoxels || !visible[k].in_frame) continue;
    ++s.enough;
    if (owned[k].size() != 1) {
      s.failures.push_back(scene.objects[k].model + " (" + std::to_string(visible[k].voxels) +
                           " voxels seen) has " + std::to_string(owned[k].size()) + " volumes");
      continue;
    }
    ++s.one_volume;
    const ModelObject& o = *owned[k].front();
    s.centre_m.push_back((o.T_world_object.translation() - visible[k].centre).norm());
    s.contained.push_back(1.0 -
                          static_cast<double>(outside(o, visible[k].points, kContainTolerance_m)) /
                              static_cast<double>(visible[k].points.size()));
    s.contained_strictly.push_back(1.0 - static_cast<double>(outside(o, visible[k].points, 0.0)) /
                                             static_cast<double>(visible[k].points.size()));
    if (s.centre_m.back() > 0.02 || s.contained.back() < 0.95) {
      std::ostringstream why;
      const core::Bounds3 b = scene.models[k].mesh.bounds();
      why << scene.objects[k].model << " (size " << (b.max - b.min).transpose() << "): " << o.name
          << " (" << grasp::to_string(o.volume->type) << ", size " << o.volume->size.transpose()
          << ") centre off by "
          << (o.T_world_object.translation() - visible[k].centre).transpose() * 1000
          << " mm, holds " << s.contained.back() * 100 << " % of its visible surface ("
          << visible[k].voxels << " voxels)";
      s.failures.push_back(why.str());
    }
  }
  return s;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// One simulated table: the scene, its views, what they saw of each object, and the inputs of
/// cluster_objects — every measured point of the views (the table, the floor and the wall
/// included) and the scene's true table, other planes and known objects.
struct SimTable {
  std::uint64_t seed = 0;
  sim::Scene scene;
  std::vector<sim::SensorFrame> frames;
  std::vector<Visible> visible;
  ViewPoints points;
  core::Plane table;
  std::vector<core::Plane> others;
  std::vector<ModelObject> known;
  std::vector<bool> is_known;
  int first_id = 0;
};

/// Five tables (seeds 2-6), three known objects and four clutter each, three RGB-D views from
/// 1 m as `wsm sim --distance 1` renders them (from the default 0.75 m the frames cut most of the
/// clutter at the table's ends); made once per process.
const std::vector<SimTable>& sim_tables() {
  static const std::vector<SimTable> tables = [] {
    std::vector<SimTable> out;
    for (const std::uint64_t seed : {2u, 3u, 4u, 5u, 6u}) {
      SimTable t;
      t.seed = seed;
      t.scene = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 4});
      {
        render::Renderer renderer;
        sim::SceneRenderer sr(renderer, t.scene);
        t.frames = sim::target_views(sr, t.scene, 3, sim::SensorParams{}, 1.0, seed);
      }
      t.visible = visible_surfaces(t.scene, t.frames);
      t.points = measured_points(t.frames);
      const test::ScratchDir dir;
      sim::write_sim_output(dir.path(), t.scene, {}, {});
      const WorkspaceModel truth = load_sim_ground_truth(dir.path());
      for (const ModelPlane& p : truth.planes) {
        if (p.name == "table") {
          t.table = p.plane;
        } else {
          t.others.push_back(p.plane);
        }
      }
      for (const ModelObject& o : truth.objects) {
        if (o.known) t.known.push_back(o);
      }
      for (const sim::SceneObject& o : t.scene.objects) t.is_known.push_back(o.known);
      t.first_id = static_cast<int>(truth.objects.size());
      out.push_back(std::move(t));
    }
    return out;
  }();
  return tables;
}

/// The scores of cluster_objects with `params` over the five tables.
struct Totals {
  int clutter = 0, with_volume = 0, enough = 0, one = 0, false_volumes = 0, duplicates = 0;
  std::vector<double> centre, contained, contained_strictly, volume_ms, total_ms, clustering_ms;
  std::vector<std::string> failures;
  void print(const char* what) const {
    std::printf(
        "%s: %d clutter objects, %d with a volume; seen well (in a frame, %zu voxels): %d, with "
        "one volume: "
        "%d; false volumes %d, duplicates %d; centre error mean "
        "%.1f mm, worst %.1f mm; measured surface held (3 mm): mean %.1f %%, least %.1f %% (0 mm: "
        "mean %.1f %%); "
        "%zu volumes, %.2f ms "
        "each (mean), %.1f ms per call (mean, %.1f ms of it before the volumes)\n",
        what, clutter, with_volume, kEnoughVoxels, enough, one, false_volumes, duplicates,
        1000 * mean(centre),
        1000 * (centre.empty() ? 0.0 : *std::max_element(centre.begin(), centre.end())),
        100 * mean(contained),
        100 * (contained.empty() ? 0.0 : *std::min_element(contained.begin(), contained.end())),
        100 * mean(contained_strictly), volume_ms.size(), mean(volume_ms), mean(total_ms),
        mean(clustering_ms));
  }
};

Totals run_tables(const ClusterObjectParams& params) {
  Totals t;
  for (const SimTable& table : sim_tables()) {
    const ClusterObjects r = cluster_objects(table.points, table.table, table.others, table.known,
                                             table.first_id, params);
    if (!r.stats.status.ok())
      t.failures.push_back("seed " + std::to_string(table.seed) + ": " + r.stats.status.detail);
    std::vector<const ModelObject*> clusters;
    for (const ModelObject& o : r.objects) clusters.push_back(&o);
    const Score s = score(table.scene, table.visible, clusters, table.is_known);
    for (const std::string& f : s.failures)
      t.failures.push_back("seed " + std::to_string(table.seed) + ": " + f);
    if (s.enough < 2) {
      t.failures.push_back("seed " + std::to_string(table.seed) + ": the views see " +
                           std::to_string(s.enough) +
                           " clutter objects well, too few for the test to mean much");
    }
    t.clutter += s.clutter;
    t.with_volume += s.with_volume;
    t.enough += s.enough;
    t.one += s.one_volume;
    t.false_volumes += s.false_volumes;
    t.duplicates += s.duplicates;
    t.centre.insert(t.centre.end(), s.centre_m.begin(), s.centre_m.end());
    t.contained.insert(t.contained.end(), s.contained.begin(), s.contained.end());
    t.contained_strictly.insert(t.contained_strictly.end(), s.contained_strictly.begin(),
                                s.contained_strictly.end());
    t.volume_ms.insert(t.volume_ms.end(), r.stats.volume_ms.begin(), r.stats.volume_ms.end());
    t.total_ms.push_back(r.stats.total_ms);
    t.clustering_ms.push_back(r.stats.clustering_ms);
  }
  return t;
}

TEST(ClusterObjectsSim, ClutterOnFiveTablesGetsOneVolumeEach) {
  const Totals t = run_tables({});
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
  EXPECT_EQ(t.one, t.enough);
  EXPECT_EQ(t.false_volumes, 0);
  EXPECT_EQ(t.duplicates, 0);
  t.print("five tables");
}

/// seed 2's default table (3 known objects, 3 clutter), its three RGB-D views, the pipeline's
/// model with the catalog database and the scene's target.
struct PipelineCase {
  sim::Scene scene;
  std::vector<sim::SensorFrame> frames;
  WorkspaceModel model;
  FinishReport report;
};

const PipelineCase& pipeline_case() {
  static const PipelineCase c = [] {
    PipelineCase s;
    s.scene = sim::generate_scene({.seed = 2});
    {
      render::Renderer renderer;
      sim::SceneRenderer sr(renderer, s.scene);
      s.frames = sim::target_views(sr, s.scene, 3, sim::SensorParams{}, 0.75, 2);
    }
    ModelBuilder builder(test::catalog_database(),
                         TargetChoice{s.scene.target().model, std::nullopt});
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      const sim::SensorFrame& f = s.frames[i];
      PipelineView v;
      v.name = "view_" + std::to_string(i);
      v.cloud = core::cloud_from_rgbd(f.depth, f.color, f.camera);
      v.image = f.color;
      v.camera = f.camera;
      v.T_world_camera = f.T_world_camera;
      (void)builder.add_view(std::move(v));
    }
    s.model = builder.finish(&s.report);
    return s;
  }();
  return c;
}

TEST(PipelineSim, UnknownClutterBecomesBoundingVolumes) {
  const PipelineCase& c = pipeline_case();
  const WorkspaceModel& m = c.model;
  EXPECT_TRUE(c.report.clusters.status.ok()) << c.report.clusters.status.detail;
  EXPECT_GT(c.report.unknown_voxels, 0u);
  EXPECT_EQ(c.report.unknown_dropped, 0u) << "three views fit the voxel bound";
  // Which scene objects the model recognized: a known object of its name within 3 cm.
  std::vector<bool> recognized(c.scene.objects.size(), false);
  std::vector<const ModelObject*> clusters;
  std::size_t first_cluster = m.objects.size();
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    const ModelObject& o = m.objects[i];
    EXPECT_EQ(m.find_object(o.id), static_cast<int>(i)) << "ids are unique";
    if (o.known) {
      EXPECT_LT(i, first_cluster) << "the recognized objects come first";
      EXPECT_FALSE(o.volume.has_value());
      for (std::size_t k = 0; k < c.scene.objects.size(); ++k) {
        const sim::SceneObject& t = c.scene.objects[k];
        if (t.model == o.name &&
            (t.T_world_object.translation() - o.T_world_object.translation()).norm() < 0.03) {
          recognized[k] = true;
        }
      }
      continue;
    }
    first_cluster = std::min(first_cluster, i);
    ASSERT_TRUE(o.volume.has_value()) << o.name;
    EXPECT_EQ(o.name.rfind("cluster_", 0), 0u) << o.name;
    EXPECT_EQ(o.provenance.source, "measured");
    EXPECT_GE(o.provenance.views, 1);
    EXPECT_LE(o.provenance.last_view, 2);
    EXPECT_FALSE(o.target) << "the target is the recognized " << c.scene.target().model;
    clusters.push_back(&o);
  }
  ASSERT_FALSE(clusters.empty()) << "no cluster in the model; " << c.report.clusters.status.detail;
  EXPECT_EQ(c.report.clusters.clusters, clusters.size());
  const Score s = score(c.scene, visible_surfaces(c.scene, c.frames), clusters, recognized);
  for (const std::string& f : s.failures) ADD_FAILURE() << f;
  EXPECT_GE(s.enough, 2);
  EXPECT_EQ(s.one_volume, s.enough);
  EXPECT_EQ(s.duplicates, 0);
  int known_recognized = 0;
  for (std::size_t k = 0; k < recognized.size(); ++k) known_recognized += recognized[k] ? 1 : 0;
  std::printf(
      "pipeline, seed 2: %zu volumes, %d of %d clutter objects with one, %d of %d seen well with "
      "one, %d of 3 "
      "known objects "
      "recognized (none modelled twice: %d duplicates); centre error mean %.1f mm; held %.1f %%; "
      "clustering %.1f ms of which volumes %.2f ms each; %zu voxels kept\n",
      clusters.size(), s.with_volume, s.clutter, s.one_volume, s.enough, known_recognized,
      s.duplicates, 1000 * mean(s.centre_m), 100 * mean(s.contained), c.report.clusters.total_ms,
      mean(c.report.clusters.volume_ms), c.report.unknown_voxels);
}

TEST(PipelineSim, TargetPointOnAClusterMakesItTheTarget) {
  // No database: every object on seed 2's table is a cluster; the target point is a clutter
  // object's true centre, which the volume of that object holds.
  const PipelineCase& c = pipeline_case();
  std::size_t clutter = c.scene.objects.size();
  for (std::size_t k = 0; k < c.scene.objects.size(); ++k) {
    if (!c.scene.objects[k].known) clutter = k;
  }
  ASSERT_LT(clutter, c.scene.objects.size());
  const std::vector<Visible> visible = visible_surfaces(c.scene, c.frames);
  TargetChoice target;
  target.point = visible[clutter].centre;
  ModelBuilder builder({}, target);
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    const sim::SensorFrame& f = c.frames[i];
    PipelineView v;
    v.name = "view_" + std::to_string(i);
    v.cloud = core::cloud_from_depth(f.depth, f.camera);
    v.camera = f.camera;
    v.T_world_camera = f.T_world_camera;
    (void)builder.add_view(std::move(v));
  }
  FinishReport fr;
  const WorkspaceModel m = builder.finish(&fr);
  const ModelObject* t = nullptr;
  for (const ModelObject& o : m.objects) {
    EXPECT_FALSE(o.known) << "nothing is recognized without a database";
    if (o.target) t = &o;
  }
  ASSERT_NE(t, nullptr) << m.objects.size() << " clusters, none the target";
  EXPECT_LT((t->T_world_object.translation() - visible[clutter].centre).norm(), 0.02);
  EXPECT_EQ(fr.locality_source, "target");
  ASSERT_TRUE(m.locality.has_value());
  EXPECT_LT((m.locality->centre - visible[clutter].centre).norm(), 0.02);
}

// ---- bad inputs --------------------------------------------------------------------------------

TEST(ClusterObjectsInputs, EmptyNanAndBelowTheTableGiveNoVolumeWithAStatus) {
  const ClusterObjects empty = cluster_objects({}, unit_table(), {}, {}, 0);
  EXPECT_TRUE(empty.objects.empty());
  EXPECT_EQ(empty.stats.status.code, core::StatusCode::too_few_points);
  EXPECT_FALSE(empty.stats.status.detail.empty());

  std::vector<Eigen::Vector3f> nan(
      500, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  nan.emplace_back(std::numeric_limits<float>::infinity(), 0.f, 0.1f);
  const ClusterObjects r = cluster_objects(one_view(nan), unit_table(), {}, {}, 0);
  EXPECT_TRUE(r.objects.empty());
  EXPECT_EQ(r.stats.status.code, core::StatusCode::too_few_points);
  EXPECT_EQ(r.stats.non_finite, 501u);
  EXPECT_EQ(r.stats.points, 0u);
  // The same, without the voxel merge.
  ClusterObjectParams raw;
  raw.voxel_m = 0;
  EXPECT_EQ(cluster_objects(one_view(nan), unit_table(), {}, {}, 0, raw).stats.non_finite, 501u);

  // A box below the table (the normal pointing away from it) is no object on it.
  std::vector<Eigen::Vector3f> below = box_surface({0, 0, 0}, {0.05, 0.05, 0.05}, 0.002);
  for (Eigen::Vector3f& p : below) p.z() -= 0.2f;
  const ClusterObjects under = cluster_objects(one_view(below), unit_table(), {}, {}, 0);
  EXPECT_TRUE(under.objects.empty());
  EXPECT_EQ(under.stats.status.code, core::StatusCode::too_few_points);

  // A few scattered points: no cluster of 40 voxels.
  std::vector<Eigen::Vector3f> sparse;
  for (int i = 0; i < 30; ++i)
    sparse.emplace_back(-0.4f + 0.025f * static_cast<float>(i), 0.f, 0.05f);
  const ClusterObjects few = cluster_objects(one_view(sparse), unit_table(), {}, {}, 0);
  EXPECT_TRUE(few.objects.empty());
  EXPECT_EQ(few.stats.status.code, core::StatusCode::not_found);
  EXPECT_NE(few.stats.status.detail.find("no cluster"), std::string::npos)
      << few.stats.status.detail;

  // Non-finite points among a box's are skipped; the box is still found.
  std::vector<Eigen::Vector3f> mixed = box_surface({0, 0, 0}, {0.05, 0.05, 0.05}, 0.002);
  mixed.insert(mixed.begin() + 10, 20,
               Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const ClusterObjects m = cluster_objects(one_view(mixed), unit_table(), {}, {}, 0);
  EXPECT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.stats.non_finite, 20u);
}

TEST(ClusterObjectsInputs, BadTableViewsAndParametersThrow) {
  const ViewPoints box = one_view(box_surface({0, 0, 0}, {0.05, 0.05, 0.05}, 0.002));
  core::Plane nan_table = unit_table();
  nan_table.normal = Eigen::Vector3d(0, kNaN, 1);
  EXPECT_THROW_WITH(cluster_objects(box, nan_table, {}, {}, 0), std::invalid_argument,
                    "table plane");
  core::Plane zero = unit_table();
  zero.normal = Eigen::Vector3d::Zero();
  EXPECT_THROW_WITH(cluster_objects(box, zero, {}, {}, 0), std::invalid_argument, "table plane");
  core::Plane far = unit_table();
  far.offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cluster_objects(box, far, {}, {}, 0), std::invalid_argument);
  ViewPoints odd = box;
  odd.views.assign(3, 1);
  EXPECT_THROW_WITH(cluster_objects(odd, unit_table(), {}, {}, 0), std::invalid_argument,
                    "view masks");
  ClusterObjectParams p;
  p.clustering.tolerance_m = 0;
  EXPECT_THROW_WITH(cluster_objects(box, unit_table(), {}, {}, 0, p), std::invalid_argument,
                    "tolerance_m");
  p = {};
  p.min_height_m = 0.6;
  EXPECT_THROW_WITH(cluster_objects(box, unit_table(), {}, {}, 0, p), std::invalid_argument,
                    "min_height_m");
  p = {};
  p.voxel_m = kNaN;
  EXPECT_THROW_WITH(cluster_objects(box, unit_table(), {}, {}, 0, p), std::invalid_argument,
                    "voxel_m");
  p = {};
  p.clustering.min_points = 5;
  EXPECT_THROW_WITH(cluster_objects(box, unit_table(), {}, {}, 0, p), std::invalid_argument,
                    "min_points");
  p = {};
  p.mesh_segments = 2;
  EXPECT_THROW_WITH(cluster_objects(box, unit_table(), {}, {}, 0, p), std::invalid_argument,
                    "mesh_segments");
}

const core::PinholeCamera kSmallCam{60, 60, 31.5, 23.5, 64, 48, 0.1, 10.0};

/// A tiny view of a wall 1 m away, the camera looking level along world +y (x right, y down
/// = world −z): the wall is vertical, and there is no table anywhere.
PipelineView wall_view() {
  PipelineView v;
  v.name = "wall";
  v.cloud =
      core::cloud_from_depth(core::ImageF32(kSmallCam.width, kSmallCam.height, 1, 1.0f), kSmallCam);
  v.camera = kSmallCam;
  core::Pose T = core::Pose::Identity();
  T.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  v.T_world_camera = T;
  return v;
}

TEST(PipelineInputs, NoTableGivesNoClustersAndSaysWhy) {
  ModelBuilder b({}, {});
  (void)b.add_view(wall_view());
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_TRUE(m.objects.empty());
  EXPECT_EQ(fr.clusters.status.code, core::StatusCode::not_found);
  EXPECT_NE(fr.clusters.status.detail.find("no table"), std::string::npos)
      << fr.clusters.status.detail;
  // No view at all: the same.
  ModelBuilder none({}, {});
  FinishReport fr2;
  (void)none.finish(&fr2);
  EXPECT_EQ(fr2.clusters.status.code, core::StatusCode::not_found);
}

TEST(PipelineInputs, UnknownObjectsOffAndBadClusterParameters) {
  PipelineParams p;
  p.unknown_objects = false;
  ModelBuilder b({}, {}, p);
  (void)b.add_view(wall_view());
  FinishReport fr;
  (void)b.finish(&fr);
  EXPECT_NE(fr.clusters.status.detail.find("off"), std::string::npos) << fr.clusters.status.detail;
  p = {};
  p.clusters.voxel_m = 0;
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "voxel_m");
  p = {};
  p.cluster_target_distance_m = -1;
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "cluster_target_distance_m");
  p = {};
  p.unknown_max_voxels = 0;
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "max_voxels");
  // Off, the cluster parameters are not used.
  p.unknown_objects = false;
  EXPECT_NO_THROW(ModelBuilder({}, {}, p));
}

TEST(VoxelPoints, MeansPerVoxelWithTheirViewsInGridOrder) {
  // Voxels of 1 cm: (0.001, 0.002, 0.003) and (0.009, 0.008, 0.007) share voxel (0, 0, 0) and
  // average to (0.005, 0.005, 0.005); (-0.005, 0, 0) is voxel (-1, 0, 0), before it in x.
  VoxelPoints grid({.voxel_m = 0.01, .max_voxels = 2});
  const std::vector<Eigen::Vector3f> a = {{0.001f, 0.002f, 0.003f}, {-0.005f, 0.f, 0.f}};
  const std::vector<Eigen::Vector3f> b = {{0.009f, 0.008f, 0.007f},
                                          {0.5f, 0.5f, 0.5f},  // a third voxel: beyond max_voxels
                                          {std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f},
                                          {1e5f, 0.f, 0.f}};  // beyond ±2^20 voxels of 1 cm
  grid.add(a, 0);
  grid.add(b, 70);  // views past 63 share bit 63
  EXPECT_EQ(grid.voxels(), 2u);
  EXPECT_EQ(grid.added(), 3u);
  EXPECT_EQ(grid.dropped(), 1u);
  EXPECT_EQ(grid.skipped(), 2u);
  const ViewPoints p = grid.points();
  ASSERT_EQ(p.positions.size(), 2u);
  ASSERT_EQ(p.views.size(), 2u);
  EXPECT_LT((p.positions[0] - Eigen::Vector3f(-0.005f, 0.f, 0.f)).norm(), 1e-7f);
  EXPECT_EQ(p.views[0], 1u);
  EXPECT_LT((p.positions[1] - Eigen::Vector3f(0.005f, 0.005f, 0.005f)).norm(), 1e-6f);
  EXPECT_EQ(p.views[1], 1u | (std::uint64_t{1} << 63));
  // Merging the merged points again on the same grid changes nothing.
  const ViewPoints again = voxel_downsample(p, {.voxel_m = 0.01});
  ASSERT_EQ(again.positions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((again.positions[i] - p.positions[i]).norm(), 1e-7f);
    EXPECT_EQ(again.views[i], p.views[i]);
  }
}

TEST(VoxelPoints, BadParametersThrow) {
  EXPECT_THROW_WITH(VoxelPoints({.voxel_m = 0}), std::invalid_argument, "voxel_m");
  EXPECT_THROW_WITH(VoxelPoints({.voxel_m = kNaN}), std::invalid_argument, "voxel_m");
  EXPECT_THROW_WITH(VoxelPoints({.voxel_m = 0.01, .max_voxels = 0}), std::invalid_argument,
                    "max_voxels");
  VoxelPoints grid;
  const std::vector<Eigen::Vector3f> one = {{0.f, 0.f, 0.f}};
  EXPECT_THROW_WITH(grid.add(one, -1), std::invalid_argument, "view=-1");
  EXPECT_THROW_WITH(grid.add(ViewPoints{one, {1, 2}}), std::invalid_argument, "view masks");
}

}  // namespace
}  // namespace wsm::scene
