// SPDX-License-Identifier: BSD-3-Clause
// Recognition against ground truth: analytic feature sets (verification), the simulator's
// cluttered scenes (RGB-D and stereo), several instances, substitution, bad inputs.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "support/recognition_eval.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::recognize {
namespace {

// ---- analytic: a model of random descriptors on a box, and a scene made from it ----------

struct Synthetic {
  ObjectDatabase db;
  features::KeypointSet scene;
  core::Pose T_scene_object = core::Pose::Identity();
  std::size_t true_matches = 0;
};

Synthetic synthetic_scene(int features, int outliers, bool collinear, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  std::uniform_int_distribution<int> byte(0, 255);
  Synthetic s;
  ObjectEntry e;
  e.name = "synthetic";
  e.mesh = core::make_box({0.16, 0.16, 0.16});
  e.height_m = 0.16;
  e.radius_m = 0.14;
  for (int i = 0; i < features; ++i) {
    features::Keypoint3D k;
    k.position = collinear ? Eigen::Vector3f(static_cast<float>(u(rng)), 0, 0)
                           : Eigen::Vector3f(static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(u(rng)));
    e.features.keypoints.push_back(k);
    for (int c = 0; c < features::kDescriptorSize; ++c) e.features.descriptors.push_back(static_cast<std::uint8_t>(byte(rng)));
  }
  e.feature_views.assign(e.features.size(), 1);
  s.T_scene_object = core::make_pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                                     Eigen::Vector3d(0.1, -0.05, 0.9));
  // Every model feature seen in the scene at its true place, plus outliers: copies of model
  // descriptors at wrong places, half a metre behind the object (false matches that a ratio
  // test cannot catch: their descriptors are exact).
  for (std::size_t i = 0; i < e.features.size(); ++i) {
    s.scene.push_back(e.features, i);
    s.scene.keypoints.back().position = (s.T_scene_object * e.features.keypoints[i].position.cast<double>()).cast<float>();
  }
  s.true_matches = e.features.size();
  for (int o = 0; o < outliers; ++o) {
    s.scene.push_back(e.features, static_cast<std::size_t>(o) % e.features.size());
    s.scene.keypoints.back().position = Eigen::Vector3f(static_cast<float>(u(rng) * 3), static_cast<float>(u(rng) * 3), 1.5f);
  }
  s.db.objects.push_back(std::move(e));
  return s;
}

TEST(Recognizer, TriangleConstraintRejectsFalseMatches) {
  const Synthetic s = synthetic_scene(40, 25, false, 1);
  const Recognizer rec(s.db, {.threads = 1});
  const Recognition r = rec.recognize({.keypoints = &s.scene});
  ASSERT_EQ(r.status.code, core::StatusCode::ok) << r.status.detail;
  ASSERT_EQ(r.detections.size(), 1U);
  const Detection& d = r.detections[0];
  EXPECT_LT(core::translation_error_m(d.T_scene_object, s.T_scene_object), 1e-4);
  EXPECT_LT(core::rotation_error_rad(d.T_scene_object, s.T_scene_object), 1e-4);
  EXPECT_EQ(static_cast<std::size_t>(d.matches), s.true_matches);  // every true match, no false one
  for (const std::uint32_t k : d.keypoints) EXPECT_LT(k, s.true_matches);
  EXPECT_EQ(r.stats.matches, s.true_matches + 25);
}

TEST(Recognizer, WithoutTheConstraintFalseMatchesBiasThePose) {
  // The ablation of seed 000 §3.2: one pose from all matches, 2×-mean rejection (seed 002).
  const Synthetic s = synthetic_scene(40, 25, false, 2);
  RecognizeParams p;
  p.triangle_constraint = false;
  p.threads = 1;
  const Recognizer with(s.db, {.threads = 1}), without(s.db, p);
  const Recognition a = with.recognize({.keypoints = &s.scene}), b = without.recognize({.keypoints = &s.scene});
  ASSERT_FALSE(a.detections.empty());
  const double err_with = core::translation_error_m(a.detections[0].T_scene_object, s.T_scene_object);
  const double err_without =
      b.detections.empty() ? 1e9 : core::translation_error_m(b.detections[0].T_scene_object, s.T_scene_object);
  EXPECT_LT(err_with, 1e-4);
  EXPECT_GT(err_without, 10 * err_with);
}

TEST(Recognizer, CollinearMatchesGiveNoPose) {
  const Synthetic s = synthetic_scene(30, 0, true, 3);
  const Recognizer rec(s.db);
  const Recognition r = rec.recognize({.keypoints = &s.scene});
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(r.status.code, core::StatusCode::not_found);
}

TEST(Recognizer, BadAndEmptyInputs) {
  const Synthetic s = synthetic_scene(20, 0, false, 4);
  const Recognizer rec(s.db);
  EXPECT_THROW(rec.recognize({}), std::invalid_argument);  // no keypoint set
  const features::KeypointSet none;
  EXPECT_EQ(rec.recognize({.keypoints = &none}).status.code, core::StatusCode::too_few_points);
  features::KeypointSet broken = s.scene;
  broken.descriptors.pop_back();
  EXPECT_THROW(rec.recognize({.keypoints = &broken}), std::invalid_argument);
  const std::vector<std::uint32_t> past = {static_cast<std::uint32_t>(s.scene.size())};
  EXPECT_THROW(rec.recognize({.keypoints = &s.scene, .search = &past}), std::invalid_argument);
  // Two keypoints: fewer than three matches.
  features::KeypointSet two;
  two.push_back(s.scene, 0);
  two.push_back(s.scene, 1);
  const Recognition r2 = rec.recognize({.keypoints = &two});
  EXPECT_EQ(r2.status.code, core::StatusCode::too_few_points);
  EXPECT_TRUE(r2.detections.empty());
  // Unrelated descriptors: nothing passes the distance limit.
  features::KeypointSet noise = s.scene;
  std::mt19937 rng(1);
  for (auto& b : noise.descriptors) b = static_cast<std::uint8_t>(rng() & 0xff);
  EXPECT_TRUE(rec.recognize({.keypoints = &noise}).detections.empty());
  // Bad parameters and entries.
  EXPECT_THROW(Recognizer(s.db, {.ratio = 0}), std::invalid_argument);
  EXPECT_THROW(Recognizer(s.db, {.min_matches = 2}), std::invalid_argument);
  ObjectDatabase no_mesh;
  no_mesh.objects.emplace_back();
  no_mesh.objects.back().name = "x";
  EXPECT_THROW(Recognizer{no_mesh}, std::invalid_argument);
}

TEST(Recognizer, DegenerateModelsAndMismatchedInputs) {
  Synthetic s = synthetic_scene(20, 0, false, 6);
  // A non-finite vertex is refused (it would make the surface sampling run away).
  ObjectDatabase nan_db = s.db;
  nan_db.objects[0].mesh.vertices[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(Recognizer{nan_db}, std::invalid_argument);
  // A zero-area mesh has no surface to place: it is never detected, and nothing crashes, with
  // or without a cloud to refine against.
  ObjectDatabase flat = s.db;
  for (auto& v : flat.objects[0].mesh.vertices) v.z() = 0, v.y() = 0;
  const Recognizer rec_flat(flat);
  core::Cloud cloud = core::Cloud::unorganized(s.scene.size());
  for (std::size_t i = 0; i < s.scene.size(); ++i) cloud.positions[i] = s.scene.keypoints[i].position;
  EXPECT_TRUE(rec_flat.recognize({.keypoints = &s.scene, .cloud = &cloud}).detections.empty());
  // The camera must be the organized cloud's.
  const Recognizer rec(s.db);
  const core::Cloud organized = core::Cloud::organized(32, 24);
  EXPECT_THROW(rec.recognize({.keypoints = &s.scene, .cloud = &organized, .camera = test::kEvalCamera}),
               std::invalid_argument);
  EXPECT_THROW(Recognizer(s.db, {.max_scale_ratio = 0.5}), std::invalid_argument);
  // An unorganized cloud: ICP still runs (no depth check), the pose stays right.
  const Recognition r = rec.recognize({.keypoints = &s.scene, .cloud = &cloud});
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_LT(core::translation_error_m(r.detections[0].T_scene_object, s.T_scene_object), 0.005);
}

TEST(Recognizer, ModelWithoutFeaturesIsListedAndNeverFound) {
  Synthetic s = synthetic_scene(20, 0, false, 5);
  ObjectEntry plain;
  plain.name = "plain";
  plain.mesh = core::make_box({0.1, 0.1, 0.1});
  s.db.objects.push_back(plain);
  const Recognizer rec(s.db);
  ASSERT_EQ(rec.featureless().size(), 1U);
  EXPECT_EQ(rec.featureless()[0], "plain");
  const Recognition r = rec.recognize({.keypoints = &s.scene});
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_EQ(r.detections[0].model, "synthetic");
  // A database of featureless models only: no matches, a status.
  ObjectDatabase only;
  only.objects.push_back(plain);
  EXPECT_EQ(Recognizer(only).recognize({.keypoints = &s.scene}).status.code, core::StatusCode::too_few_points);
}

// ---- the simulator's scenes ------------------------------------------------------------

struct SceneRun {
  int objects = 0, detected = 0, false_positives = 0;
  std::vector<double> t_err, r_err;
};

core::Pose view_of(const sim::Scene& s, std::uint64_t seed, double distance) {
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  const double az = -1.57 + 0.5 * std::sin(1.7 * static_cast<double>(seed));
  return sim::views_around(t, 1, distance, 0.75, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

SceneRun run_scenes(sim::SensorKind kind, int first_seed, int scenes) {
  const ObjectDatabase& db = test::catalog_database();
  const Recognizer rec(db);
  SceneRun run;
  for (int seed = first_seed; seed < first_seed + scenes; ++seed) {
    const sim::Scene scene = sim::generate_scene({.seed = static_cast<std::uint64_t>(seed), .known_objects = 4, .clutter_objects = 4});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, static_cast<std::uint64_t>(seed), 0.8), kind,
                                                      static_cast<std::uint64_t>(seed));
    const Recognition r = rec.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
    const test::ViewOutcome o = test::score_view(scene, v, r);
    run.false_positives += o.false_positives;
    for (const test::ObjectOutcome& oc : o.objects) {
      if (oc.visible < 0.5 || oc.pixels < 1000) continue;
      ++run.objects;
      run.detected += oc.detected;
      if (oc.detected) {
        run.t_err.push_back(oc.translation_error_m);
        run.r_err.push_back(oc.rotation_error_deg);
      }
    }
  }
  return run;
}

TEST(Recognizer, ClutteredScenesRgbd) {
  const SceneRun r = run_scenes(sim::SensorKind::rgbd, 1, 6);
  ASSERT_GT(r.objects, 10);
  EXPECT_GE(r.detected, r.objects * 9 / 10) << r.detected << " of " << r.objects;
  EXPECT_EQ(r.false_positives, 0);
  EXPECT_LT(test::median_of(r.t_err), 0.005);
  EXPECT_LT(test::median_of(r.r_err), 2.0);
}

TEST(Recognizer, ClutteredScenesStereo) {
  const SceneRun r = run_scenes(sim::SensorKind::stereo, 11, 6);
  ASSERT_GT(r.objects, 10);
  EXPECT_GE(r.detected, r.objects * 8 / 10) << r.detected << " of " << r.objects;
  EXPECT_LE(r.false_positives, 1);
  EXPECT_LT(test::median_of(r.t_err), 0.005);
  EXPECT_LT(test::median_of(r.r_err), 2.0);
}

TEST(Recognizer, NoDetectionsWithoutKnownObjects) {
  const Recognizer rec(test::catalog_database());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const sim::Scene scene = sim::generate_scene({.seed = seed, .known_objects = 0, .clutter_objects = 6});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, seed, 0.9), sim::SensorKind::rgbd, seed);
    const Recognition r = rec.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
    EXPECT_TRUE(r.detections.empty()) << "seed " << seed << ": " << r.detections.size() << " detections, first "
                                      << (r.detections.empty() ? "" : r.detections[0].model);
  }
}

TEST(Recognizer, SeveralInstancesOfOneModel) {
  // Eight known objects from a catalog of six: two models stand on the table twice.
  const Recognizer rec(test::catalog_database());
  int twice_visible = 0, twice_found = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const sim::Scene scene = sim::generate_scene({.seed = seed, .known_objects = 8, .clutter_objects = 0});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const core::Pose pose = sim::look_at({0, -0.75, 1.45}, {0, 0, 0.74});
    const test::EvalView v = test::simulate_eval_view(sr, scene, pose, sim::SensorKind::rgbd, seed);
    const Recognition r = rec.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
    const test::ViewOutcome o = test::score_view(scene, v, r);
    EXPECT_EQ(o.false_positives, 0);
    for (std::size_t a = 0; a < o.objects.size(); ++a) {
      for (std::size_t b = a + 1; b < o.objects.size(); ++b) {
        if (o.objects[a].model != o.objects[b].model) continue;
        if (o.objects[a].detected && o.objects[b].detected) ++twice_found;
        if (o.objects[a].visible > 0.8 && o.objects[b].visible > 0.8) ++twice_visible;
      }
    }
  }
  EXPECT_GT(twice_found, 0);
  EXPECT_GE(twice_found, twice_visible / 2);
}

TEST(Recognizer, SameDetectionsAtAnyThreadCount) {
  const sim::Scene scene = sim::generate_scene({.seed = 4, .known_objects = 4, .clutter_objects = 4});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, 4, 0.8), sim::SensorKind::rgbd, 4);
  const Recognizer one(test::catalog_database(), {.threads = 1}), two(test::catalog_database(), {.threads = 2});
  const Recognition a = one.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
  const Recognition b = two.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
  ASSERT_FALSE(a.detections.empty());
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_EQ(a.detections[i].model, b.detections[i].model);
    EXPECT_TRUE(a.detections[i].T_scene_object.isApprox(b.detections[i].T_scene_object, 0));
    EXPECT_EQ(a.detections[i].keypoints, b.detections[i].keypoints);
  }
  EXPECT_EQ(a.explained, b.explained);
}

TEST(Recognizer, SearchSpaceAndSubstitution) {
  const sim::Scene scene = sim::generate_scene({.seed = 6, .known_objects = 4, .clutter_objects = 4});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  // From farther and higher, so the floor and wall are in view and the search space matters.
  const Eigen::Vector3d t = scene.target().T_world_object.translation();
  const core::Pose pose = sim::look_at(t + Eigen::Vector3d(0, -1.1, 0.6), t);
  const test::EvalView v = test::simulate_eval_view(sr, scene, pose, sim::SensorKind::rgbd, 6);
  double tallest = 0;
  for (const auto& e : test::catalog_database().objects) tallest = std::max(tallest, e.height_m + 0.02);
  const std::vector<std::uint32_t> space = test::eval_search_space(v, tallest);
  ASSERT_FALSE(space.empty());
  EXPECT_LT(space.size(), v.keys.size());
  const Recognizer rec(test::catalog_database());
  const Recognition all = rec.recognize({.keypoints = &v.keys, .cloud = &v.cloud, .camera = v.frame.camera});
  const Recognition reduced = rec.recognize({.keypoints = &v.keys, .search = &space, .cloud = &v.cloud, .camera = v.frame.camera});
  EXPECT_EQ(reduced.stats.keypoints, space.size());
  ASSERT_FALSE(reduced.detections.empty());
  EXPECT_GE(reduced.detections.size() + 1, all.detections.size());  // the objects are all on the table
  // Substitution: the explained points are the detected objects' own (ground-truth labels).
  std::set<std::uint32_t> detected_labels;
  for (const Detection& d : reduced.detections) {
    for (const sim::SceneObject& o : scene.objects) {
      const core::Pose gt = v.frame.T_world_camera.inverse() * o.T_world_object;
      if (o.model == d.model && core::translation_error_m(d.T_scene_object, gt) < 0.03) detected_labels.insert(o.label());
    }
  }
  ASSERT_FALSE(detected_labels.empty());
  std::size_t explained = 0, on_detected = 0, object_points = 0, object_explained = 0;
  for (std::size_t i = 0; i < v.cloud.size(); ++i) {
    if (!v.cloud.is_finite(i)) continue;
    const bool mine = detected_labels.count(v.frame.labels.data[i]) > 0;
    object_points += mine;
    if (reduced.explained[i]) {
      ++explained;
      on_detected += mine;
      object_explained += mine;
    }
  }
  EXPECT_GT(static_cast<double>(on_detected) / static_cast<double>(explained), 0.9);
  EXPECT_GT(static_cast<double>(object_explained) / static_cast<double>(object_points), 0.9);
}

}  // namespace
}  // namespace wsm::recognize
