// SPDX-License-Identifier: BSD-3-Clause
// Feature + plane registration and the growing-model registrar against the simulator's ground
// truth (camera poses of rendered RGB-D and stereo views), and their bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "support/recognition_eval.h"
#include "wsm/core/cloud.h"
#include "wsm/registration/model_registrar.h"
#include "wsm/registration/register_views.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::registration {
namespace {

struct PoseError {
  double cm = 0, deg = 0;
};

PoseError error_of(const core::Pose& truth, const core::Pose& estimate) {
  const core::Pose E = truth.inverse() * estimate;
  return {E.translation().norm() * 100, Eigen::AngleAxisd(E.linear()).angle() * 180 / M_PI};
}

struct SimSequence {
  std::vector<core::Pose> poses;  ///< ground truth T_world_camera
  std::vector<PreparedView> views;
};

// `count` views around the target, 0.8 m away, 15° of azimuth apart (seed 000 §3.4).
SimSequence simulate_sequence(sim::SensorKind kind, std::uint64_t seed, int count, double step_rad = 0.26) {
  const double spread_rad = step_rad * (count - 1);
  const sim::Scene scene = sim::generate_scene({.seed = seed, .known_objects = 4, .clutter_objects = 3});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const Eigen::Vector3d t = scene.target().T_world_object.translation();
  SimSequence s;
  s.poses = sim::views_around(t, count, 0.8, 0.75, spread_rad, t + Eigen::Vector3d(0, -1, 0));
  for (int i = 0; i < count; ++i) {
    test::EvalView v = test::simulate_eval_view(sr, scene, s.poses[static_cast<std::size_t>(i)], kind,
                                                seed * 100 + static_cast<std::uint64_t>(i));
    s.views.push_back(prepare_view(std::move(v.keys), std::move(v.cloud)));
  }
  return s;
}

class SimPairs : public ::testing::TestWithParam<sim::SensorKind> {};

TEST_P(SimPairs, FeaturesAndPlanesRecoverTheCameraMotion) {
  const SimSequence s = simulate_sequence(GetParam(), 11, 3);
  for (std::size_t b = 1; b < s.views.size(); ++b) {
    const std::size_t a = b - 1;
    const core::Pose truth = s.poses[a].inverse() * s.poses[b];
    for (const Method m : {Method::features, Method::features_icp}) {
      RegisterParams p;
      p.method = m;
      const RegistrationResult r = register_views(s.views[a].view(), s.views[b].view(), p);
      ASSERT_EQ(r.status, core::StatusCode::ok) << to_string(m) << " view " << b;
      const PoseError e = error_of(truth, r.T_target_source);
      EXPECT_LT(e.cm, 1.0) << to_string(m) << " view " << b;
      EXPECT_LT(e.deg, 1.0) << to_string(m) << " view " << b;
      EXPECT_GE(r.inliers, 8u);
      // ICP on noisy dense stereo may stop at its iteration limit (converged false, pose kept).
      if (m == Method::features) {
        EXPECT_TRUE(r.converged);
      }
      EXPECT_GT(r.planar_keypoints, 0u) << "the table's keypoints are on a plane";
      EXPECT_TRUE(r.covariance.diagonal().allFinite());
      EXPECT_GT(r.covariance(3, 3), 0.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sensors, SimPairs, ::testing::Values(sim::SensorKind::rgbd, sim::SensorKind::stereo),
                         [](const auto& p) { return p.param == sim::SensorKind::rgbd ? "rgbd" : "stereo"; });

// The source view's data moved by a large rigid motion M (a quarter turn and 0.6 m): SIFT
// descriptors do not change, so features find truth · M⁻¹; ICP from the identity cannot.
TEST(Registration, FeaturesSucceedWhereIcpFromIdentityFails) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 12, 2);
  core::Pose M = core::Pose::Identity();
  M.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(0.2, 1, 0.3).normalized()));
  M.pretranslate(Eigen::Vector3d(0.4, -0.3, 0.35));
  PreparedView moved = s.views[1];
  moved.cloud = core::transformed(moved.cloud, M);
  for (features::Keypoint3D& k : moved.keypoints.keypoints) k.position = (M * k.position.cast<double>()).cast<float>();
  for (planes::ExtractedPlane& p : moved.planes) {
    p.plane.normal = M.linear() * p.plane.normal;
    p.plane.offset -= p.plane.normal.dot(M.translation());
    p.plane.has_bounds = false;
  }
  const core::Pose truth = s.poses[0].inverse() * s.poses[1] * M.inverse();
  RegisterParams p;
  p.method = Method::icp;
  EXPECT_GT(error_of(truth, register_views(s.views[0].view(), moved.view(), p).T_target_source).cm, 10.0);
  for (const Method m : {Method::features, Method::features_icp}) {
    p.method = m;
    const RegistrationResult r = register_views(s.views[0].view(), moved.view(), p);
    ASSERT_EQ(r.status, core::StatusCode::ok) << to_string(m);
    EXPECT_LT(error_of(truth, r.T_target_source).cm, 1.0) << to_string(m);
  }
  // A guess a few centimetres off, as from arm kinematics, gates the matches and changes nothing.
  core::Pose guess = truth;
  guess.pretranslate(Eigen::Vector3d(0.02, -0.015, 0.01));
  FeatureRegistrationParams gated;
  gated.guess_gate_m = 0.1;
  const RegistrationResult g = register_features(s.views[0].view(), moved.view(), gated, guess);
  ASSERT_EQ(g.status, core::StatusCode::ok);
  EXPECT_LT(error_of(truth, g.T_target_source).cm, 1.0);
}

// The simulator's table cloth is one print tiled 4 × 4. Views 45° and 60° apart share little,
// and the transform shifted by one tile (30 cm) gets more keypoint matches than the true one
// (135 against 82, 103 against 61 on this scene): sequential RANSAC finds both, and the views'
// points choose the true one.
TEST(Registration, RepeatedTextureIsToldApartByThePoints) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 11, 5);
  for (const std::size_t b : {std::size_t{3}, std::size_t{4}}) {
    const RegistrationResult r = register_features(s.views[0].view(), s.views[b].view());
    ASSERT_EQ(r.status, core::StatusCode::ok) << "view " << b;
    EXPECT_GE(r.hypotheses, 2u) << "view " << b;
    EXPECT_LT(error_of(s.poses[0].inverse() * s.poses[b], r.T_target_source).cm, 1.0) << "view " << b;
  }
}

TEST(Registration, WithoutPlanesFallsBackToAllKeypoints) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 13, 2);
  PreparedView a = s.views[0];
  a.planes.clear();  // no planes found: the reduced set is empty
  const RegistrationResult r = register_features(a.view(), s.views[1].view());
  ASSERT_EQ(r.status, core::StatusCode::ok);
  EXPECT_FALSE(r.used_planes);
  EXPECT_EQ(r.planar_keypoints, 0u);
  EXPECT_LT(error_of(s.poses[0].inverse() * s.poses[1], r.T_target_source).cm, 1.0);
}

TEST(Registration, IdenticalViewsGiveTheIdentity) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 14, 1);
  for (const Method m : {Method::features, Method::icp, Method::features_icp}) {
    RegisterParams p;
    p.method = m;
    const RegistrationResult r = register_views(s.views[0].view(), s.views[0].view(), p);
    ASSERT_EQ(r.status, core::StatusCode::ok) << to_string(m);
    const PoseError e = error_of(core::Pose::Identity(), r.T_target_source);
    // ICP pairs a subsample of the source with another of the target: within half a millimetre.
    EXPECT_LT(e.cm, 0.05) << to_string(m);
    EXPECT_LT(e.deg, 0.05) << to_string(m);
  }
}

TEST(Registration, BadInputsGiveStatusesNotCrashes) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 15, 1);
  const PreparedView& a = s.views[0];
  // An empty view.
  const features::KeypointSet no_keys;
  const core::Cloud no_points;
  const RegistrationView empty{&no_keys, &no_points, {}, nullptr};
  for (const Method m : {Method::features, Method::icp, Method::features_icp}) {
    RegisterParams p;
    p.method = m;
    EXPECT_EQ(register_views(a.view(), empty, p).status, core::StatusCode::too_few_points) << to_string(m);
    EXPECT_EQ(register_views(empty, a.view(), p).status, core::StatusCode::too_few_points) << to_string(m);
  }
  // Too few keypoints: fewer than the 8 inliers a result needs.
  features::KeypointSet few;
  for (std::size_t i = 0; i < 7; ++i) few.push_back(a.keypoints, i);
  EXPECT_EQ(register_features(a.view(), {&few, nullptr, {}, nullptr}).status, core::StatusCode::too_few_points);
  // No overlap: the same keypoints with descriptors from another place entirely (every
  // descriptor byte rotated): nothing consistent matches.
  features::KeypointSet other = a.keypoints;
  for (std::uint8_t& d : other.descriptors) d = static_cast<std::uint8_t>(255 - d);
  const RegistrationResult none = register_features(a.view(), {&other, &a.cloud, {}, nullptr});
  EXPECT_EQ(none.status, core::StatusCode::not_found);
  // NaN keypoint positions are skipped.
  features::KeypointSet nan = a.keypoints;
  for (std::size_t i = 0; i < nan.size(); i += 2) nan.keypoints[i].position.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(register_features(a.view(), {&nan, nullptr, {}, nullptr}).status, core::StatusCode::ok);
  // Missing inputs and bad parameters throw with a message.
  RegisterParams p;
  p.method = Method::icp;
  EXPECT_THROW(register_views(a.view(), {&a.keypoints, nullptr, {}, nullptr}, p), std::invalid_argument);
  EXPECT_THROW(register_features(a.view(), {nullptr, &a.cloud, {}, nullptr}), std::invalid_argument);
  FeatureRegistrationParams bad;
  bad.ratio = 0;
  EXPECT_THROW(register_features(a.view(), a.view(), bad), std::invalid_argument);
  EXPECT_FALSE(parse_method("sift"));
  EXPECT_EQ(parse_method("features+icp"), Method::features_icp);
}

TEST(ModelRegistrar, FiveViewsIntoOneModel) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 16, 5);
  ModelRegistrar model;
  for (std::size_t i = 0; i < s.views.size(); ++i) {
    const ModelStep step = model.add(s.views[i].view());
    ASSERT_TRUE(step.registered) << "view " << i;
    // The world frame is the first view's camera frame.
    const PoseError e = error_of(s.poses[0].inverse() * s.poses[i], step.T_world_view);
    EXPECT_LT(e.cm, 1.0) << "view " << i;
    EXPECT_LT(e.deg, 1.0) << "view " << i;
  }
  EXPECT_EQ(model.poses().size(), 5u);
  // The table is one plane of the model, seen in every view: z = table height in the world.
  ASSERT_FALSE(model.planes().empty());
  int table_views = 0;
  for (const auto& p : model.planes()) table_views = std::max(table_views, p.views);
  EXPECT_EQ(table_views, 5);
}

TEST(ModelRegistrar, TheFirstViewAtItsGuessFixesTheWorld) {
  const SimSequence s = simulate_sequence(sim::SensorKind::rgbd, 17, 2);
  ModelRegistrar model;
  EXPECT_TRUE(model.add(s.views[0].view(), s.poses[0]).registered);
  const ModelStep step = model.add(s.views[1].view());
  ASSERT_TRUE(step.registered);
  EXPECT_LT(error_of(s.poses[1], step.T_world_view).cm, 1.0);
  // An empty view is reported, not added.
  const features::KeypointSet no_keys;
  const core::Cloud no_points;
  const ModelStep empty = model.add({&no_keys, &no_points, {}, nullptr});
  EXPECT_FALSE(empty.registered);
  EXPECT_EQ(model.poses().size(), 3u);
}

}  // namespace
}  // namespace wsm::registration
