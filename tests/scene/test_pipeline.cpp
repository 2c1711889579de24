// SPDX-License-Identifier: BSD-3-Clause
// The modelling pipeline (scene::ModelBuilder) against the simulator's ground truth: a
// cluttered table seen in three RGB-D views, with the arm's camera poses as guesses and
// without them (features alone). Checked against the scene itself, not against the
// pipeline's own output: the table plane (sim::Scene::table_plane), the target's true pose,
// the views' true camera poses, the target's true centre for the locality sphere, and points
// sampled on the true clutter meshes for the octree. Then every kind of bad input.
//
// PipelineSim.* renders scenes and runs the whole pipeline (a few seconds each in Release);
// the sanitizer builds may exclude them. PipelineInputs.* uses tiny hand-made views.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/cad_eval.h"
#include "support/recognition_eval.h"
#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/scene/pipeline.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::scene {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---- comparators ----------------------------------------------------------------------------

/// Pose error as translation plus angle (no symmetry assumed).
testing::AssertionResult pose_near(const core::Pose& actual, const core::Pose& expected,
                                   double max_m, double max_deg) {
  const double t = core::translation_error_m(actual, expected);
  const double r = core::rotation_error_rad(actual, expected) / kDeg;
  if (t <= max_m && r <= max_deg) return testing::AssertionSuccess();
  return testing::AssertionFailure()
         << "pose off by " << t * 1000 << " mm and " << r << "° (allowed " << max_m * 1000
         << " mm, " << max_deg << "°); actual t = " << actual.translation().transpose()
         << ", expected t = " << expected.translation().transpose();
}

/// A plane against the true one: the angle between the normals (sign ambiguity removed) and
/// the distance of the true plane's foot point (its point nearest the origin: the table top's
/// centre, the table standing centred on the origin) from the measured plane.
testing::AssertionResult plane_near(const core::Plane& actual, const core::Plane& expected,
                                    double max_deg, double max_m) {
  const double c = std::min(1.0, std::abs(actual.normal.dot(expected.normal)));
  const double angle_deg = std::acos(c) / kDeg;
  const Eigen::Vector3d foot = -expected.offset * expected.normal;
  const double dist = std::abs(actual.signed_distance(foot));
  if (angle_deg <= max_deg && dist <= max_m) return testing::AssertionSuccess();
  return testing::AssertionFailure()
         << "plane n = " << actual.normal.transpose() << ", d = " << actual.offset
         << " against n = " << expected.normal.transpose() << ", d = " << expected.offset << ": "
         << angle_deg << "°, " << dist * 1000 << " mm (allowed " << max_deg << "°, " << max_m * 1000
         << " mm)";
}

// ---- the simulated scene ------------------------------------------------------------------------

/// A sim view as the pipeline takes it (as `wsm model` reads a dataset view): the organized
/// cloud from depth and colour, the colour image, the camera and T_world_camera.
PipelineView pipeline_view(const sim::SensorFrame& f, const std::string& name) {
  PipelineView v;
  v.name = name;
  v.cloud = core::cloud_from_rgbd(f.depth, f.color, f.camera);
  v.image = f.color;
  v.camera = f.camera;
  v.T_world_camera = f.T_world_camera;
  return v;
}

/// The default cluttered table (3 known objects, 3 clutter) of seed 2, its three RGB-D views
/// (sim::target_views from 0.75 m, as `wsm demo --views 3` renders them), and the catalog
/// database; built once for the whole binary.
struct SimCase {
  sim::Scene scene;
  std::vector<sim::SensorFrame> frames;
};

const SimCase& sim_case() {
  static const SimCase c = [] {
    SimCase s;
    sim::SceneParams sp;
    sp.seed = 2;
    s.scene = sim::generate_scene(sp);
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, s.scene);
    s.frames = sim::target_views(sr, s.scene, 3, sim::SensorParams{}, 0.75, sp.seed);
    return s;
  }();
  return c;
}

/// Index of the scene's target among its objects.
std::size_t target_index(const sim::Scene& scene) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].target) return i;
  }
  return scene.objects.size();
}

/// Centre of a mesh's bounding box in the world, at `T_world_object`.
Eigen::Vector3d world_centre(const core::Mesh& mesh, const core::Pose& T_world_object) {
  const core::Bounds3 b = mesh.bounds();
  return T_world_object * (0.5 * (b.min + b.max)).cast<double>();
}

/// Points drawn uniformly (by area) on the true surfaces of the scene's unknown clutter, world
/// frame, from a fixed seed: an independent sampler from the one cycle::evaluate uses.
std::vector<Eigen::Vector3d> clutter_surface_samples(const sim::Scene& scene, int per_object) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].known) continue;
    const core::Mesh& m = scene.models[i].mesh;
    std::vector<double> cumulative;
    double total = 0;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(),
                            b = m.vertices[t[1]].cast<double>(),
                            c = m.vertices[t[2]].cast<double>();
      total += 0.5 * (b - a).cross(c - a).norm();
      cumulative.push_back(total);
    }
    for (int k = 0; k < per_object; ++k) {
      const double pick = u01(rng) * total;
      const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), pick);
      const auto& t = m.triangles[static_cast<std::size_t>(std::min<std::ptrdiff_t>(
          it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size()) - 1))];
      double r1 = u01(rng), r2 = u01(rng);
      if (r1 + r2 > 1) {
        r1 = 1 - r1;
        r2 = 1 - r2;
      }
      const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(),
                            b = m.vertices[t[1]].cast<double>(),
                            c = m.vertices[t[2]].cast<double>();
      out.push_back(scene.objects[i].T_world_object * (a + r1 * (b - a) + r2 * (c - a)));
    }
  }
  return out;
}

const ModelPlane* find_plane(const WorkspaceModel& m, const std::string& name) {
  for (const ModelPlane& p : m.planes) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

TEST(PipelineSim, ThreeViewsWithArmPosesModelTheScene) {
  const SimCase& c = sim_case();
  const sim::Scene& scene = c.scene;
  const std::size_t ti = target_index(scene);
  ASSERT_LT(ti, scene.objects.size());
  const sim::SceneObject& target = scene.objects[ti];

  ModelBuilder builder(test::catalog_database(), TargetChoice{target.model, std::nullopt});
  std::vector<ViewReport> reports;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    reports.push_back(builder.add_view(pipeline_view(c.frames[i], "view_" + std::to_string(i))));
  }
  EXPECT_EQ(builder.view_count(), 3u);
  FinishReport fr;
  const WorkspaceModel model = builder.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;

  // Every view registered, each within 2 cm (and 2°) of its true camera pose.
  ASSERT_EQ(reports.size(), 3u);
  ASSERT_EQ(model.views.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(reports[i].step.registered)
        << reports[i].name << ": " << core::to_string(reports[i].step.result.status);
    EXPECT_EQ(reports[i].index, static_cast<int>(i));
    EXPECT_GT(reports[i].keypoints, 0u);
    EXPECT_GT(reports[i].planes, 0u);
    EXPECT_GE(reports[i].table, 0) << reports[i].name;
    EXPECT_GT(reports[i].timing.total_ms, 0);
    EXPECT_TRUE(model.views[i].registered) << model.views[i].name;
    EXPECT_EQ(model.views[i].name, "view_" + std::to_string(i));
    EXPECT_TRUE(pose_near(model.views[i].T_world_camera, c.frames[i].T_world_camera, 0.02, 2.0))
        << "view " << i;
  }

  // The table: within 1° and 5 mm of the true table plane.
  const ModelPlane* table = find_plane(model, "table");
  ASSERT_NE(table, nullptr) << "no plane named table among " << model.planes.size();
  EXPECT_TRUE(plane_near(table->plane, scene.table_plane, 1.0, 0.005));
  EXPECT_GT(table->plane.normal.z(), 0.99) << "the table's free side faces up (the cameras)";
  EXPECT_EQ(table->provenance.source, "measured");
  EXPECT_GE(table->provenance.views, 1);

  // The target: recognized, flagged, within 2 cm / 5° of its true pose.
  const ModelObject* found = nullptr;
  int targets = 0;
  for (const ModelObject& o : model.objects) {
    targets += o.target ? 1 : 0;
    if (o.target) found = &o;
  }
  EXPECT_EQ(targets, 1);
  ASSERT_NE(found, nullptr) << "target " << target.model << " not recognized ("
                            << model.objects.size() << " objects)";
  EXPECT_EQ(found->name, target.model);
  EXPECT_TRUE(pose_near(found->T_world_object, target.T_world_object, 0.02, 5.0));
  EXPECT_FALSE(found->mesh.empty());
  EXPECT_TRUE(found->mesh.uvs.empty()) << "the model keeps geometry only";
  const Provenance& pv = found->provenance;
  EXPECT_EQ(pv.source, "recognized");
  EXPECT_GE(pv.first_view, 0);
  EXPECT_LE(pv.first_view, pv.last_view);
  EXPECT_LT(pv.last_view, 3);
  EXPECT_GE(pv.views, 1);
  EXPECT_LE(pv.views, 3);
  EXPECT_GT(pv.confidence, 0.0);
  EXPECT_LE(pv.confidence, 1.0);
  EXPECT_GT(pv.matches, 0);
  // Ids are unique.
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    EXPECT_EQ(model.find_object(model.objects[i].id), static_cast<int>(i));
  }

  // The octree and its locality sphere, centred on the recognized target: within 3 cm of the
  // true target's centre.
  ASSERT_TRUE(model.obstacles.has_value());
  ASSERT_TRUE(model.locality.has_value());
  EXPECT_EQ(fr.locality_source, "target");
  const Eigen::Vector3d true_centre = world_centre(scene.models[ti].mesh, target.T_world_object);
  EXPECT_LT((model.locality->centre - true_centre).norm(), 0.03)
      << "sphere at " << model.locality->centre.transpose() << ", target centre "
      << true_centre.transpose();
  EXPECT_GT(model.locality->radius_m, 0);
  EXPECT_EQ(model.obstacles_provenance.source, "measured");
  EXPECT_EQ(model.obstacles_provenance.views, 3);
  EXPECT_EQ(model.obstacles_provenance.first_view, 0);
  EXPECT_EQ(model.obstacles_provenance.last_view, 2);
  EXPECT_FALSE(builder.obstacle_sample().empty());

  // Points on the true clutter surfaces inside the sphere: below 5 % in cells called empty
  // (an obstacle the planner would not see).
  std::size_t inside = 0, empty = 0;
  for (const Eigen::Vector3d& p : clutter_surface_samples(scene, 4000)) {
    if ((p - model.locality->centre).norm() > model.locality->radius_m) continue;
    ++inside;
    empty += model.obstacles->state_at(p) == octree::CellState::empty ? 1 : 0;
  }
  ASSERT_GT(inside, 100u) << "too few clutter samples inside the sphere (radius "
                          << model.locality->radius_m << ")";
  EXPECT_LT(static_cast<double>(empty) / static_cast<double>(inside), 0.05)
      << empty << " of " << inside << " empty";
}

TEST(PipelineSim, WithoutPosesRegistersAndNamesTheTable) {
  const SimCase& c = sim_case();
  PipelineParams p;
  p.use_camera_poses = false;
  ModelBuilder builder(test::catalog_database(), TargetChoice{c.scene.target().model, std::nullopt},
                       p);
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    const ViewReport r = builder.add_view(pipeline_view(c.frames[i], "view_" + std::to_string(i)));
    EXPECT_TRUE(r.step.registered) << r.name << ": " << core::to_string(r.step.result.status);
  }
  FinishReport fr;
  const WorkspaceModel model = builder.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;
  ASSERT_EQ(model.views.size(), 3u);
  // The world is the first view's camera frame.
  EXPECT_TRUE(pose_near(model.views[0].T_world_camera, core::Pose::Identity(), 1e-9, 1e-6));
  // The later views relative to the first, against the truth: G0⁻¹ · G_i.
  const core::Pose G0_inv = c.frames[0].T_world_camera.inverse();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(model.views[i].registered) << model.views[i].name;
    EXPECT_TRUE(
        pose_near(model.views[i].T_world_camera, G0_inv * c.frames[i].T_world_camera, 0.02, 2.0))
        << "view " << i;
  }
  // The table, named through the first view's table, is the true table in the first camera's
  // frame.
  const ModelPlane* table = find_plane(model, "table");
  ASSERT_NE(table, nullptr) << "no plane named table among " << model.planes.size();
  const core::Plane true_in_camera = core::Plane::from_point_normal(
      G0_inv * (-c.scene.table_plane.offset * c.scene.table_plane.normal),
      G0_inv.linear() * c.scene.table_plane.normal);
  EXPECT_TRUE(plane_near(table->plane, true_in_camera, 1.0, 0.005));
  // Its free side faces the first camera (at the origin).
  EXPECT_GT(table->plane.signed_distance(Eigen::Vector3d::Zero()), 0);
}

// ---- bad inputs -------------------------------------------------------------------------------

const core::PinholeCamera kSmallCam{60, 60, 31.5, 23.5, 64, 48, 0.1, 10.0};

/// A tiny RGB-D view of a fronto-parallel wall 1 m away: organized 64 × 48 cloud with a grey
/// image of the same size, the camera and an identity pose.
PipelineView wall_view(const std::string& name) {
  PipelineView v;
  v.name = name;
  core::ImageF32 depth(kSmallCam.width, kSmallCam.height, 1, 1.0f);
  core::ImageU8 color(kSmallCam.width, kSmallCam.height, 3, 128);
  v.cloud = core::cloud_from_rgbd(depth, color, kSmallCam);
  v.image = color;
  v.camera = kSmallCam;
  v.T_world_camera = core::Pose::Identity();
  return v;
}

TEST(PipelineSim, TexturelessTargetByItsCadEdges) {
  // The default table of seed 2 with its known objects unprinted, and a database of their
  // meshes without SIFT features: the target can only be found by CAD matching in the table's
  // clusters; the arm's poses place the views.
  sim::SceneParams sp;
  sp.seed = 2;
  sp.textureless = true;
  const sim::Scene scene = sim::generate_scene(sp);
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const std::vector<sim::SensorFrame> frames = sim::target_views(sr, scene, 2, sim::SensorParams{}, 0.75, sp.seed);
  const std::size_t ti = target_index(scene);
  ASSERT_LT(ti, scene.objects.size());
  ModelBuilder builder(test::textureless_database(), TargetChoice{scene.objects[ti].model, std::nullopt});
  for (std::size_t i = 0; i < frames.size(); ++i) {
    (void)builder.add_view(pipeline_view(frames[i], "view_" + std::to_string(i)));
  }
  FinishReport fr;
  const WorkspaceModel model = builder.finish(&fr);
  const ModelObject* found = nullptr;
  for (const ModelObject& o : model.objects) {
    if (o.target) found = &o;
  }
  ASSERT_NE(found, nullptr) << "the textureless target " << scene.objects[ti].model << " was not recognized ("
                            << model.objects.size() << " objects)";
  EXPECT_EQ(found->name, scene.objects[ti].model);
  EXPECT_LT((found->T_world_object.translation() - scene.objects[ti].T_world_object.translation()).norm(), 0.03);
  EXPECT_EQ(found->provenance.source, "recognized");
}

TEST(PipelineInputs, TargetNotInTheDatabaseIsNamed) {
  EXPECT_THROW_WITH(
      ModelBuilder(test::catalog_database(), TargetChoice{"no_such_object", std::nullopt}),
      std::invalid_argument, "no_such_object");
  // The message lists what the database holds.
  EXPECT_THROW_WITH(
      ModelBuilder(test::catalog_database(), TargetChoice{"no_such_object", std::nullopt}),
      std::invalid_argument, test::catalog_database().objects.front().name);
  // An empty database holds no target.
  EXPECT_THROW_WITH(ModelBuilder({}, TargetChoice{"mug_5", std::nullopt}), std::invalid_argument,
                    "mug_5");
}

TEST(PipelineInputs, BadParametersThrow) {
  PipelineParams p;
  p.locality_radius_m = -0.1;
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "locality_radius_m");
  p = {};
  p.locality_radius_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "locality_radius_m");
  p = {};
  p.kinematics_gate_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "kinematics_gate_m");
  p = {};
  p.kinematics_gate_m = -1;
  EXPECT_THROW_WITH(ModelBuilder({}, {}, p), std::invalid_argument, "kinematics_gate_m");
  p = {};
  p.octree.finest_leaf_m = 0;
  EXPECT_THROW(ModelBuilder({}, {}, p), std::invalid_argument);
  TargetChoice t;
  t.point = Eigen::Vector3d(0, std::numeric_limits<double>::quiet_NaN(), 0);
  EXPECT_THROW_WITH(ModelBuilder({}, t), std::invalid_argument, "target point");
  // The defaults are accepted.
  EXPECT_NO_THROW(ModelBuilder({}, {}));
}

TEST(PipelineInputs, ImageOfAnotherSizeThanTheCloud) {
  ModelBuilder b({}, {});
  PipelineView v = wall_view("odd");
  v.image = core::ImageU8(32, 24, 3, 128);
  EXPECT_THROW_WITH(b.add_view(std::move(v)), std::invalid_argument, "odd");
  PipelineView w = wall_view("odd2");
  w.image = core::ImageU8(32, 24, 3, 128);
  EXPECT_THROW_WITH(b.add_view(std::move(w)), std::invalid_argument, "differ in size");
  EXPECT_EQ(b.view_count(), 0u) << "a rejected view is not added";
}

TEST(PipelineInputs, StereoWithoutCameraOrBaseline) {
  ModelBuilder b({}, {});
  PipelineView v;
  v.name = "pair";
  v.image = core::ImageU8(64, 48, 1, 100);
  v.right = core::ImageU8(64, 48, 1, 100);
  v.baseline_m = 0.12;
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "needs its camera");
  v.camera = kSmallCam;
  v.baseline_m = 0;
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "baseline");
  v.baseline_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "baseline");
  v.baseline_m = -0.1;
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "pair");
  v.baseline_m = 0.12;
  v.image = {};
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "left image");
  EXPECT_EQ(b.view_count(), 0u);
}

TEST(PipelineInputs, PoseThatIsNotRigid) {
  ModelBuilder b({}, {});
  PipelineView v = wall_view("scaled");
  core::Pose T = core::Pose::Identity();
  T.linear() *= 2.0;
  v.T_world_camera = T;
  EXPECT_THROW_WITH(b.add_view(std::move(v)), std::invalid_argument, "not rigid");
  PipelineView w = wall_view("nan");
  core::Pose N = core::Pose::Identity();
  N.translation().x() = std::numeric_limits<double>::quiet_NaN();
  w.T_world_camera = N;
  EXPECT_THROW(b.add_view(std::move(w)), std::invalid_argument);
  EXPECT_EQ(b.view_count(), 0u);
}

TEST(PipelineInputs, AllNanCloudIsNotRegistered) {
  ModelBuilder b({}, {});
  PipelineView v = wall_view("blank");
  v.cloud = core::Cloud::organized(kSmallCam.width, kSmallCam.height);
  const ViewReport r = b.add_view(std::move(v));
  EXPECT_FALSE(r.step.registered);
  EXPECT_EQ(r.step.result.status, core::StatusCode::too_few_points);
  EXPECT_EQ(r.measured_points, 0u);
  EXPECT_EQ(r.obstacle_points, 0u);
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_FALSE(fr.status.ok());
  ASSERT_EQ(m.views.size(), 1u);
  EXPECT_FALSE(m.views[0].registered);
  EXPECT_TRUE(m.objects.empty());
  EXPECT_TRUE(m.planes.empty());
}

TEST(PipelineInputs, EmptyCloudWithoutImage) {
  ModelBuilder b({}, {});
  PipelineView v;
  v.name = "nothing";
  const ViewReport r = b.add_view(std::move(v));
  EXPECT_FALSE(r.step.registered);
  EXPECT_EQ(r.step.result.status, core::StatusCode::too_few_points);
  EXPECT_EQ(r.keypoints, 0u);
  // An image without its cloud (not a stereo pair): nothing measured either.
  PipelineView image_only = wall_view("image_only");
  image_only.cloud = {};
  const ViewReport r2 = b.add_view(std::move(image_only));
  EXPECT_FALSE(r2.step.registered);
  EXPECT_EQ(r2.step.result.status, core::StatusCode::too_few_points);
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_FALSE(fr.status.ok());
  EXPECT_EQ(m.views.size(), 2u);
  EXPECT_FALSE(m.obstacles.has_value());
}

TEST(PipelineInputs, NoViews) {
  ModelBuilder b({}, {});
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_FALSE(fr.status.ok());
  EXPECT_FALSE(fr.status.detail.empty());
  EXPECT_TRUE(m.views.empty());
  EXPECT_TRUE(m.planes.empty());
  EXPECT_TRUE(m.objects.empty());
  EXPECT_FALSE(m.obstacles.has_value());
  EXPECT_FALSE(m.locality.has_value());
}

TEST(PipelineInputs, AddViewAfterFinishAndFinishTwice) {
  ModelBuilder b({}, {});
  (void)b.add_view(wall_view("wall"));
  (void)b.finish();
  EXPECT_THROW(b.add_view(wall_view("late")), std::logic_error);
  EXPECT_THROW(b.finish(), std::logic_error);
}

TEST(PipelineInputs, WallViewGivesAPlaneAndAnOctree) {
  // The wall 1 m in front of the camera (world = camera): one plane z = 1, and the space in
  // front of it empty in the octree.
  ModelBuilder b({}, {});
  const ViewReport r = b.add_view(wall_view("wall"));
  EXPECT_TRUE(r.step.registered) << core::to_string(r.step.result.status);
  EXPECT_EQ(r.measured_points, static_cast<std::size_t>(kSmallCam.width * kSmallCam.height));
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;
  ASSERT_GE(m.planes.size(), 1u);
  EXPECT_TRUE(plane_near(m.planes[0].plane, core::Plane::from_point_normal({0, 0, 1}, {0, 0, -1}),
                         0.5, 0.002));
  ASSERT_TRUE(m.obstacles.has_value());
  EXPECT_EQ(m.obstacles->state_at({0, 0, 0.5}), octree::CellState::empty);
  EXPECT_EQ(m.obstacles->state_at({0, 0, 1.5}), octree::CellState::unknown);
}

TEST(PipelineInputs, BlankViewDoesNotBlockTheOthers) {
  // A blank view first (a sensor dropout) must not fix the world with nothing in it: the wall
  // view after it registers and gives the model its plane, whose provenance names view 1.
  ModelBuilder b({}, {});
  PipelineView blank = wall_view("blank");
  blank.cloud = core::Cloud::organized(kSmallCam.width, kSmallCam.height);
  PipelineView blank_again = blank;
  blank_again.name = "blank_again";
  const ViewReport r0 = b.add_view(std::move(blank));
  const ViewReport r1 = b.add_view(wall_view("wall"));
  const ViewReport r2 = b.add_view(std::move(blank_again));
  EXPECT_FALSE(r0.step.registered);
  EXPECT_EQ(r0.step.result.status, core::StatusCode::too_few_points);
  EXPECT_TRUE(r1.step.registered) << core::to_string(r1.step.result.status);
  EXPECT_FALSE(r2.step.registered);
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;
  ASSERT_EQ(m.views.size(), 3u);
  EXPECT_FALSE(m.views[0].registered);
  EXPECT_EQ(m.views[0].status, "too_few_points");
  EXPECT_TRUE(m.views[1].registered);
  EXPECT_FALSE(m.views[2].registered);
  ASSERT_EQ(m.planes.size(), 1u);
  EXPECT_TRUE(plane_near(m.planes[0].plane, core::Plane::from_point_normal({0, 0, 1}, {0, 0, -1}),
                         0.5, 0.002));
  EXPECT_EQ(m.planes[0].provenance.first_view, 1);
  EXPECT_EQ(m.planes[0].provenance.last_view, 1);
  EXPECT_EQ(m.planes[0].provenance.views, 1);
  ASSERT_TRUE(m.obstacles.has_value());
  EXPECT_EQ(m.obstacles->state_at({0, 0, 0.5}), octree::CellState::empty);
  EXPECT_EQ(m.obstacles_provenance.first_view, 1);
  EXPECT_EQ(m.obstacles_provenance.last_view, 1);
  EXPECT_EQ(m.obstacles_provenance.views, 1);
}

TEST(PipelineInputs, UnorganizedCloudWithAnImage) {
  ModelBuilder b({}, {});
  PipelineView v = wall_view("flat");
  v.cloud.width = v.cloud.size();
  v.cloud.height = 1;
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "view flat");
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "organized");
  // Without its image it is a plain cloud: planes and registration, no keypoints, no octree
  // (no pixel grid for the free space).
  v.image = {};
  v.camera.reset();
  const ViewReport r = b.add_view(std::move(v));
  EXPECT_TRUE(r.step.registered) << core::to_string(r.step.result.status);
  EXPECT_EQ(r.keypoints, 0u);
  EXPECT_EQ(r.planes, 1u);
  EXPECT_EQ(r.obstacle_points, 0u);
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;
  EXPECT_EQ(m.planes.size(), 1u);
  EXPECT_FALSE(m.obstacles.has_value());
}

TEST(PipelineInputs, CameraOfAnotherSizeThanTheCloud) {
  ModelBuilder b({}, {});
  PipelineView v = wall_view("small_camera");
  v.camera = core::PinholeCamera{60, 60, 15.5, 11.5, 32, 24, 0.1, 10.0};
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "view small_camera");
  EXPECT_THROW_WITH(b.add_view(v), std::invalid_argument, "differ in size");
  EXPECT_EQ(b.view_count(), 0u);
}

TEST(PipelineInputs, CameraFittedWhenNotGiven) {
  // The organized cloud was made with kSmallCam: the fitted pinhole is that camera.
  ModelBuilder b({}, {});
  PipelineView v = wall_view("no_camera");
  v.camera.reset();
  const ViewReport r = b.add_view(std::move(v));
  EXPECT_TRUE(r.step.registered);
  ASSERT_TRUE(r.camera.has_value());
  EXPECT_EQ(r.camera->width, kSmallCam.width);
  EXPECT_EQ(r.camera->height, kSmallCam.height);
  EXPECT_NEAR(r.camera->fx, kSmallCam.fx, 1e-3);
  EXPECT_NEAR(r.camera->fy, kSmallCam.fy, 1e-3);
  EXPECT_NEAR(r.camera->cx, kSmallCam.cx, 1e-3);
  EXPECT_NEAR(r.camera->cy, kSmallCam.cy, 1e-3);
  const WorkspaceModel m = b.finish();
  ASSERT_TRUE(m.obstacles.has_value());
  EXPECT_EQ(m.obstacles->state_at({0, 0, 0.5}), octree::CellState::empty);
}

TEST(PipelineInputs, NonFinitePointsAreIgnored) {
  // Every 7th point NaN, every 11th +Inf in z, every 13th -Inf in x (a quarter of the points):
  // the rest still give the wall. The wall has 3072 points, so min_inliers goes from its 3000 to
  // 1000, both for the view's planes and for the model's (the registrar's plane update has its
  // own extraction parameters).
  PipelineParams params;
  params.planes.min_inliers = 1000;
  params.registration.planes.extraction.min_inliers = 1000;
  ModelBuilder b({}, {}, params);
  PipelineView v = wall_view("holes");
  std::size_t finite = 0;
  for (std::size_t i = 0; i < v.cloud.size(); ++i) {
    if (i % 7 == 0) {
      v.cloud.positions[i].setConstant(std::numeric_limits<float>::quiet_NaN());
    } else if (i % 11 == 0) {
      v.cloud.positions[i].z() = std::numeric_limits<float>::infinity();
    } else if (i % 13 == 0) {
      v.cloud.positions[i].x() = -std::numeric_limits<float>::infinity();
    } else {
      ++finite;
    }
  }
  const ViewReport r = b.add_view(std::move(v));
  EXPECT_TRUE(r.step.registered) << core::to_string(r.step.result.status);
  EXPECT_EQ(r.measured_points, finite);
  EXPECT_LE(r.obstacle_points, finite);
  FinishReport fr;
  const WorkspaceModel m = b.finish(&fr);
  EXPECT_TRUE(fr.status.ok()) << fr.status.detail;
  ASSERT_GE(m.planes.size(), 1u);
  EXPECT_TRUE(plane_near(m.planes[0].plane, core::Plane::from_point_normal({0, 0, 1}, {0, 0, -1}),
                         0.5, 0.002));
  ASSERT_TRUE(m.obstacles.has_value());
  EXPECT_EQ(m.obstacles->state_at({0, 0, 0.5}), octree::CellState::empty);
  for (const Eigen::Vector3f& p : b.obstacle_sample()) EXPECT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace wsm::scene
