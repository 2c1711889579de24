// SPDX-License-Identifier: BSD-3-Clause
// Flying-pixel detection and edge-preserving smoothing (seed 002 §IV-B) against truth: analytic
// step edges with a ramp of mixed pixels and slanted planes, the simulator's time-of-flight
// views with the flying pixels it made (sim::apply_tof_noise_with_flying), and real Kinect
// frames (only sane properties: no truth there).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/pcd.h"
#include "wsm/sensing/depth_filter.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::sensing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

double ratio(std::size_t part, std::size_t whole) {
  return static_cast<double>(part) / static_cast<double>(whole);
}

core::PinholeCamera camera(int w, int h, double f = 525) {
  return {f, f, (w - 1) / 2.0, (h - 1) / 2.0, w, h, 0.1, 10.0};
}

DepthClass class_at(const DepthFilterResult& r, int u, int v) {
  return static_cast<DepthClass>(r.classes.at(u, v));
}

bool is_flying(const DepthFilterResult& r, std::size_t i) {
  const auto c = static_cast<DepthClass>(r.classes.data[i]);
  return c == DepthClass::flying_removed || c == DepthClass::pseudo;
}

// A vertical step edge: columns u < 30 at `near` metres, u > 31 at `far`, and columns 30 and 31
// mixed at the given depths (a time-of-flight edge whose two straddling columns report
// depths between the surfaces), optionally with Gaussian noise of the filter's model.
core::ImageF32 step_with_ramp(float near, float far, float mixed30, float mixed31, double noise,
                              std::uint64_t seed) {
  core::ImageF32 d(64, 48, 1);
  sim::Random rng(seed);
  const DepthNoiseModel model = DepthNoiseModel::time_of_flight();
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) {
      const float z = u < 30 ? near : u == 30 ? mixed30 : u == 31 ? mixed31 : far;
      d.at(u, v) = static_cast<float>(z + noise * rng.normal(0, model.sigma_at(z)));
    }
  }
  return d;
}

TEST(DepthFilter, StepEdgeRampOfMixedPixelsIsFoundExactly) {
  // Noise-free: a step 1.0 m -> 1.5 m with the two columns at the edge mixed (1.2 m, 1.35 m).
  // Column 30 differs from both its neighbours by more than the jump threshold at 1 m
  // (3 · √2 · 6 mm + 1.9 mm · tan 75° = 32 mm), so it lies between two surfaces (rule b); so does
  // column 31. Nothing else: the pure surfaces two columns away have only mixed pixels across.
  const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.2f, 1.35f, 0, 1);
  const DepthFilterResult r = filter_depth(d, camera(64, 48));
  EXPECT_EQ(r.input_valid, 64u * 48u);
  EXPECT_EQ(r.flying, 2u * 48u);
  EXPECT_EQ(r.pseudo, 0u);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const bool ramp = u == 30 || u == 31;
      ASSERT_EQ(class_at(r, u, v) == DepthClass::flying_removed, ramp) << u << "," << v;
      if (ramp) {
        EXPECT_TRUE(std::isnan(r.depth.at(u, v)));
      } else {
        // Smoothing of an exact constant surface changes nothing, and never mixes across the
        // edge: each side keeps its depth.
        EXPECT_FLOAT_EQ(r.depth.at(u, v), u < 30 ? 1.0f : 1.5f) << u << "," << v;
      }
    }
  }
}

TEST(DepthFilter, StepEdgeMixedPixelNearOneSurfaceIsFoundByTheEdgeBand) {
  // Column 30 mixed at 1.005 m (within noise of the near surface), column 31 at 1.3 m: column
  // 31 lies between the surfaces (rule b); column 30 touches it and the far surface (column 32)
  // is two pixels away across a jump, so its footprint reaches across the edge too (rule c).
  // Column 32 is in the same position seen from the other side (column 30 looks like the near
  // surface two pixels away): the data cannot tell whether 30 or 32 is the second straddling
  // pixel, so both go; nothing else does.
  const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.005f, 1.3f, 0, 1);
  const DepthFilterResult r = filter_depth(d, camera(64, 48));
  EXPECT_EQ(r.flying, 3u * 48u);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      ASSERT_EQ(is_flying(r, static_cast<std::size_t>(v) * 64 + u), u >= 30 && u <= 32)
          << u << "," << v;
    }
  }
}

TEST(DepthFilter, CleanStepEdgeKeepsEveryPixelAndIsNotSmoothedAcross) {
  // A jump with no mixed pixel (a sensor that resolves it): no pixel lies between surfaces and
  // none is mostly surrounded by jumps (5 of 8 neighbours on its side), so nothing is removed;
  // the smoothing takes no neighbour across the jump, so both sides stay exact.
  const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.0f, 1.5f, 0, 1);
  const DepthFilterResult r = filter_depth(d, camera(64, 48));
  EXPECT_EQ(r.flying, 0u);
  EXPECT_EQ(r.changed, 0u);
  for (std::size_t i = 0; i < d.data.size(); ++i) ASSERT_EQ(r.depth.data[i], d.data[i]);
}

TEST(DepthFilter, NoisyStepEdgeRampIsFoundAndTheSurfacesKept) {
  // The same edge with time-of-flight noise (σ = 6 mm at 1 m, 7 mm at 1.5 m), several seeds:
  // every ramp pixel found, at most 1 % of the others lost, and smoothing brings the surfaces
  // closer to their true depth.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.2f, 1.35f, 1.0, seed);
    const DepthFilterResult r = filter_depth(d, camera(64, 48));
    std::size_t ramp_found = 0, lost = 0;
    double err_before = 0, err_after = 0;
    std::size_t kept = 0;
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 64; ++u) {
        const bool flying = is_flying(r, static_cast<std::size_t>(v) * 64 + u);
        if (u == 30 || u == 31) {
          ramp_found += flying ? 1 : 0;
          continue;
        }
        if (flying) {
          ++lost;
          continue;
        }
        const double truth = u < 30 ? 1.0 : 1.5;
        err_before += std::abs(d.at(u, v) - truth);
        err_after += std::abs(r.depth.at(u, v) - truth);
        ++kept;
      }
    }
    EXPECT_EQ(ramp_found, 2u * 48u) << "seed " << seed;
    EXPECT_LE(ratio(lost, 62u * 48u), 0.01) << "seed " << seed;
    EXPECT_LT(err_after, 0.7 * err_before) << "seed " << seed;
  }
}

TEST(DepthFilter, PseudoMeasurementsSnapToTheNearerSurface) {
  // Seed 002 §IV-B: jump edges hold pseudo measurements; with FlyingPixelAction::pseudo they
  // are marked and take the depth of the neighbouring surface nearer to their value: 1.2 m
  // (0.2 from the near surface, 0.3 from the far one) -> 1.0 m, 1.35 m -> 1.5 m.
  const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.2f, 1.35f, 0, 1);
  const DepthFilterResult r =
      filter_depth(d, camera(64, 48), {.flying = FlyingPixelAction::pseudo});
  EXPECT_EQ(r.flying, 2u * 48u);
  EXPECT_EQ(r.pseudo, 2u * 48u);
  for (int v = 0; v < 48; ++v) {
    ASSERT_EQ(class_at(r, 30, v), DepthClass::pseudo);
    ASSERT_EQ(class_at(r, 31, v), DepthClass::pseudo);
    EXPECT_FLOAT_EQ(r.depth.at(30, v), 1.0f);
    EXPECT_FLOAT_EQ(r.depth.at(31, v), 1.5f);
  }
  EXPECT_EQ(r.changed, 2u * 48u);
}

// A plane through (0, 0, z0) in the camera frame, its normal turned by `incidence_rad` from the
// optical axis about the camera's y axis (x tilt), then by `roll_rad` about the optical axis,
// seen by `cam`: the exact depth of every pixel's ray (NaN beyond the plane's horizon or 10 m),
// and the angle at which each ray meets the plane (its local incidence, larger than
// incidence_rad on the receding side).
struct SlantedPlane {
  core::ImageF32 depth;
  std::vector<double> incidence_rad;
};

SlantedPlane slanted_plane(const core::PinholeCamera& cam, double z0, double incidence_rad,
                           double roll_rad) {
  const Eigen::Vector3d n = Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::Vector3d(std::sin(incidence_rad), 0, -std::cos(incidence_rad));
  const double d = -n.dot(Eigen::Vector3d(0, 0, z0));
  SlantedPlane out{core::ImageF32(cam.width, cam.height, 1),
                   std::vector<double>(cam.width * cam.height, 0)};
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      const double z = -d / n.dot(ray);
      out.depth.at(u, v) = z > 0 && z < 10 ? static_cast<float>(z) : kNaN;
      out.incidence_rad[static_cast<std::size_t>(v) * cam.width + u] =
          std::acos(std::abs(n.dot(ray.normalized())));
    }
  }
  return out;
}

TEST(DepthFilter, SlantedPlanesLoseNoPixels) {
  // The classic false positive of jump-edge filters: a plane seen obliquely has large depth
  // steps between neighbours. A plane met at incidence α steps by (z/f)·|n_x|/(|r| cos α) per
  // pixel (r the ray (x̂, ŷ, 1)), at most (z/f)·2.92 for α ≤ 70°, below the slope allowance
  // (z/f)·tan 75° = (z/f)·3.73 of the jump test (and √2 times both on diagonals). So
  // noise-free planes at 0°, 45°, 60° and 70° at the image centre (1 m), tilted in x, y and a
  // diagonal, lose no pixel where their rays meet them within 70°; beyond, towards their
  // horizon, they may.
  const core::PinholeCamera cam = camera(640, 480);
  const double limit = 70 * std::numbers::pi / 180;
  for (const double deg : {0.0, 45.0, 60.0, 70.0}) {
    for (const double roll_deg : {0.0, 90.0, 45.0}) {
      const SlantedPlane plane =
          slanted_plane(cam, 1.0, deg * std::numbers::pi / 180, roll_deg * std::numbers::pi / 180);
      const core::ImageF32& d = plane.depth;
      const DepthFilterResult r = filter_depth(d, cam);
      std::size_t lost = 0, valid = 0;
      double worst = 0;
      for (std::size_t i = 0; i < d.data.size(); ++i) {
        if (!std::isfinite(d.data[i]) || plane.incidence_rad[i] > limit) continue;
        ++valid;
        lost += is_flying(r, i) ? 1 : 0;
        worst = std::max(worst, std::abs(double(r.depth.data[i]) - d.data[i]) /
                                    DepthNoiseModel::time_of_flight().sigma_at(d.data[i]));
      }
      ASSERT_GT(valid, 50000u);
      EXPECT_EQ(lost, 0u) << deg << " deg, roll " << roll_deg;
      // The bilateral mean of a symmetric window on a plane is the plane up to the curvature of
      // depth along the pixels (z is 1 / an affine function of them): far below the noise.
      EXPECT_LT(worst, 0.1) << deg << " deg, roll " << roll_deg;
    }
  }
}

TEST(DepthFilter, NoisySlantedPlanesLoseAlmostNoPixels) {
  // With time-of-flight noise (the filter's model), planes at 0° and 60°: the jump threshold is
  // 3 σ of a difference, so a false jump between two neighbours has probability 0.27 %, and a
  // pixel is removed only when most of its neighbours, or both a nearer and a farther one, are
  // across one (or it touches such a pixel and has another across).
  const core::PinholeCamera cam = camera(640, 480);
  const DepthNoiseModel model = DepthNoiseModel::time_of_flight();
  const double limit = 70 * std::numbers::pi / 180;
  for (const double deg : {0.0, 60.0}) {
    SlantedPlane plane = slanted_plane(cam, 1.0, deg * std::numbers::pi / 180, 0);
    sim::Random rng(11);
    for (float& z : plane.depth.data) {
      if (std::isfinite(z)) z = static_cast<float>(z + rng.normal(0, model.sigma_at(z)));
    }
    const DepthFilterResult r = filter_depth(plane.depth, cam);
    std::size_t valid = 0, lost = 0;
    for (std::size_t i = 0; i < plane.depth.data.size(); ++i) {
      if (!std::isfinite(plane.depth.data[i]) || plane.incidence_rad[i] > limit) continue;
      ++valid;
      lost += is_flying(r, i) ? 1 : 0;
    }
    std::printf("[ figures  ] noisy plane at %.0f deg: %zu of %zu pixels lost\n", deg, lost, valid);
    EXPECT_LT(ratio(lost, valid), 5e-4) << deg << " deg";
  }
}

TEST(DepthFilter, SameResultAtAnyThreadCount) {
  const core::ImageF32 d = step_with_ramp(1.0f, 1.5f, 1.2f, 1.35f, 1.0, 5);
  const DepthFilterResult one = filter_depth(d, camera(64, 48), {.threads = 1});
  const DepthFilterResult two = filter_depth(d, camera(64, 48), {.threads = 2});
  const DepthFilterResult many = filter_depth(d, camera(64, 48), {.threads = 5});
  EXPECT_EQ(one.classes.data, two.classes.data);
  EXPECT_EQ(one.classes.data, many.classes.data);
  for (std::size_t i = 0; i < d.data.size(); ++i) {
    ASSERT_TRUE((std::isnan(one.depth.data[i]) && std::isnan(two.depth.data[i])) ||
                one.depth.data[i] == two.depth.data[i]);
    ASSERT_TRUE((std::isnan(one.depth.data[i]) && std::isnan(many.depth.data[i])) ||
                one.depth.data[i] == many.depth.data[i]);
  }
  EXPECT_EQ(one.mean_abs_smoothing_m, many.mean_abs_smoothing_m);
}

TEST(DepthFilter, MissingAndTinyInputs) {
  // All missing: nothing valid, nothing changed, no throw.
  const DepthFilterResult none = filter_depth(core::ImageF32(8, 6, 1, kNaN), camera(8, 6));
  EXPECT_EQ(none.input_valid, 0u);
  EXPECT_EQ(none.changed, 0u);
  EXPECT_TRUE(std::all_of(none.depth.data.begin(), none.depth.data.end(),
                          [](float z) { return std::isnan(z); }));
  EXPECT_TRUE(std::all_of(none.classes.data.begin(), none.classes.data.end(), [](std::uint8_t c) {
    return c == static_cast<std::uint8_t>(DepthClass::invalid);
  }));
  // ±Inf, zero and negative depths are missing too (output NaN, class invalid) and do not
  // disturb their neighbours: the constant surface around them is unchanged.
  core::ImageF32 holes(9, 9, 1, 0.8f);
  holes.at(4, 4) = kInf;
  holes.at(2, 2) = -kInf;
  holes.at(6, 6) = 0.0f;
  holes.at(6, 2) = -1.0f;
  const DepthFilterResult h = filter_depth(holes, camera(9, 9));
  EXPECT_EQ(h.input_valid, 77u);
  EXPECT_EQ(h.flying, 0u);
  EXPECT_EQ(class_at(h, 4, 4), DepthClass::invalid);
  EXPECT_TRUE(std::isnan(h.depth.at(4, 4)));
  EXPECT_TRUE(std::isnan(h.depth.at(6, 2)));
  EXPECT_FLOAT_EQ(h.depth.at(3, 4), 0.8f);
  // 1 × 1: no neighbour, kept as it is.
  const DepthFilterResult one = filter_depth(core::ImageF32(1, 1, 1, 1.25f), camera(1, 1));
  EXPECT_EQ(one.input_valid, 1u);
  EXPECT_EQ(class_at(one, 0, 0), DepthClass::kept);
  EXPECT_EQ(one.depth.at(0, 0), 1.25f);
  EXPECT_EQ(one.changed, 0u);
  // An isolated pixel among holes is kept: no neighbour across a jump.
  core::ImageF32 lone(5, 5, 1, kNaN);
  lone.at(2, 2) = 2.0f;
  EXPECT_EQ(class_at(filter_depth(lone, camera(5, 5)), 2, 2), DepthClass::kept);
}

TEST(DepthFilter, BadInputsThrowNamingTheProblem) {
  const core::ImageF32 d(8, 6, 1, 1.0f);
  const core::PinholeCamera cam = camera(8, 6);
  EXPECT_THROW_WITH(filter_depth(core::ImageF32(), cam), std::invalid_argument,
                    "depth is 0x0 but the camera is 8x6");
  EXPECT_THROW_WITH(filter_depth(core::ImageF32(8, 6, 3, 1.0f), cam), std::invalid_argument,
                    "3 channels, expected 1");
  EXPECT_THROW_WITH(filter_depth(core::ImageF32(9, 6, 1, 1.0f), cam), std::invalid_argument,
                    "depth is 9x6 but the camera is 8x6");
  core::ImageF32 short_data = d;
  short_data.data.pop_back();
  EXPECT_THROW_WITH(filter_depth(short_data, cam), std::invalid_argument, "holds 47 values");
  core::PinholeCamera bad_cam = cam;
  bad_cam.fx = 0;
  EXPECT_THROW(filter_depth(d, bad_cam), std::invalid_argument);

  EXPECT_THROW_WITH(filter_depth(d, cam, {.noise = {0, 0.002, 0}}), std::invalid_argument,
                    "noise.sigma_m=0");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.noise = {0.004, -1, 0}}), std::invalid_argument,
                    "noise.sigma_per_m=-1");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.noise = {0.004, 0, std::nan("")}}),
                    std::invalid_argument, "noise.sigma_per_m2");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.jump_sigmas = 0}), std::invalid_argument,
                    "jump_sigmas=0");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.jump_sigmas = kInf}), std::invalid_argument,
                    "jump_sigmas=inf");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.max_incidence_rad = 1.6}), std::invalid_argument,
                    "max_incidence_rad=1.6");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.max_incidence_rad = -0.1}), std::invalid_argument,
                    "max_incidence_rad=-0.1");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.flying = static_cast<FlyingPixelAction>(7)}),
                    std::invalid_argument, "not a FlyingPixelAction");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.smoothing_radius_px = 0}), std::invalid_argument,
                    "smoothing_radius_px=0");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.smoothing_radius_px = 8}), std::invalid_argument,
                    "smoothing_radius_px=8");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.smoothing_sigma_px = -1}), std::invalid_argument,
                    "smoothing_sigma_px=-1");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.range_sigmas = 0}), std::invalid_argument,
                    "range_sigmas=0");
  EXPECT_THROW_WITH(filter_depth(d, cam, {.threads = -1}), std::invalid_argument, "threads=-1");
}

// ---- the simulator's time-of-flight views: its flying pixels are the truth ---------------------

TEST(DepthFilterSim, TheSimulatorMarksExactlyItsFlyingPixels) {
  // The truth used below: sim::apply_tof_noise_with_flying draws the same depth as
  // apply_tof_noise for the same seed, and marks the pixels whose true 3 × 3 neighbourhood
  // spans more than edge_jump_m (5 cm): on a step 1 m | 2 m between columns 31 and 32, exactly
  // those two columns.
  core::ImageF32 step(64, 8, 1, 2.0f);
  for (int v = 0; v < 8; ++v) {
    for (int u = 0; u < 32; ++u) step.at(u, v) = 1.0f;
  }
  sim::Random a(5), b(5);
  const core::ImageF32 plain = sim::apply_tof_noise(step, sim::TofNoise{}, a);
  const sim::TofNoiseOutput marked = sim::apply_tof_noise_with_flying(step, sim::TofNoise{}, b);
  EXPECT_EQ(plain.data, marked.depth.data);
  EXPECT_EQ(marked.flying_count, 16u);
  for (int v = 0; v < 8; ++v) {
    for (int u = 0; u < 64; ++u) {
      ASSERT_EQ(marked.flying.at(u, v), (u == 31 || u == 32) ? 1 : 0) << u << "," << v;
    }
  }
}

TEST(DepthFilterSim, FindsTheFlyingPixelsOfSimulatedTimeOfFlightViews) {
  // Issue 12's acceptance: on sim TOF views of the default cluttered table scene (3 known and 3
  // clutter objects; views as `wsm sim --sensor tof` renders them, 0.75 m from the target) the
  // filter removes >= 95 % of the flying pixels the simulator made (a pixel whose true 3 × 3
  // neighbourhood spans more than 5 cm gets a depth drawn between its nearest and farthest
  // neighbour) and keeps >= 99 % of the other valid pixels. The noise is drawn here, with
  // the flying pixels marked, on the exact rendered depth. Measured with the defaults: 98.5 ...
  // 99.6 % found, 99.66 ... 99.77 % kept.
  const sim::Scene scene = sim::generate_scene({});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  sim::SensorParams exact;
  exact.kind = sim::SensorKind::tof;
  exact.noise = false;
  const auto frames = sim::target_views(sr, scene, 3, exact, 0.75, 1);
  ASSERT_EQ(frames.size(), 3u);
  sim::Random rng(7);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const sim::TofNoiseOutput tof =
        sim::apply_tof_noise_with_flying(frames[k].true_depth, sim::TofNoise{}, rng);
    ASSERT_GT(tof.flying_count, 1000u);
    const DepthFilterResult r = filter_depth(tof.depth, frames[k].camera);
    std::size_t flying = 0, found = 0, others = 0, kept = 0;
    double err_before = 0, err_after = 0;
    for (std::size_t i = 0; i < tof.depth.data.size(); ++i) {
      if (!std::isfinite(tof.depth.data[i])) continue;
      if (tof.flying.data[i]) {
        ++flying;
        found += is_flying(r, i) ? 1 : 0;
      } else {
        ++others;
        if (is_flying(r, i)) continue;
        ++kept;
        err_before += std::abs(tof.depth.data[i] - frames[k].true_depth.data[i]);
        err_after += std::abs(r.depth.data[i] - frames[k].true_depth.data[i]);
      }
    }
    ASSERT_EQ(flying, tof.flying_count);
    const double found_rate = ratio(found, flying), kept_rate = ratio(kept, others);
    std::printf(
        "[ figures  ] sim tof view %zu: %zu flying pixels (%.2f %% of %zu valid), %.2f %% found, "
        "%.3f %% of the others kept; mean |depth - truth| %.2f -> %.2f mm\n",
        k, flying, 100 * ratio(flying, flying + others), flying + others, 100 * found_rate,
        100 * kept_rate, 1e3 * err_before / static_cast<double>(kept),
        1e3 * err_after / static_cast<double>(kept));
    EXPECT_GE(found_rate, 0.95) << "view " << k;
    EXPECT_GE(kept_rate, 0.99) << "view " << k;
    // The smoothing brings the kept pixels nearer the truth (σ 5.5 mm at 0.75 m, averaged over
    // a 5 × 5 window of the same surface).
    EXPECT_LT(err_after, 0.8 * err_before) << "view " << k;
  }
}

// ---- real Kinect frames: no truth, only sane properties ---------------------------------------

// Fraction of the frame's valid pixels found flying, and checks on a region known to be planar.
struct RealFrameFigures {
  double flying_fraction = 0, smoothed_fraction = 0, mean_abs_smoothing_mm = 0;
};

RealFrameFigures figures(const DepthFilterResult& r) {
  return {ratio(r.flying, r.input_valid), ratio(r.smoothed, r.input_valid),
          1e3 * r.mean_abs_smoothing_m};
}

TEST(DepthFilterData, KinectGrabberFramesLoseFewPixelsAndNoneOnTheFloor) {
  WSM_REQUIRE_DATA(dir, "pcl_kinect_grabber_frames");
  for (const char* name : {"frame_20121214T142255.814212", "frame_20121214T142256.068683",
                           "frame_20121214T142256.332395"}) {
    const core::Cloud cloud = io::read_pcd(dir / (std::string(name) + ".pcd"));
    ASSERT_EQ(cloud.width, 640u);
    ASSERT_EQ(cloud.height, 480u);
    // The organized cloud's z is the depth image (the file's VIEWPOINT is not the sensor's,
    // see cli::camera_frame_cloud); the intrinsics are the grabber's XML.
    const io::CameraInfo info = io::read_intrinsics(
        dir / (std::string(name) + ".xml"), {.fallback_width = 640, .fallback_height = 480});
    core::ImageF32 depth(640, 480, 1, kNaN);
    for (std::size_t i = 0; i < cloud.size(); ++i) depth.data[i] = cloud.positions[i].z();
    const DepthFilterResult r =
        filter_depth(depth, info.camera, {.noise = DepthNoiseModel::kinect()});
    const RealFrameFigures f = figures(r);
    std::printf(
        "[ figures  ] %s: %zu valid, %.2f %% flying, %.1f %% smoothed (mean |change| %.2f mm)\n",
        name, r.input_valid, 100 * f.flying_fraction, 100 * f.smoothed_fraction,
        f.mean_abs_smoothing_mm);
    // A laptop and a box on a carpet: jump edges only along their outlines.
    EXPECT_GT(r.input_valid, 250000u);
    EXPECT_LT(f.flying_fraction, 0.03);
    EXPECT_GT(r.flying, 0u);

    // The carpet in the lower part of the image (rows 380 ... 459, columns 100 ... 539) is a
    // plane: checked here from the data (a least-squares plane through its points leaves an
    // RMS below 5 mm). No pixel of it is flying, and the smoothing moves none by more than
    // the Kinect's noise there (3σ, about 7 mm at 0.9 m).
    std::vector<Eigen::Vector3d> pts;
    std::vector<std::size_t> idx;
    for (int v = 380; v < 460; ++v) {
      for (int u = 100; u < 540; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
        if (!std::isfinite(depth.data[i])) continue;
        pts.push_back(cloud.positions[i].cast<double>());
        idx.push_back(i);
      }
    }
    ASSERT_GT(pts.size(), 30000u);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / static_cast<double>(pts.size()));
    ASSERT_LT(std::sqrt(eig.eigenvalues()(0)), 0.005) << name << ": the floor patch is not planar";
    std::size_t flying_on_floor = 0;
    double worst_change = 0, worst_allowed = 0;
    for (const std::size_t i : idx) {
      flying_on_floor += is_flying(r, i) ? 1 : 0;
      const double change = std::abs(r.depth.data[i] - depth.data[i]);
      const double allowed = 3 * DepthNoiseModel::kinect().sigma_at(depth.data[i]);
      if (change - allowed > worst_change - worst_allowed)
        worst_change = change, worst_allowed = allowed;
    }
    EXPECT_EQ(flying_on_floor, 0u) << name;
    EXPECT_LE(worst_change, worst_allowed) << name;
  }
}

TEST(DepthFilterData, SevenScenesKitchenFramesLoseFewPixels) {
  WSM_REQUIRE_DATA(dir, "sevenscenes_redkitchen");
  const io::CameraInfo info = io::read_intrinsics(dir / "camera-intrinsics.txt",
                                                  {.fallback_width = 640, .fallback_height = 480});
  for (const char* name : {"frame-000000", "frame-000050", "frame-000099"}) {
    const core::ImageF32 depth = io::read_depth_image(dir / (std::string(name) + ".depth.png"));
    const DepthFilterResult r =
        filter_depth(depth, info.camera, {.noise = DepthNoiseModel::kinect()});
    const RealFrameFigures f = figures(r);
    std::printf(
        "[ figures  ] 7-Scenes %s: %zu valid, %.2f %% flying, %.1f %% smoothed (mean |change| %.2f "
        "mm)\n",
        name, r.input_valid, 100 * f.flying_fraction, 100 * f.smoothed_fraction,
        f.mean_abs_smoothing_mm);
    // A kitchen with chairs and a table: many outlines, still a few percent at most.
    EXPECT_GT(r.input_valid, 200000u);
    EXPECT_LT(f.flying_fraction, 0.05);
    EXPECT_GT(f.smoothed_fraction, 0.8);
    // The smoothing averages within the noise: millimetres, not centimetres.
    EXPECT_LT(f.mean_abs_smoothing_mm, 5.0);
  }
}

}  // namespace
}  // namespace wsm::sensing
