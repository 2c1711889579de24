// SPDX-License-Identifier: BSD-3-Clause
// The workspace model on disk: a simulated scene's ground truth read from the `wsm sim` folder
// against the generator's Scene (objects, poses, the table / floor / wall rectangles against
// the generator's own meshes), the save → load round trip, invalid models, malformed files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/test_support.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/octree/build.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"

namespace wsm::scene {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A scene with known objects and clutter, written without views (the ground truth is all that
// is read).
sim::Scene write_scene(const fs::path& dir, const sim::SceneParams& params = {.seed = 5}) {
  const sim::Scene scene = sim::generate_scene(params);
  sim::write_sim_output(dir, scene, {}, sim::SensorParams{});
  return scene;
}

testing::AssertionResult poses_near(const core::Pose& a, const core::Pose& b, double tol) {
  const double d = (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
  if (d <= tol) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "poses differ by " << d << " (tolerance " << tol << ")\n"
                                     << a.matrix() << "\nvs\n"
                                     << b.matrix();
}

const ModelPlane* plane_named(const WorkspaceModel& m, const std::string& name) {
  for (const ModelPlane& p : m.planes) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// Every corner of `hull` is one of the four corners of `mesh` (a rectangle), and the other way
// round: the bounds are the rectangle the generator renders.
testing::AssertionResult hull_is_rectangle_mesh(const std::vector<Eigen::Vector3d>& hull,
                                                const core::Mesh& mesh) {
  if (hull.size() != 4 || mesh.vertices.size() != 4) {
    return testing::AssertionFailure()
           << "hull has " << hull.size() << " points, mesh " << mesh.vertices.size();
  }
  for (const Eigen::Vector3f& v : mesh.vertices) {
    double best = 1e9;
    for (const Eigen::Vector3d& h : hull) best = std::min(best, (h - v.cast<double>()).norm());
    if (best > 1e-6)
      return testing::AssertionFailure()
             << "mesh corner " << v.transpose() << " is " << best << " m from the hull";
  }
  return testing::AssertionSuccess();
}

// Invariants of any bounded plane: hull on the plane, counter-clockwise seen from the normal,
// the box's corners are the hull (a rectangle), z of the box along the normal, area = 4·hx·hy.
void expect_rectangle_invariants(const ModelPlane& p) {
  SCOPED_TRACE(p.name);
  ASSERT_TRUE(p.plane.has_bounds);
  const core::PlaneBounds& b = p.plane.bounds;
  ASSERT_EQ(b.hull.size(), 4u);
  for (const Eigen::Vector3d& q : b.hull) EXPECT_NEAR(p.plane.signed_distance(q), 0, 1e-12);
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d e0 = b.hull[(i + 1) % 4] - b.hull[i],
                          e1 = b.hull[(i + 2) % 4] - b.hull[(i + 1) % 4];
    EXPECT_GT(e0.cross(e1).dot(p.plane.normal), 0) << "corner " << i << " turns clockwise";
  }
  EXPECT_TRUE(core::is_rigid(b.T_frame_box, 1e-12));
  EXPECT_LT((b.T_frame_box.linear().col(2) - p.plane.normal).norm(), 1e-12);
  EXPECT_GE(b.half_extents_m.x(), b.half_extents_m.y()) << "box x must be the major axis";
  const Eigen::Vector2d h = b.half_extents_m;
  const std::vector<Eigen::Vector3d> corners{
      {-h.x(), -h.y(), 0}, {h.x(), -h.y(), 0}, {h.x(), h.y(), 0}, {-h.x(), h.y(), 0}};
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT((b.T_frame_box * corners[i] - b.hull[i]).norm(), 1e-12);
  EXPECT_NEAR(b.area_m2, 4 * h.x() * h.y(), 1e-12);
}

TEST(WorkspaceFile, SimGroundTruthHasTheGeneratorsObjectsAndPlanes) {
  test::ScratchDir dir;
  const sim::Scene scene = write_scene(dir.path());
  const WorkspaceModel m = load_sim_ground_truth(dir.path());

  ASSERT_EQ(m.objects.size(), scene.objects.size());
  int targets = 0, clutter = 0;
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    const ModelObject& o = m.objects[i];
    const sim::SceneObject& truth = scene.objects[i];
    SCOPED_TRACE(truth.model);
    EXPECT_EQ(o.id, truth.id);
    EXPECT_EQ(o.name, truth.model);
    EXPECT_EQ(o.known, truth.known);
    EXPECT_EQ(o.target, truth.target);
    // scene.json holds the doubles with round-trip precision.
    EXPECT_TRUE(poses_near(o.T_world_object, truth.T_world_object, 1e-12));
    EXPECT_EQ(o.mesh.vertices.size(), scene.models[i].mesh.vertices.size());
    EXPECT_EQ(o.mesh.triangles.size(), scene.models[i].mesh.triangles.size());
    EXPECT_TRUE(o.access.empty());
    targets += o.target ? 1 : 0;
    clutter += o.known ? 0 : 1;
  }
  EXPECT_EQ(targets, 1);
  EXPECT_EQ(clutter, 3);  // SceneParams' default clutter_objects
  EXPECT_FALSE(m.obstacles);
  EXPECT_FALSE(m.locality);

  ASSERT_EQ(m.planes.size(), 3u);
  for (const ModelPlane& p : m.planes) expect_rectangle_invariants(p);

  // Table: 1.2 × 0.8 m top at 0.74 m (SceneParams' defaults), centred over the origin.
  const ModelPlane* table = plane_named(m, "table");
  ASSERT_NE(table, nullptr);
  EXPECT_LT((table->plane.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(table->plane.offset, -scene.table_height_m);
  const core::PlaneBounds& tb = table->plane.bounds;
  EXPECT_NEAR(tb.half_extents_m.x(), 0.6, 1e-12);
  EXPECT_NEAR(tb.half_extents_m.y(), 0.4, 1e-12);
  EXPECT_NEAR(tb.area_m2, 0.96, 1e-12);
  EXPECT_LT((tb.T_frame_box.translation() - Eigen::Vector3d(0, 0, 0.74)).norm(), 1e-12);
  EXPECT_LT((tb.T_frame_box.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // Against the generator's table mesh: its highest vertices are the top face, whose x and y
  // extents are the hull's (the legs lie inside).
  Eigen::AlignedBox3d mesh_box;
  for (const Eigen::Vector3f& v : scene.table.vertices) mesh_box.extend(v.cast<double>());
  Eigen::AlignedBox3d hull_box;
  for (const Eigen::Vector3d& q : tb.hull) hull_box.extend(q);
  EXPECT_LT(
      (hull_box.min() - Eigen::Vector3d(mesh_box.min().x(), mesh_box.min().y(), mesh_box.max().z()))
          .norm(),
      1e-6);
  EXPECT_LT((hull_box.max() - mesh_box.max()).norm(), 1e-6);
  // Every object stands inside the table's hull.
  for (const ModelObject& o : m.objects) {
    EXPECT_TRUE(hull_box.contains(o.T_world_object.translation())) << o.name;
  }

  // Floor and wall: exactly the generator's rectangle meshes.
  const ModelPlane* floor = plane_named(m, "floor");
  const ModelPlane* wall = plane_named(m, "wall");
  ASSERT_NE(floor, nullptr);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(hull_is_rectangle_mesh(floor->plane.bounds.hull, scene.floor));
  EXPECT_TRUE(hull_is_rectangle_mesh(wall->plane.bounds.hull, scene.wall));
  EXPECT_NEAR(floor->plane.bounds.area_m2, 36, 1e-12);
  EXPECT_NEAR(wall->plane.bounds.area_m2, 18, 1e-12);
  EXPECT_LT((wall->plane.normal + Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(WorkspaceFile, SimTableDeeperThanWideHasItsBoxAlongY) {
  test::ScratchDir dir;
  (void)write_scene(dir.path(), {.seed = 2,
                                 .known_objects = 1,
                                 .clutter_objects = 0,
                                 .table_size_m = {0.7, 1.1},
                                 .table_height_m = 0.9});
  const WorkspaceModel m = load_sim_ground_truth(dir.path());
  const ModelPlane* table = plane_named(m, "table");
  ASSERT_NE(table, nullptr);
  expect_rectangle_invariants(*table);
  const core::PlaneBounds& b = table->plane.bounds;
  EXPECT_NEAR(b.half_extents_m.x(), 0.55, 1e-12);
  EXPECT_NEAR(b.half_extents_m.y(), 0.35, 1e-12);
  EXPECT_LT((b.T_frame_box.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_NEAR(b.T_frame_box.translation().z(), 0.9, 1e-12);
}

TEST(WorkspaceFile, SimPlanesWithoutSizeOrAwayFromTheGeneratorsPlaceStayUnbounded) {
  test::ScratchDir dir;
  (void)write_scene(dir.path(), {.seed = 3, .known_objects = 1, .clutter_objects = 1});
  json j = json::parse(io::read_file(dir / "scene.json"));
  j.erase("table");
  j["planes"][1]["d"] = -0.5;  // a floor at 0.5 m: not the generator's
  j["planes"].push_back({{"name", "shelf"}, {"normal", {0, 0, 1}}, {"d", -1.2}});
  io::write_file_atomic(dir / "scene.json", j.dump());
  const WorkspaceModel m = load_sim_ground_truth(dir.path());
  ASSERT_EQ(m.planes.size(), 4u);
  EXPECT_FALSE(plane_named(m, "table")->plane.has_bounds);
  EXPECT_FALSE(plane_named(m, "floor")->plane.has_bounds);
  EXPECT_TRUE(plane_named(m, "wall")->plane.has_bounds);
  EXPECT_FALSE(plane_named(m, "shelf")->plane.has_bounds);
}

// A small tree with all three states: one 16 × 12 view from 0.75 m above and in front of the
// table, every pixel measuring a surface 0.6 m away (occupied there, empty in front, unknown
// elsewhere).
octree::Octree small_tree(const Eigen::Vector3d& target) {
  const core::PinholeCamera cam{16, 16, 7.5, 5.5, 16, 12, 0.05, 5.0};
  const core::Pose T_world_camera = core::look_at(target + Eigen::Vector3d(0, -0.4, 0.6), target);
  octree::ObservedView v;
  v.camera = cam;
  v.T_world_camera = T_world_camera;
  v.free_depth = core::ImageF32(cam.width, cam.height, 1, 0.6f);
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      v.points.push_back((T_world_camera * cam.back_project(x, y, 0.6)).cast<float>());
      v.footprint_m.push_back(static_cast<float>(0.6 / cam.fx));
    }
  }
  octree::OctreeParams params;
  params.threads = 1;
  octree::OctreeBuilder builder(params, octree::LocalitySphere{target, 0.2});
  builder.add_view(v);
  return builder.build();
}

void expect_same_tree(const octree::Octree& a, const octree::Octree& b) {
  EXPECT_EQ(a.resolution(), b.resolution());
  const auto all =
      octree::CellState::occupied | octree::CellState::empty | octree::CellState::unknown;
  const std::vector<octree::Cell> la = a.leaves(all), lb = b.leaves(all);
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t i = 0; i < la.size(); ++i) {
    ASSERT_EQ(la[i].state, lb[i].state) << "leaf " << i;
    ASSERT_EQ(la[i].depth, lb[i].depth) << "leaf " << i;
    ASSERT_EQ(la[i].centre, lb[i].centre) << "leaf " << i;
  }
}

void expect_same_model(const WorkspaceModel& a, const WorkspaceModel& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const ModelObject &x = a.objects[i], &y = b.objects[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.known, y.known);
    EXPECT_EQ(x.target, y.target);
    EXPECT_TRUE(poses_near(x.T_world_object, y.T_world_object, 1e-9));
    EXPECT_EQ(x.mesh.vertices.size(), y.mesh.vertices.size());
    EXPECT_EQ(x.mesh.triangles, y.mesh.triangles);
    EXPECT_EQ(x.mesh.vertices, y.mesh.vertices);  // PLY stores the mesh's floats as they are
    ASSERT_EQ(x.access.size(), y.access.size());
    for (std::size_t k = 0; k < x.access.size(); ++k) {
      EXPECT_EQ(x.access[k].direction, y.access[k].direction);
      EXPECT_EQ(x.access[k].quality, y.access[k].quality);
    }
    ASSERT_EQ(x.grasps.size(), y.grasps.size());
    for (std::size_t k = 0; k < x.grasps.size(); ++k) {
      const recognize::Grasp &g = x.grasps[k], &h = y.grasps[k];
      EXPECT_TRUE(poses_near(g.T_object_gripper, h.T_object_gripper, 1e-12));
      EXPECT_EQ(g.width_m, h.width_m);
      EXPECT_EQ(g.quality, h.quality);
      EXPECT_EQ(g.epsilon, h.epsilon);
      EXPECT_EQ(g.volume, h.volume);
      EXPECT_EQ(g.force_closure, h.force_closure);
      EXPECT_EQ(g.preshape, h.preshape);
    }
    ASSERT_EQ(x.volume.has_value(), y.volume.has_value());
    ASSERT_EQ(x.surface.has_value(), y.surface.has_value());
    if (x.surface) {
      EXPECT_EQ(x.surface->type, y.surface->type);
      EXPECT_TRUE(poses_near(x.surface->T_frame_primitive, y.surface->T_frame_primitive, 1e-12));
      EXPECT_EQ(x.surface->size, y.surface->size);
      EXPECT_EQ(x.surface->rms_m, y.surface->rms_m);
    }
    if (x.volume) {
      EXPECT_EQ(x.volume->type, y.volume->type);
      EXPECT_TRUE(poses_near(x.volume->T_frame_primitive, y.volume->T_frame_primitive, 1e-12));
      EXPECT_EQ(x.volume->size, y.volume->size);
      EXPECT_EQ(x.volume->rms_m, y.volume->rms_m);
      EXPECT_EQ(x.volume->points, y.volume->points);
    }
  }
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    const core::Plane &p = a.planes[i].plane, &q = b.planes[i].plane;
    SCOPED_TRACE(a.planes[i].name);
    EXPECT_EQ(a.planes[i].name, b.planes[i].name);
    EXPECT_EQ(p.normal, q.normal);
    EXPECT_EQ(p.offset, q.offset);
    ASSERT_EQ(p.has_bounds, q.has_bounds);
    if (!p.has_bounds) continue;
    EXPECT_EQ(p.bounds.hull, q.bounds.hull);
    EXPECT_TRUE(poses_near(p.bounds.T_frame_box, q.bounds.T_frame_box, 1e-9));
    EXPECT_EQ(p.bounds.half_extents_m, q.bounds.half_extents_m);
    EXPECT_EQ(p.bounds.area_m2, q.bounds.area_m2);
  }
  ASSERT_EQ(a.locality.has_value(), b.locality.has_value());
  if (a.locality) {
    EXPECT_EQ(a.locality->centre, b.locality->centre);
    EXPECT_EQ(a.locality->radius_m, b.locality->radius_m);
  }
  ASSERT_EQ(a.obstacles.has_value(), b.obstacles.has_value());
  if (a.obstacles) expect_same_tree(*a.obstacles, *b.obstacles);
}

// A full model: the sim ground truth plus access directions, a locality sphere, an octree.
struct Saved {
  test::ScratchDir sim, out;
  WorkspaceModel model;
  Saved() {
    (void)write_scene(sim.path(), {.seed = 9, .known_objects = 2, .clutter_objects = 2});
    model = load_sim_ground_truth(sim.path());
    const int t = model.find_object(0);
    model.objects[static_cast<std::size_t>(t)].access = {
        {{0, 0, 1}, 0.25}, {{1, 0, 0}, 0.5}, {{0, -1, 0}, 0.125}};
    const Eigen::Vector3d centre =
        model.objects[static_cast<std::size_t>(t)].T_world_object.translation();
    model.locality = octree::LocalitySphere{centre, 0.3};
    model.obstacles = small_tree(centre);
    // A planned grasp on the target, and an unknown object modelled by its bounding volume.
    recognize::Grasp g;
    g.T_object_gripper.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
    g.T_object_gripper.translation() = Eigen::Vector3d(0.01, -0.02, 0.05);
    g.width_m = 0.061;
    g.quality = 0.75;
    g.epsilon = 0.0312;
    g.volume = 1.5e-4;
    g.force_closure = true;
    g.preshape = "pinch-box-face";
    model.objects[static_cast<std::size_t>(t)].grasps = {g};
    for (ModelObject& o : model.objects) {
      if (o.known) continue;
      grasp::Primitive v;
      v.type = grasp::PrimitiveType::cylinder;
      v.T_frame_primitive.translation() = Eigen::Vector3d(0, 0, 0.05);
      v.size = Eigen::Vector3d(0.07, 0.07, 0.1);
      v.rms_m = 0.0012;
      v.points = 812;
      o.volume = v;
      v.T_frame_primitive.translation() = Eigen::Vector3d(0.001, 0, 0.048);
      v.size = Eigen::Vector3d(0.064, 0.064, 0.096);
      v.rms_m = 0.0009;
      o.surface = v;
      break;
    }
    save_workspace(out.path(), model);
  }
};

TEST(WorkspaceFile, SaveThenLoadGivesTheSameModel) {
  const Saved s;
  const octree::StateCounts c = s.model.obstacles->counts();
  ASSERT_GT(c.occupied, 0u);
  ASSERT_GT(c.empty, 0u);
  ASSERT_GT(c.unknown, 0u);
  EXPECT_TRUE(fs::exists(s.out / "workspace.json"));
  EXPECT_TRUE(fs::exists(s.out / "obstacles.bt"));
  for (const ModelObject& o : s.model.objects) {
    EXPECT_TRUE(
        fs::exists(s.out.path() / "models" / (std::to_string(o.id) + "_" + o.name + ".ply")))
        << o.name;
  }
  const json j = json::parse(io::read_file(s.out / "workspace.json"));
  EXPECT_EQ(j.at("format").get<std::string>(), "wsm-workspace");
  EXPECT_EQ(j.at("version").get<int>(), 1);

  const auto has = [](const json& o, const char* key) { return o.contains(key); };
  EXPECT_TRUE(std::any_of(j.at("objects").begin(), j.at("objects").end(), [&](const json& o) { return has(o, "grasps"); }));
  EXPECT_TRUE(std::any_of(j.at("objects").begin(), j.at("objects").end(), [&](const json& o) { return has(o, "volume"); }));
  expect_same_model(s.model, load_workspace(s.out.path()));
  expect_same_model(s.model,
                    load_workspace(s.out / "workspace.json"));  // the file names its folder
  // Saving what was loaded writes the same JSON (nothing drifts across generations).
  test::ScratchDir again;
  save_workspace(again.path(), load_workspace(s.out.path()));
  EXPECT_EQ(io::read_file(again / "workspace.json"), io::read_file(s.out / "workspace.json"));
}

TEST(WorkspaceFile, ModelWithoutObstaclesOrLocalityReadsBackWithout) {
  test::ScratchDir sim, out;
  (void)write_scene(sim.path(), {.seed = 4, .known_objects = 1, .clutter_objects = 1});
  WorkspaceModel m = load_sim_ground_truth(sim.path());
  m.planes.push_back(
      {"plane_3", core::Plane::from_point_normal({0, 0, 1}, {0, 0, 1})});  // unbounded
  save_workspace(out.path(), m);
  EXPECT_FALSE(fs::exists(out / "obstacles.bt"));
  const WorkspaceModel back = load_workspace(out.path());
  EXPECT_FALSE(back.obstacles);
  EXPECT_FALSE(back.locality);
  expect_same_model(m, back);
}

TEST(WorkspaceFile, LoadWorkspaceReadsASimFolderAsItsGroundTruth) {
  test::ScratchDir dir;
  (void)write_scene(dir.path(), {.seed = 6, .known_objects = 1, .clutter_objects = 2});
  expect_same_model(load_sim_ground_truth(dir.path()), load_workspace(dir.path()));
  expect_same_model(load_sim_ground_truth(dir.path()), load_workspace(dir / "scene.json"));
}

TEST(WorkspaceFile, EmptyModelRoundTrips) {
  test::ScratchDir out;
  save_workspace(out.path(), WorkspaceModel{});
  const WorkspaceModel m = load_workspace(out.path());
  EXPECT_TRUE(m.objects.empty());
  EXPECT_TRUE(m.planes.empty());
}

// ---- invalid models -------------------------------------------------------------------------

WorkspaceModel one_box_model() {
  WorkspaceModel m;
  ModelObject o;
  o.id = 4;
  o.name = "box";
  o.mesh.vertices = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
  o.mesh.triangles = {{0, 1, 2}};
  m.objects.push_back(o);
  return m;
}

TEST(WorkspaceFile, SaveRejectsInvalidModelsBeforeWritingAnything) {
  test::ScratchDir out;
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].T_world_object.translation().x() = std::nan("");
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "[wsm::scene::save_workspace] objects[0] (id 4, 'box'): T_world_object is "
                      "not a finite rigid");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].T_world_object.linear() *= 2;
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "T_world_object is not a finite rigid");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].mesh = {};
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "objects[0] (id 4, 'box'): mesh is empty");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects.push_back(m.objects[0]);
    m.objects[1].name = "other";
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "objects[1] (id 4, 'other'): id 4 is used by an earlier object");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].name = "../box";
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "name must be a plain file name");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].access = {{{0, 0, 2}, 1}};
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "access[0].direction is not a finite unit");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].grasps.resize(1);
    m.objects[0].grasps[0].quality = 2;
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "grasps[0] needs width_m, epsilon, volume >= 0 and quality in [0, 1]");
  }
  {
    WorkspaceModel m = one_box_model();
    m.objects[0].volume = grasp::Primitive{};  // size 0
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument, "volume's size must be finite and > 0");
  }
  {
    WorkspaceModel m = one_box_model();
    grasp::Primitive s;
    s.size = Eigen::Vector3d(0.05, std::nan(""), 0.05);
    m.objects[0].surface = s;
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument, "surface's size must be finite and > 0");
  }
  {
    WorkspaceModel m = one_box_model();
    m.planes.push_back({"table", {}});
    m.planes[0].plane.normal = {0, 0, 0};
    EXPECT_THROW_WITH(save_workspace(out.path(), m), std::invalid_argument,
                      "planes[0] ('table'): normal");
  }
  {
    WorkspaceModel m = one_box_model();
    m.locality = octree::LocalitySphere{{0, 0, 0}, -1};
    EXPECT_THROW(save_workspace(out.path(), m), std::invalid_argument);
  }
  EXPECT_TRUE(fs::is_empty(out.path()));
}

// ---- malformed files ------------------------------------------------------------------------

// Rewrites workspace.json of `dir` through `edit`.
template <typename Edit>
void edit_json(const fs::path& dir, Edit edit) {
  json j = json::parse(io::read_file(dir / "workspace.json"));
  edit(j);
  io::write_file_atomic(dir / "workspace.json", j.dump(1));
}

TEST(WorkspaceFile, MissingFoldersAndFilesAreFileErrors) {
  test::ScratchDir dir;
  EXPECT_THROW_WITH(load_workspace(dir / "nowhere"), io::FileError, "nowhere: does not exist");
  EXPECT_THROW_WITH(load_workspace(dir.path()), io::FileError, "holds neither workspace.json");
  EXPECT_THROW_WITH(load_sim_ground_truth(dir / "nowhere"), io::FileError, "does not exist");
  EXPECT_THROW_WITH(load_sim_ground_truth(dir.path()), io::FileError, "has no scene.json");
  io::write_file_atomic(dir / "file.txt", "x");
  EXPECT_THROW_WITH(load_workspace(dir / "file.txt"), io::FileError, "is not a folder");
}

TEST(WorkspaceFile, MalformedWorkspaceJsonIsAFileErrorNamingTheProblem) {
  const Saved s;
  const fs::path dir = s.out.path();
  const std::string original = io::read_file(dir / "workspace.json");
  auto expect_error = [&](const std::string& what, auto edit) {
    SCOPED_TRACE(what);
    io::write_file_atomic(dir / "workspace.json", original);
    edit_json(dir, edit);
    EXPECT_THROW_WITH(load_workspace(dir), io::FileError, what);
  };
  io::write_file_atomic(dir / "workspace.json", "{\"format\": \"wsm-workspace\", ");
  EXPECT_THROW_WITH(load_workspace(dir), io::FileError, "workspace.json: is not valid JSON");
  io::write_file_atomic(dir / "workspace.json", "[1, 2]");
  EXPECT_THROW_WITH(load_workspace(dir), io::FileError, "workspace.json: is not a JSON object");

  expect_error("format is not \"wsm-workspace\"",
               [](json& j) { j["format"] = "wsm-object-database"; });
  expect_error("format is not \"wsm-workspace\"", [](json& j) { j.erase("format"); });
  expect_error("version 99 is newer than this wsm reads (1)", [](json& j) { j["version"] = 99; });
  expect_error("version is not a whole number", [](json& j) { j["version"] = "1"; });
  expect_error("the file has no \"objects\"", [](json& j) { j.erase("objects"); });
  expect_error("objects[1] has no \"id\"", [](json& j) { j["objects"][1].erase("id"); });
  expect_error("objects[1].id 0 is listed twice", [](json& j) { j["objects"][1]["id"] = 0; });
  expect_error("objects[0].known is not true or false",
               [](json& j) { j["objects"][0]["known"] = 1; });
  expect_error("objects[0].T_world_object is not a rigid transform",
               [](json& j) { j["objects"][0]["T_world_object"][0][0] = 2.0; });
  expect_error("objects[0].T_world_object is not a rigid transform",
               [](json& j) { j["objects"][0]["T_world_object"][3][0] = 0.5; });
  expect_error("objects[0].T_world_object must be 4 rows of 4 numbers",
               [](json& j) { j["objects"][0]["T_world_object"].erase(3); });
  expect_error("objects[0].T_world_object is not a number",
               [](json& j) { j["objects"][0]["T_world_object"][1][3] = nullptr; });
  expect_error("objects[0].mesh '../elsewhere.ply' is not a path inside the folder",
               [](json& j) { j["objects"][0]["mesh"] = "../elsewhere.ply"; });
  expect_error("is missing (named by objects[0].mesh",
               [](json& j) { j["objects"][0]["mesh"] = "models/none.ply"; });
  expect_error("objects[0].accessible_directions[0].quality must be in [0, 1]",
               [](json& j) { j["objects"][0]["accessible_directions"][0]["quality"] = 1.5; });
  expect_error("objects[0].grasps[0].T_object_gripper is not a rigid transform", [](json& j) {
    j["objects"][0]["grasps"] = json::parse(R"([{"T_object_gripper": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                                              "width_m": 0.05, "quality": 0.5}])");
  });
  expect_error("objects[0].grasps[0] needs width_m, epsilon, volume >= 0 and quality in [0, 1]", [](json& j) {
    j["objects"][0]["grasps"] = json::parse(R"([{"T_object_gripper": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                                              "width_m": 0.05, "quality": 0.5, "epsilon": -1}])");
  });
  expect_error("objects[0].grasps[0] has no \"width_m\"", [](json& j) {
    j["objects"][0]["grasps"] = json::parse(R"([{"T_object_gripper": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}])");
  });
  expect_error("objects[0].volume.type must be box, cylinder or sphere, not 'cone'", [](json& j) {
    j["objects"][0]["volume"] = json::parse(R"({"type": "cone", "T_object_volume": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                                              "size_m": [0.1, 0.1, 0.1]})");
  });
  expect_error("objects[0].volume.size_m must be > 0", [](json& j) {
    j["objects"][0]["volume"] = json::parse(R"({"type": "box", "T_object_volume": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                                              "size_m": [0.1, 0, 0.1]})");
  });
  expect_error("objects[0].surface.T_object_surface is not a rigid transform", [](json& j) {
    j["objects"][0]["surface"] = json::parse(R"({"type": "box", "T_object_surface": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                                               "size_m": [0.1, 0.1, 0.1]})");
  });
  expect_error("planes[0].normal is not a unit vector", [](json& j) {
    j["planes"][0]["normal"] = {0, 0, 3};
  });
  expect_error("planes[0] has no \"box\"", [](json& j) { j["planes"][0].erase("box"); });
  expect_error("locality.radius_m must be > 0", [](json& j) { j["locality"]["radius_m"] = 0; });
  expect_error("is missing (named by obstacles", [](json& j) { j["obstacles"] = "other.bt"; });

  // Files the JSON names, broken on disk.
  io::write_file_atomic(dir / "workspace.json", original);
  const std::string mesh = json::parse(original)["objects"][0]["mesh"];
  fs::remove(dir / mesh);
  EXPECT_THROW_WITH(load_workspace(dir), io::FileError,
                    mesh + ": is missing (named by objects[0].mesh");
  io::write_file_atomic(dir / mesh, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");
  EXPECT_THROW(load_workspace(dir), io::FileError);
  io::write_file_atomic(dir / mesh, io::read_file(s.sim / "scene.json"));  // not a PLY at all
  EXPECT_THROW(load_workspace(dir), io::FileError);
  fs::remove_all(dir / "models");
  fs::remove(dir / "obstacles.bt");
  io::write_file_atomic(dir / "obstacles.bt", "not an octree");
  edit_json(dir, [](json& j) { j["objects"] = json::array(); });
  EXPECT_THROW_WITH(load_workspace(dir), io::FileError, "obstacles.bt");
}

TEST(WorkspaceFile, MalformedSimSceneJsonIsAFileError) {
  test::ScratchDir dir;
  (void)write_scene(dir.path(), {.seed = 8, .known_objects = 1, .clutter_objects = 1});
  const std::string original = io::read_file(dir / "scene.json");
  auto expect_error = [&](const std::string& what, auto edit) {
    SCOPED_TRACE(what);
    json j = json::parse(original);
    edit(j);
    io::write_file_atomic(dir / "scene.json", j.dump());
    EXPECT_THROW_WITH(load_workspace(dir.path()), io::FileError, what);
  };
  expect_error("objects[0].T_world_object is not a rigid transform",
               [](json& j) { j["objects"][0]["T_world_object"][0][1] = 0.3; });
  expect_error("objects[1] has no \"model\"", [](json& j) { j["objects"][1].erase("model"); });
  expect_error("objects[1].id 0 is listed twice", [](json& j) { j["objects"][1]["id"] = 0; });
  expect_error("the file has no \"planes\"", [](json& j) { j.erase("planes"); });
  expect_error("table.size_m must be an array of 2 numbers",
               [](json& j) { j["table"]["size_m"] = {1}; });
  expect_error("is not a path inside the folder",
               [](json& j) { j["objects"][0]["mesh"] = "/absolute/mesh.ply"; });
  expect_error("is missing (named by objects[0].mesh",
               [](json& j) { j["objects"][0]["mesh"] = "models/gone.ply"; });
  io::write_file_atomic(dir / "scene.json", "{");
  EXPECT_THROW_WITH(load_workspace(dir.path()), io::FileError, "scene.json: is not valid JSON");
}

}  // namespace
}  // namespace wsm::scene
