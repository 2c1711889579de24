// SPDX-License-Identifier: BSD-3-Clause
// View registration on real data against ground truth (7-Scenes redkitchen: features+icp on
// pairs 5 and 20 frames apart; Stanford bunny: point-to-plane ICP on bun000-bun045), skipped
// when ../shared/data is absent; and the bad inputs of tests/support/registration_eval.h
// (synthetic, always run) with the status each must give.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "support/registration_eval.h"
#include "support/test_support.h"
#include "wsm/io/ply.h"
#include "wsm/registration/icp.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {
namespace {

constexpr double kDeg = M_PI / 180;

// 7-Scenes frames prepared once per process (keypoints and planes take ~0.3 s a frame).
const test::FrameView& seven_scenes_frame(const io::DatasetReader& dataset, std::size_t i) {
  static std::map<std::size_t, std::unique_ptr<test::FrameView>> cache;
  auto& v = cache[i];
  if (!v) v = std::make_unique<test::FrameView>(test::make_frame_view(dataset.read(i)));
  return *v;
}

class RegistrationRealGap : public ::testing::TestWithParam<std::size_t> {};

// features+icp (the default method) within 2 cm and 2° of the ground truth on pairs spread over
// the 100 frames. Measured (eval_registration at 3bc25b2, start frames every 3rd): gap 5, 32 of
// 32 pairs within 2 cm and 2°, median 0.58 cm / 0.24°; gap 20, 24 of 27, median 1.09 cm /
// 0.44°. Here: 0.4-1.3 cm at gap 5; 0.4, 0.4 and 1.5 cm (60-80, the closest to the bound) at 20.
TEST_P(RegistrationRealGap, SevenScenesFeaturesIcpWithin2cm2deg) {
  WSM_REQUIRE_DATA(folder, "sevenscenes_redkitchen");
  const auto dataset = io::open_dataset(folder);
  ASSERT_GE(dataset->size(), 100u);
  const std::size_t gap = GetParam();
  for (std::size_t a : {0u, 30u, 60u}) {
    const std::size_t b = a + gap;
    SCOPED_TRACE(testing::Message() << "frames " << a << " (target) and " << b);
    const test::FrameView& ta = seven_scenes_frame(*dataset, a);
    const test::FrameView& sb = seven_scenes_frame(*dataset, b);
    const core::Pose truth = test::relative_pose(ta.T_world_camera, sb.T_world_camera);
    const RegistrationResult r = register_views(ta.prepared.view(), sb.prepared.view());
    EXPECT_EQ(r.status, core::StatusCode::ok);
    EXPECT_LT(core::translation_error_m(r.T_target_source, truth), 0.02);
    EXPECT_LT(core::rotation_error_rad(r.T_target_source, truth), 2 * kDeg);
    std::printf(
        "frames %zu-%zu: %.2f cm, %.2f deg (ground truth %.1f cm, %.1f deg apart), %zu matches, "
        "planes %s\n",
        a, b, 100 * core::translation_error_m(r.T_target_source, truth),
        core::rotation_error_rad(r.T_target_source, truth) / kDeg, 100 * truth.translation().norm(),
        core::rotation_error_rad(truth, core::Pose::Identity()) / kDeg, r.matches,
        r.used_planes ? "used" : "not used");
  }
}

INSTANTIATE_TEST_SUITE_P(SevenScenes, RegistrationRealGap, ::testing::Values(5u, 20u),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return "gap" + std::to_string(i.param);
                         });

// A real frame registered onto itself: the identity by features; by ICP within a fraction of a
// millimetre, because ICP subsamples the source (5000 points) and the target (40000)
// independently, so most source points meet a neighbour of themselves, not themselves
// (measured at 3bc25b2: 0.10 mm and 0.002° for icp, 0.12 mm and 0.006° for features+icp; 0.02 mm
// and 0.001° for features).
TEST(RegistrationReal, SevenScenesIdenticalViewsGiveTheIdentity) {
  WSM_REQUIRE_DATA(folder, "sevenscenes_redkitchen");
  const auto dataset = io::open_dataset(folder);
  const test::FrameView& v = seven_scenes_frame(*dataset, 0);
  for (Method m : {Method::features, Method::features_icp, Method::icp}) {
    SCOPED_TRACE(to_string(m));
    RegisterParams p;
    p.method = m;
    const RegistrationResult r = register_views(v.prepared.view(), v.prepared.view(), p);
    EXPECT_EQ(r.status, core::StatusCode::ok);
    const double t_tol = m == Method::features ? 1e-4 : 1e-3,
                 r_tol = m == Method::features ? 1e-4 : 0.1 * kDeg;
    EXPECT_LT(r.T_target_source.translation().norm(), t_tol);
    EXPECT_LT(core::rotation_error_rad(r.T_target_source, core::Pose::Identity()), r_tol);
  }
}

// Point-to-plane ICP on the bunny's bun000 (target) and bun045 (34°, 5 cm apart by bun.conf;
// 94 % overlap), 1 cm correspondences, 50 iterations. Measured (eval_registration at 3bc25b2):
// from the identity 0.1 mm and 0.07° (16 iterations); from the ground truth perturbed by 5° and
// 5 mm about four axes 0.07 mm and 0.07° each (0.2-0.24 mm before the mean-distance rejection).
// Tolerances: 2 mm and 0.5°.
TEST(RegistrationReal, BunnyPointToPlaneIcpAlignsBun045OntoBun000) {
  WSM_REQUIRE_DATA(folder, "stanford_bunny/data");
  const auto conf = test::read_bunny_conf(folder / "bun.conf");
  const core::Cloud target = io::read_ply_cloud(folder / "bun000.ply");
  const core::Cloud source = io::read_ply_cloud(folder / "bun045.ply");
  const core::Pose truth = test::relative_pose(conf.at("bun000.ply"), conf.at("bun045.ply"));
  ASSERT_GT(core::rotation_error_rad(truth, core::Pose::Identity()),
            30 * kDeg);  // the conjugated quaternion
  RegisterParams p;
  p.method = Method::icp;
  p.icp.method = IcpMethod::point_to_plane;
  p.icp.max_correspondence_m = 0.01;
  p.icp.max_iterations = 50;
  const RegistrationView tv{.cloud = &target}, sv{.cloud = &source};
  const std::vector<core::Pose> starts = {core::Pose::Identity(),
                                          test::perturbation({1, 0, 0}, 5, {0, 1, 0}, 5) * truth,
                                          test::perturbation({0, 1, 0}, 5, {0, 0, 1}, 5) * truth,
                                          test::perturbation({0, 0, 1}, 5, {1, 0, 0}, 5) * truth,
                                          test::perturbation({1, 1, 1}, 5, {1, -1, 1}, 5) * truth};
  for (std::size_t k = 0; k < starts.size(); ++k) {
    SCOPED_TRACE(k == 0 ? "from the identity"
                        : "from the perturbed ground truth " + std::to_string(k));
    const RegistrationResult r = register_views(tv, sv, p, starts[k]);
    EXPECT_EQ(r.status, core::StatusCode::ok);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(core::translation_error_m(r.T_target_source, truth), 0.002);
    EXPECT_LT(core::rotation_error_rad(r.T_target_source, truth), 0.5 * kDeg);
    EXPECT_GT(r.inliers, 3000u);
  }
}

// ---- bad inputs (synthetic, no data needed) ---------------------------------------------------

TEST(RegistrationBadInputs, StatusAsDocumented) {
  for (const test::BadInputCase& c : test::bad_input_cases()) {
    SCOPED_TRACE(c.name + " / " + std::string(to_string(c.method)));
    RegisterParams p;
    p.method = c.method;
    RegistrationResult r;
    ASSERT_NO_THROW(r = register_views(c.target->view(), c.source->view(), p));
    EXPECT_EQ(r.status, c.expected) << "got " << core::to_string(r.status);
    EXPECT_TRUE(core::is_rigid(r.T_target_source, 1e-6));
    if (c.expect_identity) {
      EXPECT_LT(r.T_target_source.translation().norm(), 1e-4);
      EXPECT_LT(core::rotation_error_rad(r.T_target_source, core::Pose::Identity()), 1e-4);
    }
    if (c.expected != core::StatusCode::ok) {
      // Nothing found and no guess: the result stays at the identity.
      EXPECT_LT(r.T_target_source.translation().norm(), 1e-9);
    }
  }
}

TEST(RegistrationBadInputs, NoOverlapWithAGuessKeepsTheGuess) {
  const test::SyntheticView a = test::synthetic_view(Eigen::Vector3f::Zero(), 1);
  const test::SyntheticView b = test::synthetic_view(Eigen::Vector3f(1.0f, 0, 0), 2);
  core::Pose guess = core::Pose::Identity();
  guess.translation() = Eigen::Vector3d(0.1, 0, 0);
  RegisterParams p;
  p.method = Method::features;
  const RegistrationResult r = register_views(a.view(), b.view(), p, guess);
  EXPECT_EQ(r.status, core::StatusCode::not_found);
  EXPECT_LT(core::translation_error_m(r.T_target_source, guess), 1e-12);
}

TEST(RegistrationBadInputs, AMissingInputThrows) {
  const test::SyntheticView v = test::synthetic_view(Eigen::Vector3f::Zero(), 1);
  RegisterParams p;
  p.method = Method::features;
  EXPECT_THROW_WITH((void)register_views(v.view(), RegistrationView{.cloud = &v.cloud}, p),
                    std::invalid_argument, "keypoints");
  for (Method m : {Method::icp, Method::features_icp}) {
    p.method = m;
    EXPECT_THROW_WITH(
        (void)register_views(v.view(), RegistrationView{.keypoints = &v.keypoints}, p),
        std::invalid_argument, "points");
  }
}

}  // namespace
}  // namespace wsm::registration
