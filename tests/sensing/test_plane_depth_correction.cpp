// SPDX-License-Identifier: BSD-3-Clause
// Online plane-based depth correction (seed 002 §V-A) against truth: analytic planes with a
// known depth bias, the simulator's table scene (its floor, wall and table planes known) with a
// bias added to exact and time-of-flight depth, degenerate scenes and bad inputs.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "support/test_support.h"
#include "wsm/sensing/plane_depth_correction.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::sensing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

core::PinholeCamera vga() { return {525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0}; }

// The bias of the issue: dz = 0.01 + 0.008·x̂ − 0.005·ŷ + 0.02·z (x̂, ŷ the normalized pixel
// coordinates of DepthCorrectionModel, z the depth without the bias).
double bias(const core::PinholeCamera& cam, int u, int v, double z) {
  const double x = 2.0 * u / (cam.width - 1) - 1, y = 2.0 * v / (cam.height - 1) - 1;
  return 0.01 + 0.008 * x - 0.005 * y + 0.02 * z;
}

core::ImageF32 biased(const core::ImageF32& depth, const core::PinholeCamera& cam) {
  core::ImageF32 out = depth;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      if (std::isfinite(z)) out.at(u, v) = static_cast<float>(z + bias(cam, u, v, z));
    }
  }
  return out;
}

// A world plane in the coordinates of a camera at T_world_camera: n_c = Rᵀ n_w,
// d_c = d_w + n_w · t.
core::Plane in_camera(const core::Plane& world, const core::Pose& T_world_camera) {
  core::Plane p;
  p.normal = T_world_camera.linear().transpose() * world.normal;
  p.offset = world.offset + world.normal.dot(T_world_camera.translation());
  return p;
}

// Exact depth of the planes (nearest intersection in front of the camera) for every pixel.
core::ImageF32 render_planes(const core::PinholeCamera& cam,
                             const std::vector<core::Plane>& planes) {
  core::ImageF32 depth(cam.width, cam.height, 1, kNaN);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& p : planes) {
        const double z = -p.offset / p.normal.dot(ray);
        if (z > 0 && z < best) best = z;
      }
      if (std::isfinite(best) && best < 10) depth.at(u, v) = static_cast<float>(best);
    }
  }
  return depth;
}

// Mean |a − b| over the pixels where both are finite.
double mean_abs_difference(const core::ImageF32& a, const core::ImageF32& b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    if (!std::isfinite(a.data[i]) || !std::isfinite(b.data[i])) continue;
    sum += std::abs(double(a.data[i]) - b.data[i]);
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

bool has_note(const DepthCorrectionFit& fit, const std::string& text) {
  return std::any_of(fit.notes.begin(), fit.notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

// A floor 1.2 m below the camera, seen 35° down, and a wall 2.5 m ahead, turned 20° about the
// vertical: their depths span 1 ... 4 m over the image, so offset, tilt and scale separate.
std::vector<core::Plane> floor_and_wall() {
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(35 * std::numbers::pi / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const core::Plane floor = core::Plane::from_point_normal(tilt * Eigen::Vector3d(0, 1.2, 0),
                                                           tilt * Eigen::Vector3d(0, -1, 0));
  const Eigen::Vector3d wall_n =
      Eigen::AngleAxisd(20 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()) *
      Eigen::Vector3d(0, 0, -1);
  const core::Plane wall = core::Plane::from_point_normal({0, 0, 2.5}, wall_n);
  return {floor, wall};
}

TEST(PlaneDepthCorrection, RecoversAKnownBiasOnAnalyticPlanes) {
  // Exact depth of two planes with the bias added: the model holds the bias exactly
  // (degree 1 and the scale), so the fit recovers its coefficients to float precision and the
  // correction removes it.
  const core::PinholeCamera cam = vga();
  const std::vector<core::Plane> planes = floor_and_wall();
  const core::ImageF32 truth = render_planes(cam, planes);
  const std::vector<PlaneDepthFrame> frames{{biased(truth, cam), planes}};
  const DepthCorrectionFit fit = fit_depth_correction(frames, cam);
  ASSERT_TRUE(fit.status.ok()) << fit.status.detail;
  EXPECT_TRUE(fit.scale_fitted);
  EXPECT_EQ(fit.degree, 1);
  ASSERT_EQ(fit.model.coefficients.size(), 3u);
  EXPECT_NEAR(fit.model.coefficients[0], 0.01, 1e-5);
  EXPECT_NEAR(fit.model.coefficients[1], 0.008, 1e-5);
  EXPECT_NEAR(fit.model.coefficients[2], -0.005, 1e-5);
  EXPECT_NEAR(fit.model.scale, 0.02, 1e-5);
  ASSERT_EQ(fit.planes.size(), 2u);
  EXPECT_GT(fit.planes[0].inliers, 50000u);
  EXPECT_GT(fit.planes[1].inliers, 50000u);
  EXPECT_GT(fit.rms_before_m, 0.02);
  EXPECT_LT(fit.rms_after_m, 1e-5);
  EXPECT_GT(fit.depth_spread_m, 0.1);
  // |dz| = 0.01 ± 0.013 + 0.02 z over z in 1 ... 4 m.
  EXPECT_GT(fit.median_abs_correction_m, 0.02);
  EXPECT_LT(fit.max_abs_correction_m, 0.11);

  const CorrectedDepth corrected = apply_depth_correction(frames[0].depth, fit.model);
  EXPECT_LT(mean_abs_difference(corrected.depth, truth), 1e-5);
  EXPECT_NEAR(corrected.median_abs_correction_m, fit.median_abs_correction_m, 1e-6);
}

TEST(PlaneDepthCorrection, DegreeTwoBowlIsRecovered) {
  // A bowl-shaped error (0.01·x̂² + 0.006·ŷ² − 0.004·x̂ŷ, the vignetting-like error of some ToF
  // cameras) needs degree 2: degree 1 leaves it, degree 2 fits it.
  const core::PinholeCamera cam = vga();
  const std::vector<core::Plane> planes = floor_and_wall();
  const core::ImageF32 truth = render_planes(cam, planes);
  core::ImageF32 measured = truth;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double x = 2.0 * u / (cam.width - 1) - 1, y = 2.0 * v / (cam.height - 1) - 1;
      if (std::isfinite(measured.at(u, v)))
        measured.at(u, v) += static_cast<float>(0.01 * x * x + 0.006 * y * y - 0.004 * x * y);
    }
  }
  const std::vector<PlaneDepthFrame> frames{{measured, planes}};
  const DepthCorrectionFit d1 = fit_depth_correction(frames, cam, {.degree = 1});
  const DepthCorrectionFit d2 = fit_depth_correction(frames, cam, {.degree = 2});
  ASSERT_TRUE(d2.status.ok()) << d2.status.detail;
  ASSERT_EQ(d2.model.coefficients.size(), 6u);
  EXPECT_NEAR(d2.model.coefficients[3], 0.01, 1e-5);
  EXPECT_NEAR(d2.model.coefficients[4], -0.004, 1e-5);
  EXPECT_NEAR(d2.model.coefficients[5], 0.006, 1e-5);
  EXPECT_NEAR(d2.model.scale, 0, 1e-5);
  const double before = mean_abs_difference(measured, truth);
  const double after1 =
      mean_abs_difference(apply_depth_correction(measured, d1.model).depth, truth);
  const double after2 =
      mean_abs_difference(apply_depth_correction(measured, d2.model).depth, truth);
  EXPECT_GT(after1, 0.1 * before);
  EXPECT_LT(after2, 1e-5);
}

TEST(PlaneDepthCorrection, OnePlaneAtOneDepthDropsTheScale) {
  // A fronto-parallel wall at 1.5 m: every pixel sees the same depth, so a scale error s·z and
  // an offset are the same thing there. The fit says so and drops s; the offset then holds
  // a + s·1.5 m and the wall's depth is corrected exactly.
  const core::PinholeCamera cam = vga();
  const std::vector<core::Plane> wall{core::Plane::from_point_normal({0, 0, 1.5}, {0, 0, -1})};
  const core::ImageF32 truth = render_planes(cam, wall);
  const std::vector<PlaneDepthFrame> frames{{biased(truth, cam), wall}};
  const DepthCorrectionFit fit = fit_depth_correction(frames, cam);
  ASSERT_TRUE(fit.status.ok()) << fit.status.detail;
  EXPECT_FALSE(fit.scale_fitted);
  EXPECT_EQ(fit.model.scale, 0);
  EXPECT_TRUE(has_note(fit, "scale term dropped")) << ::testing::PrintToString(fit.notes);
  EXPECT_LT(fit.depth_spread_m, 1e-6);
  EXPECT_NEAR(fit.model.coefficients[0], 0.01 + 0.02 * 1.5, 1e-5);
  EXPECT_LT(mean_abs_difference(apply_depth_correction(frames[0].depth, fit.model).depth, truth),
            1e-5);
}

TEST(PlaneDepthCorrection, PixelsInANarrowStripDropTheDegree) {
  // Only a 3-pixel column of the wall has depth: x̂ barely varies (RMS 0.003 < 0.02), so its
  // terms cannot be fixed; the fit falls back to degree 0 and says so.
  const core::PinholeCamera cam = vga();
  const std::vector<core::Plane> wall{core::Plane::from_point_normal({0, 0, 1.5}, {0, 0, -1})};
  core::ImageF32 depth = biased(render_planes(cam, wall), cam);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      if (u < 300 || u > 302) depth.at(u, v) = kNaN;
    }
  }
  const std::vector<PlaneDepthFrame> frames{{depth, wall}};
  const DepthCorrectionFit fit = fit_depth_correction(frames, cam);
  ASSERT_TRUE(fit.status.ok()) << fit.status.detail;
  EXPECT_EQ(fit.degree, 0);
  EXPECT_EQ(fit.model.coefficients.size(), 1u);
  EXPECT_TRUE(has_note(fit, "degree 1 dropped")) << ::testing::PrintToString(fit.notes);
  EXPECT_TRUE(has_note(fit, "scale term dropped"));
}

TEST(PlaneDepthCorrection, NoPlanePixelsIsReportedNotFitted) {
  const core::PinholeCamera cam = vga();
  const core::ImageF32 depth(640, 480, 1, 2.0f);
  // A plane behind the camera, a plane through the camera centre (every ray lies in it or meets
  // it at z = 0), and a plane 1 m away from the measured 2 m (outside the band): no pixels.
  const std::vector<core::Plane> planes{core::Plane::from_point_normal({0, 0, -1}, {0, 0, 1}),
                                        core::Plane::from_point_normal({0, 0, 0}, {1, 0, 0}),
                                        core::Plane::from_point_normal({0, 0, 1}, {0, 0, -1})};
  const std::vector<PlaneDepthFrame> frames{{depth, planes}};
  const DepthCorrectionFit fit = fit_depth_correction(frames, cam);
  EXPECT_EQ(fit.status.code, core::StatusCode::too_few_points);
  EXPECT_EQ(fit.candidates, 0u);
  ASSERT_EQ(fit.planes.size(), 3u);
  for (const auto& p : fit.planes) EXPECT_EQ(p.candidates, 0u);
  EXPECT_TRUE(has_note(fit, "frame 0 plane 1: no pixels"));
  // The identity model: applying it changes nothing.
  EXPECT_EQ(fit.model.coefficients, std::vector<double>{0.0});
  const CorrectedDepth same = apply_depth_correction(depth, fit.model);
  EXPECT_EQ(same.depth.data, depth.data);
  EXPECT_EQ(same.max_abs_correction_m, 0);
  // No depth at all, and frames without planes: too few points as well.
  const std::vector<PlaneDepthFrame> empty{{core::ImageF32(640, 480, 1, kNaN), planes},
                                           {depth, {}}};
  EXPECT_EQ(fit_depth_correction(empty, cam).status.code, core::StatusCode::too_few_points);
}

TEST(PlaneDepthCorrection, PlanesThatDoNotMatchTheDepthAreReported) {
  // The floor-and-wall scene given a plane it does not hold (fronto-parallel at 2 m): the
  // pixels whose depth happens to lie within its band (where the floor and the wall cross 2 m)
  // scatter over the whole band instead of fitting it within noise. The fit says so rather
  // than return a correction of centimetres.
  const core::PinholeCamera cam = vga();
  const core::ImageF32 depth = render_planes(cam, floor_and_wall());
  const std::vector<core::Plane> wrong{core::Plane::from_point_normal({0, 0, 2}, {0, 0, -1})};
  const DepthCorrectionFit fit =
      fit_depth_correction(std::vector<PlaneDepthFrame>{{depth, wrong}}, cam);
  EXPECT_GT(fit.candidates, 1000u);
  EXPECT_EQ(fit.status.code, core::StatusCode::not_found) << fit.status.detail;
  EXPECT_NE(fit.status.detail.find("do not match the depth"), std::string::npos);
  EXPECT_EQ(fit.model.coefficients, std::vector<double>{0.0});
  EXPECT_EQ(fit.model.scale, 0);
}

TEST(PlaneDepthCorrection, GrazingRaysAreNotUsed) {
  // A plane parallel to the optical axis (x = 0.4 m) is met by the rays of the right image
  // half at incidences from 90° down to 58° at the border (x̂ = 0.61): those beyond 80°
  // (max_incidence_rad) are left out, so fewer pixels are candidates than the plane covers.
  const core::PinholeCamera cam = vga();
  const std::vector<core::Plane> side{core::Plane::from_point_normal({0.4, 0, 0}, {-1, 0, 0})};
  const core::ImageF32 truth = render_planes(cam, side);
  std::size_t covered = 0, within = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      if (!std::isfinite(truth.at(u, v))) continue;
      ++covered;
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      within += std::abs(ray.normalized().x()) >= std::cos(80 * std::numbers::pi / 180) ? 1 : 0;
    }
  }
  const DepthCorrectionFit fit =
      fit_depth_correction(std::vector<PlaneDepthFrame>{{truth, side}}, cam);
  EXPECT_GT(covered, within);
  EXPECT_EQ(fit.candidates, within);
}

TEST(PlaneDepthCorrection, BadInputsThrowNamingTheProblem) {
  const core::PinholeCamera cam = vga();
  const core::ImageF32 depth(640, 480, 1, 2.0f);
  const core::Plane wall = core::Plane::from_point_normal({0, 0, 2}, {0, 0, -1});
  auto one = [&](core::ImageF32 d, std::vector<core::Plane> planes) {
    return std::vector<PlaneDepthFrame>{{std::move(d), std::move(planes)}};
  };
  EXPECT_THROW_WITH(fit_depth_correction({}, cam), std::invalid_argument, "no frames");
  EXPECT_THROW_WITH(fit_depth_correction(one(core::ImageF32(320, 240, 1, 2.0f), {wall}), cam),
                    std::invalid_argument, "depth is 320x240 but the camera is 640x480");
  EXPECT_THROW_WITH(fit_depth_correction(one(core::ImageF32(640, 480, 2, 2.0f), {wall}), cam),
                    std::invalid_argument, "2 channels");
  core::Plane nan_plane = wall;
  nan_plane.normal.x() = std::nan("");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall, nan_plane}), cam), std::invalid_argument,
                    "frames[0].planes[1]");
  core::Plane long_normal = wall;
  long_normal.normal *= 2;
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {long_normal}), cam), std::invalid_argument,
                    "unit normal");
  core::Plane inf_offset = wall;
  inf_offset.offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {inf_offset}), cam), std::invalid_argument,
                    "d=inf");
  core::PinholeCamera bad_cam = cam;
  bad_cam.width = 0;
  EXPECT_THROW(fit_depth_correction(one(depth, {wall}), bad_cam), std::invalid_argument);
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.degree = 3}),
                    std::invalid_argument, "degree=3");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.select_tolerance_m = 0}),
                    std::invalid_argument, "select_tolerance_m=0");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.select_tolerance_per_m = -1}),
                    std::invalid_argument, "select_tolerance_per_m=-1");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.max_incidence_rad = 2}),
                    std::invalid_argument, "max_incidence_rad=2");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.min_depth_spread_m = 0}),
                    std::invalid_argument, "min_depth_spread_m=0");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.inlier_sigmas = -3}),
                    std::invalid_argument, "inlier_sigmas=-3");
  EXPECT_THROW_WITH(fit_depth_correction(one(depth, {wall}), cam, {.max_iterations = 0}),
                    std::invalid_argument, "max_iterations=0");

  DepthCorrectionModel model{640, 480, 1, {0.01, 0, 0}, 0.0};
  EXPECT_NO_THROW(apply_depth_correction(depth, model));
  EXPECT_THROW_WITH(apply_depth_correction(core::ImageF32(320, 240, 1, 2.0f), model),
                    std::invalid_argument, "depth is 320x240 but the model is 640x480");
  EXPECT_THROW_WITH(apply_depth_correction(core::ImageF32(640, 480, 3, 2.0f), model),
                    std::invalid_argument, "3 channels");
  EXPECT_THROW_WITH(apply_depth_correction(depth, {640, 480, 1, {0.01}, 0.0}),
                    std::invalid_argument, "has 1 coefficients");
  EXPECT_THROW_WITH(
      apply_depth_correction(depth, {640, 480, 3, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 0.0}),
      std::invalid_argument, "degree must be 0, 1 or 2");
  EXPECT_THROW_WITH(apply_depth_correction(depth, {640, 480, 0, {0.0}, -1.0}),
                    std::invalid_argument, "1 + s > 0");
  EXPECT_THROW_WITH(apply_depth_correction(depth, {640, 480, 0, {std::nan("")}, 0.0}),
                    std::invalid_argument, "not finite");
  EXPECT_THROW_WITH(apply_depth_correction(depth, {0, 0, 0, {0.0}, 0.0}), std::invalid_argument,
                    "fit it first");
}

TEST(PlaneDepthCorrection, MissingAndNonPositiveDepthsStayMissing) {
  core::ImageF32 depth(4, 3, 1, 1.0f);
  depth.at(0, 0) = kNaN;
  depth.at(1, 0) = -std::numeric_limits<float>::infinity();
  depth.at(2, 0) = 0.0f;
  depth.at(3, 0) = 0.005f;  // the offset below takes it to -5 mm: not a depth
  const DepthCorrectionModel model{4, 3, 0, {0.01}, 0.0};
  const CorrectedDepth out = apply_depth_correction(depth, model);
  for (int u = 0; u < 4; ++u) EXPECT_TRUE(std::isnan(out.depth.at(u, 0))) << u;
  EXPECT_FLOAT_EQ(out.depth.at(0, 1), 0.99f);
  EXPECT_NEAR(out.median_abs_correction_m, 0.01, 1e-6);
}

// ---- the simulator's table scene: known floor, wall and table planes -------------------------

struct SimViews {
  sim::Scene scene;
  std::vector<sim::SensorFrame> frames;
};

SimViews sim_views() {
  SimViews s;
  s.scene = sim::generate_scene({});  // the default cluttered table: 3 known + 3 clutter objects
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s.scene);
  sim::SensorParams exact;
  exact.kind = sim::SensorKind::tof;
  exact.noise = false;
  s.frames = sim::target_views(sr, s.scene, 3, exact, 0.75, 1);
  return s;
}

std::vector<core::Plane> known_planes(const sim::Scene& scene, const sim::SensorFrame& frame) {
  return {in_camera(scene.table_plane, frame.T_world_camera),
          in_camera(scene.wall_plane, frame.T_world_camera),
          in_camera(scene.floor_plane, frame.T_world_camera)};
}

TEST(PlaneDepthCorrectionSim, BiasFittedOnOneViewIsRemovedFromAnother) {
  // Issue 12's acceptance: the bias (offset 1 cm, tilt 8 mm / -5 mm over the image,
  // scale 2 %) added to exact rendered depth; the correction fitted on view 0 with the scene's
  // known planes (table, wall, floor; objects stand on the table and are not planes) and
  // applied to view 1 (another azimuth) reduces the mean |depth - true depth| over all its
  // valid pixels, objects included, by >= 80 %.
  const SimViews s = sim_views();
  const core::PinholeCamera& cam = s.frames[0].camera;
  const std::vector<PlaneDepthFrame> fit_frames{
      {biased(s.frames[0].true_depth, cam), known_planes(s.scene, s.frames[0])}};
  const DepthCorrectionFit fit = fit_depth_correction(fit_frames, cam);
  ASSERT_TRUE(fit.status.ok()) << fit.status.detail;
  EXPECT_TRUE(fit.scale_fitted);
  std::printf(
      "[ figures  ] sim exact: model c = [%.5f %.5f %.5f] s = %.5f, %zu inliers of %zu candidates "
      "(table %zu, wall %zu, floor %zu); rms %.2f -> %.3f mm; |dz| median %.1f max %.1f mm; %d "
      "iterations\n",
      fit.model.coefficients[0], fit.model.coefficients[1], fit.model.coefficients[2],
      fit.model.scale, fit.inliers, fit.candidates, fit.planes[0].inliers, fit.planes[1].inliers,
      fit.planes[2].inliers, 1e3 * fit.rms_before_m, 1e3 * fit.rms_after_m,
      1e3 * fit.median_abs_correction_m, 1e3 * fit.max_abs_correction_m, fit.iterations);
  EXPECT_GT(fit.planes[0].inliers, 10000u);  // the table fills most of the view
  EXPECT_NEAR(fit.model.coefficients[0], 0.01, 5e-4);
  EXPECT_NEAR(fit.model.coefficients[1], 0.008, 5e-4);
  EXPECT_NEAR(fit.model.coefficients[2], -0.005, 5e-4);
  EXPECT_NEAR(fit.model.scale, 0.02, 5e-4);

  const core::ImageF32& truth = s.frames[1].true_depth;
  const core::ImageF32 measured = biased(truth, cam);
  const CorrectedDepth corrected = apply_depth_correction(measured, fit.model);
  const double before = mean_abs_difference(measured, truth);
  const double after = mean_abs_difference(corrected.depth, truth);
  std::printf(
      "[ figures  ] sim exact, view 1: mean |depth - truth| %.2f -> %.4f mm (%.2f %% removed)\n",
      1e3 * before, 1e3 * after, 100 * (1 - after / before));
  EXPECT_GT(before, 0.02);
  EXPECT_LE(after, 0.2 * before);
}

TEST(PlaneDepthCorrectionSim, BiasOnTimeOfFlightDepthIsRemovedToo) {
  // The same with the simulator's time-of-flight noise (σ 5.5 mm at 0.75 m and flying pixels
  // at the edges, which the robust fit must ignore) under the bias. The noise stays (a
  // correction of the bias cannot remove it), so the bias left is measured against the noisy
  // depth without bias: mean |corrected − noisy| over all valid pixels of view 1, >= 80 % below
  // mean |biased − noisy|.
  const SimViews s = sim_views();
  const core::PinholeCamera& cam = s.frames[0].camera;
  sim::Random rng(21);
  const core::ImageF32 noisy0 = sim::apply_tof_noise(s.frames[0].true_depth, sim::TofNoise{}, rng);
  const core::ImageF32 noisy1 = sim::apply_tof_noise(s.frames[1].true_depth, sim::TofNoise{}, rng);
  const std::vector<PlaneDepthFrame> fit_frames{
      {biased(noisy0, cam), known_planes(s.scene, s.frames[0])}};
  const DepthCorrectionFit fit = fit_depth_correction(fit_frames, cam);
  ASSERT_TRUE(fit.status.ok()) << fit.status.detail;
  std::printf(
      "[ figures  ] sim tof: model c = [%.5f %.5f %.5f] s = %.5f, %zu inliers of %zu candidates; "
      "rms %.2f -> %.2f mm\n",
      fit.model.coefficients[0], fit.model.coefficients[1], fit.model.coefficients[2],
      fit.model.scale, fit.inliers, fit.candidates, 1e3 * fit.rms_before_m, 1e3 * fit.rms_after_m);
  // The plane residual falls to the noise (σ 5.5 ... 8 mm over the planes' depths).
  EXPECT_LT(fit.rms_after_m, 0.01);
  EXPECT_LT(fit.rms_after_m, 0.4 * fit.rms_before_m);

  const core::ImageF32 measured = biased(noisy1, cam);
  const CorrectedDepth corrected = apply_depth_correction(measured, fit.model);
  const double before = mean_abs_difference(measured, noisy1);
  const double after = mean_abs_difference(corrected.depth, noisy1);
  std::printf(
      "[ figures  ] sim tof, view 1: bias left %.2f -> %.3f mm (%.2f %% removed); mean |depth - "
      "truth| "
      "%.2f -> %.2f mm\n",
      1e3 * before, 1e3 * after, 100 * (1 - after / before),
      1e3 * mean_abs_difference(measured, s.frames[1].true_depth),
      1e3 * mean_abs_difference(corrected.depth, s.frames[1].true_depth));
  EXPECT_LE(after, 0.2 * before);
}

TEST(PlaneDepthCorrectionSim, SeveralFramesFitTogether) {
  // Two views fitted together (each with its planes in its own camera frame) give the model
  // of either alone, and more pixels.
  const SimViews s = sim_views();
  const core::PinholeCamera& cam = s.frames[0].camera;
  const std::vector<PlaneDepthFrame> frames{
      {biased(s.frames[0].true_depth, cam), known_planes(s.scene, s.frames[0])},
      {biased(s.frames[2].true_depth, cam), known_planes(s.scene, s.frames[2])}};
  const DepthCorrectionFit both = fit_depth_correction(frames, cam);
  const DepthCorrectionFit first = fit_depth_correction(std::span(frames).first(1), cam);
  ASSERT_TRUE(both.status.ok());
  ASSERT_EQ(both.planes.size(), 6u);
  EXPECT_EQ(both.planes[3].frame, 1u);
  EXPECT_GT(both.inliers, first.inliers);
  EXPECT_NEAR(both.model.scale, 0.02, 5e-4);
  EXPECT_NEAR(both.model.coefficients[0], 0.01, 5e-4);
}

}  // namespace
}  // namespace wsm::sensing
