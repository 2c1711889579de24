// SPDX-License-Identifier: BSD-3-Clause
// Dense stereo against truth: a synthetic shifted texture (exact disparity), the Middlebury 2003
// "cones" pair against its ground-truth disparity (bad-pixel rates, Scharstein & Szeliski 2003),
// and `wsm sim` stereo views against the rendered depth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "support/test_support.h"
#include "wsm/io/image_io.h"
#include "wsm/sensing/stereo.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::sensing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double ratio(std::size_t part, std::size_t whole) {
  return static_cast<double>(part) / static_cast<double>(whole);
}

// A random texture of blobs a few pixels wide (box-filtered noise), the kind block matching
// locks onto; fixed seed.
core::ImageU8 texture(int w, int h, int channels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  std::vector<int> noise(static_cast<std::size_t>(w + 2) * (h + 2) * channels);
  for (int& n : noise) n = grey(rng);
  core::ImageU8 img(w, h, channels);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      for (int c = 0; c < channels; ++c) {
        int sum = 0;
        for (int dv = 0; dv < 3; ++dv) {
          for (int du = 0; du < 3; ++du) sum += noise[((v + dv) * (w + 2) + u + du) * channels + c];
        }
        img.at(u, v, c) = static_cast<std::uint8_t>(sum / 9);
      }
    }
  }
  return img;
}

// The right image of a fronto-parallel plane at disparity `d` (may be fractional): right(u) =
// left(u + d), linearly interpolated; columns whose source is outside `left` repeat its edge
// column (d may be negative).
core::ImageU8 shifted(const core::ImageU8& left, double d) {
  core::ImageU8 right(left.width, left.height, left.channels);
  for (int v = 0; v < left.height; ++v) {
    for (int u = 0; u < left.width; ++u) {
      const double x = std::clamp(u + d, 0.0, left.width - 1.0);
      const int x0 = static_cast<int>(std::floor(x));
      const int x1 = std::min(x0 + 1, left.width - 1);
      const double t = x - x0;
      for (int c = 0; c < left.channels; ++c) {
        right.at(u, v, c) = static_cast<std::uint8_t>(
            std::lround((1 - t) * left.at(x0, v, c) + t * left.at(x1, v, c)));
      }
    }
  }
  return right;
}

TEST(Stereo, ShiftedTextureGivesItsDisparity) {
  // Integer and half-pixel shifts, grey and RGB: valid pixels within half a pixel of the truth
  // (1/16 px steps, parabola fit), and nearly all pixels valid. The leftmost column band is
  // matched too (match_left_border); columns u < d of the left image see nothing in the right
  // image, and the outermost two columns have no derivative prefilter: both are left out.
  for (const int channels : {1, 3}) {
    const core::ImageU8 left = texture(160, 120, channels, 7);
    for (const double d : {12.0, 20.5}) {
      const core::ImageF32 disp = compute_disparity(left, shifted(left, d), {.num_disparities = 32});
      ASSERT_EQ(disp.width, 160);
      ASSERT_EQ(disp.height, 120);
      ASSERT_EQ(disp.channels, 1);
      std::size_t valid = 0, close = 0;
      double sum_err = 0;
      for (int v = 0; v < disp.height; ++v) {
        for (int u = static_cast<int>(d) + 1; u < disp.width - 2; ++u) {
          const float x = disp.at(u, v);
          if (std::isnan(x)) continue;
          ++valid;
          close += std::abs(x - d) <= 0.5 ? 1 : 0;
          sum_err += std::abs(x - d);

        }
      }
      const auto n = static_cast<std::size_t>((disp.width - 3 - static_cast<int>(d)) * disp.height);
      EXPECT_GT(ratio(valid, n), 0.97) << "channels " << channels << " d " << d;
      EXPECT_GT(ratio(close, valid), 0.99) << "channels " << channels << " d " << d;
      // Parabola fits lock toward whole pixels (20.5 comes out as 20.8 in places): measured mean
      // errors 0.002 px (integer shift) and 0.14 px (half-pixel shift).
      EXPECT_LT(sum_err / static_cast<double>(valid), d == std::floor(d) ? 0.02 : 0.2);
    }
  }
}

TEST(Stereo, DisparityToDepthIsFocalTimesBaselineOverDisparity) {
  core::ImageF32 disp(5, 1, 1);
  disp.data = {10.0f, 0.5f, 0.0f, -2.0f, kNaN};
  const core::ImageF32 z = disparity_to_depth(disp, 500, 0.1);
  EXPECT_FLOAT_EQ(z.data[0], 5.0f);    // 500 · 0.1 / 10
  EXPECT_FLOAT_EQ(z.data[1], 100.0f);  // 50 / 0.5
  EXPECT_TRUE(std::isnan(z.data[2]));  // d = 0: at infinity, no depth
  EXPECT_TRUE(std::isnan(z.data[3]));
  EXPECT_TRUE(std::isnan(z.data[4]));
}

TEST(Stereo, DisparityRangeFromDepthRange) {
  // f = 525 px, b = 0.12 m: f·b = 63 px·m; 0.3 m → 210 px, 3 m → 21 px: 190 disparities, 192
  // after rounding up to a multiple of 16.
  const StereoParams p = StereoParams::for_depth_range(525, 0.12, 0.3, 3.0);
  EXPECT_EQ(p.min_disparity_px, 21);
  EXPECT_EQ(p.num_disparities, 192);
  EXPECT_EQ(p.block_size_px, StereoParams{}.block_size_px);  // the other defaults stay
  const StereoParams far = StereoParams::for_depth_range(525, 0.12, 1.0, INFINITY);
  EXPECT_EQ(far.min_disparity_px, 0);
  EXPECT_EQ(far.num_disparities, 64);  // 0 ... 63 covers 63 px
  EXPECT_THROW_WITH(StereoParams::for_depth_range(525, 0.12, 3.0, 0.3), std::invalid_argument,
                    "z_max_m=0.3 must be > z_min_m=3");
  EXPECT_THROW_WITH(StereoParams::for_depth_range(525, NAN, 0.3, 3), std::invalid_argument,
                    "[wsm::sensing::StereoParams::for_depth_range] baseline_m=nan");
  EXPECT_THROW_WITH(StereoParams::for_depth_range(-1, 0.1, 0.3, 3), std::invalid_argument, "fx_px=-1");
  EXPECT_THROW_WITH(StereoParams::for_depth_range(525, 0.1, 0, 3), std::invalid_argument, "z_min_m=0");
  EXPECT_THROW_WITH(StereoParams::for_depth_range(525, 0.1, 1e-6, 3), std::invalid_argument,
                    "at most 2047");
}

TEST(Stereo, CloudIsOrganizedAndColouredFromTheLeftImage) {
  const core::PinholeCamera cam{200, 200, 79.5, 59.5, 160, 120, 0.1, 10.0};
  for (const int channels : {1, 3}) {
    const core::ImageU8 left = texture(160, 120, channels, 3);
    // d = 16 px at f·b = 200 · 0.1 = 20 px·m: a wall at 1.25 m.
    const core::Cloud cloud = stereo_to_cloud(left, shifted(left, 16), cam, 0.1, {.num_disparities = 32});
    ASSERT_EQ(cloud.width, 160u);
    ASSERT_EQ(cloud.height, 120u);
    ASSERT_TRUE(cloud.has_colors());
    std::size_t valid = 0;
    for (int v = 0; v < 120; ++v) {
      for (int u = 0; u < 160; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * 160 + u;
        EXPECT_EQ(cloud.colors[i].r, left.at(u, v, 0));
        EXPECT_EQ(cloud.colors[i].b, left.at(u, v, channels - 1));
        // Columns without a match (u < 16) and the outermost two columns are not scored.
        if (!cloud.positions[i].allFinite() || u <= 16 || u >= 158) continue;
        ++valid;
        EXPECT_NEAR(cloud.positions[i].z(), 1.25, 0.04) << u << " " << v;  // ±1/2 px of disparity
        EXPECT_NEAR(cloud.positions[i].x(), (u - 79.5) / 200 * cloud.positions[i].z(), 1e-5);
      }
    }
    EXPECT_GT(valid, 141u * 120u * 97 / 100);
  }
}

TEST(Stereo, BadInputsThrowNamingTheArgument) {
  const core::ImageU8 img = texture(64, 48, 1, 1);
  const core::ImageU8 rgb = texture(64, 48, 3, 1);
  using E = std::invalid_argument;
  EXPECT_THROW_WITH(compute_disparity({}, img), E, "[wsm::sensing::compute_disparity] left is empty");
  EXPECT_THROW_WITH(compute_disparity(img, {}), E, "right is empty");
  EXPECT_THROW_WITH(compute_disparity(img, texture(63, 48, 1, 1)), E, "left is 64x48x1 but right is 63x48x1");
  EXPECT_THROW_WITH(compute_disparity(img, rgb), E, "but right is 64x48x3");
  EXPECT_THROW_WITH(compute_disparity(core::ImageU8(64, 48, 2), core::ImageU8(64, 48, 2)), E,
                    "left has 2 channels");
  core::ImageU8 short_data = img;
  short_data.data.pop_back();
  EXPECT_THROW_WITH(compute_disparity(short_data, img), E, "left holds 3071 values");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.num_disparities = 0}), E, "params.num_disparities=0 must be a positive multiple of 16");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.num_disparities = 17}), E, "num_disparities=17");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.num_disparities = -16}), E, "num_disparities=-16");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.min_disparity_px = 2000, .num_disparities = 64}), E,
                    "num_disparities=64 takes the largest disparity beyond 2047 px");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.min_disparity_px = -3000}), E,
                    "min_disparity_px=-3000 must be in [-2047, 2047]");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.block_size_px = 4}), E, "block_size_px=4 must be odd");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.block_size_px = 13}), E, "block_size_px=13");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.p1 = -1}), E, "params.p1=-1");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.p1 = 100, .p2 = 100}), E, "params.p2=100 must be > p1=100");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.uniqueness_ratio_percent = 101}), E, "uniqueness_ratio_percent=101");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.speckle_window_px = -1}), E, "speckle_window_px=-1");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.speckle_range_px = 0}), E, "speckle_range_px=0");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.disp12_max_diff_px = 0}), E, "disp12_max_diff_px=0");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.pre_filter_cap = 64}), E, "pre_filter_cap=64");
  EXPECT_THROW_WITH(compute_disparity(img, img, {.mode = static_cast<StereoMode>(7)}), E, "params.mode=7");
  // The speckle filter off makes any range acceptable.
  EXPECT_NO_THROW(compute_disparity(img, img, {.speckle_window_px = 0, .speckle_range_px = 0}));

  core::ImageF32 disp(4, 4, 1, 1.0f);
  EXPECT_THROW_WITH(disparity_to_depth(disp, 500, NAN), E, "[wsm::sensing::disparity_to_depth] baseline_m=nan");
  EXPECT_THROW_WITH(disparity_to_depth(disp, 500, INFINITY), E, "baseline_m=inf");
  EXPECT_THROW_WITH(disparity_to_depth(disp, 500, 0), E, "baseline_m=0 must be finite and > 0");
  EXPECT_THROW_WITH(disparity_to_depth(disp, -500, 0.1), E, "fx_px=-500");
  EXPECT_THROW_WITH(disparity_to_depth(core::ImageF32(4, 4, 2), 500, 0.1), E, "disparity has 2 channels");

  const core::PinholeCamera cam{100, 100, 31.5, 23.5, 64, 48};
  EXPECT_THROW_WITH(stereo_to_cloud(img, img, cam, -0.1), E, "[wsm::sensing::stereo_to_cloud] baseline_m=-0.1");
  EXPECT_THROW_WITH(stereo_to_cloud(img, img, cam, NAN), E, "baseline_m=nan");
  EXPECT_THROW_WITH(stereo_to_cloud(img, texture(64, 40, 1, 1), cam, 0.1), E,
                    "[wsm::sensing::stereo_to_cloud] left is 64x48x1 but right is 64x40x1");
  core::PinholeCamera small = cam;
  small.width = 32;
  EXPECT_THROW_WITH(stereo_to_cloud(img, img, small, 0.1), E, "images are 64x48 but the camera is 32x48");
  EXPECT_THROW_WITH(disparity_to_cloud(core::ImageF32(64, 40, 1), img, cam, 0.1), E,
                    "[wsm::sensing::disparity_to_cloud] left is 64x48, disparity 64x40 but the camera is 64x48");
  EXPECT_THROW_WITH(disparity_to_cloud(core::ImageF32(64, 48, 1), img, cam, 0), E,
                    "[wsm::sensing::disparity_to_cloud] baseline_m=0");
  core::PinholeCamera bad = cam;
  bad.fx = NAN;
  EXPECT_THROW(stereo_to_cloud(img, img, bad, 0.1), E);
  EXPECT_THROW_WITH(stereo_to_cloud(img, img, cam, 0.1, {.num_disparities = 8}), E,
                    "[wsm::sensing::stereo_to_cloud] params.num_disparities=8");
}

// ---- Middlebury 2003 "cones", quarter size (450 x 375, disparities 0 ... 55 px) --------------

struct BadPixels {
  double bad1 = 0, bad2 = 0;  ///< fraction of pixels with |d − d_gt| > 1 / 2 px; no disparity counts as bad
  double density = 0;         ///< fraction of pixels with a disparity
  double matched_bad2 = 0;    ///< among pixels with a disparity
};

struct ConesScore {
  BadPixels all;      ///< every pixel with known ground truth
  BadPixels nonocc;   ///< known and visible in the right image (occl.png white)
};

ConesScore score_cones(const core::ImageF32& disp, const core::ImageF32& gt, const core::ImageU8& occl) {
  struct Count { std::size_t n = 0, bad1 = 0, bad2 = 0, valid = 0, valid_bad2 = 0; } all, nonocc;
  for (std::size_t i = 0; i < gt.data.size(); ++i) {
    if (std::isnan(gt.data[i])) continue;  // 0 in disp_left.tif: unknown
    const float d = disp.data[i];
    const float e = std::isnan(d) ? INFINITY : std::abs(d - gt.data[i]);
    for (Count* c : {&all, occl.data[i * occl.channels] > 128 ? &nonocc : nullptr}) {
      if (!c) continue;
      ++c->n;
      c->bad1 += e > 1 ? 1 : 0;
      c->bad2 += e > 2 ? 1 : 0;
      if (!std::isnan(d)) {
        ++c->valid;
        c->valid_bad2 += e > 2 ? 1 : 0;
      }
    }
  }
  auto rates = [](const Count& c) {
    return BadPixels{ratio(c.bad1, c.n), ratio(c.bad2, c.n), ratio(c.valid, c.n), ratio(c.valid_bad2, c.valid)};
  };
  return {rates(all), rates(nonocc)};
}

TEST(StereoData, MiddleburyConesBadPixelRates) {
  WSM_REQUIRE_DATA(dir, "middlebury_cones_stereo");
  // left.png / right.png are TIFF files: read_image takes the format from the content.
  const core::ImageU8 left = io::read_image(dir / "left.png");
  const core::ImageU8 right = io::read_image(dir / "right.png");
  const core::ImageF32 gt = io::read_depth_image(dir / "disp_left.tif");  // float px, 0 → NaN
  const core::ImageU8 occl = io::read_image(dir / "occl.png");
  ASSERT_EQ(left.width, 450);
  ASSERT_EQ(left.height, 375);
  ASSERT_EQ(left.channels, 1);
  ASSERT_EQ(gt.width, 450);
  ASSERT_EQ(occl.width, 450);

  // The defaults: disparities 0 ... 63 px cover the pair's 0 ... 55 px.
  const ConesScore s = score_cones(compute_disparity(left, right), gt, occl);
  std::printf("[ figures  ] cones all-known: bad1 %.4f bad2 %.4f density %.4f (bad2 among matched %.4f)\n",
              s.all.bad1, s.all.bad2, s.all.density, s.all.matched_bad2);
  std::printf("[ figures  ] cones non-occluded: bad1 %.4f bad2 %.4f density %.4f (bad2 among matched %.4f)\n",
              s.nonocc.bad1, s.nonocc.bad2, s.nonocc.density, s.nonocc.matched_bad2);
  RecordProperty("cones_nonocc_bad1", std::to_string(s.nonocc.bad1));
  RecordProperty("cones_nonocc_bad2", std::to_string(s.nonocc.bad2));
  RecordProperty("cones_all_bad1", std::to_string(s.all.bad1));
  RecordProperty("cones_all_bad2", std::to_string(s.all.bad2));
  // Measured with OpenCV 4.6 (SGBM 3-way, block 5): non-occluded bad1 0.065, bad2 0.056,
  // density 0.971; all known 0.160, 0.149, 0.901 (occluded pixels fail the left-right check,
  // unmatched counts as bad). Bounds: measured + about a third.
  EXPECT_LT(s.nonocc.bad1, 0.085);
  EXPECT_LT(s.nonocc.bad2, 0.075);
  EXPECT_GT(s.nonocc.density, 0.95);
  EXPECT_LT(s.all.bad1, 0.19);
  EXPECT_LT(s.all.bad2, 0.18);
  EXPECT_GT(s.all.density, 0.87);

  // The bounds are tight enough to reject a matcher off by 3 px (the right image shifted) and
  // one without the left border band (the default's padding, 9 % of the visible pixels).
  const ConesScore off = score_cones(compute_disparity(left, shifted(right, -3)), gt, occl);
  EXPECT_GT(off.nonocc.bad2, 0.5);
  const ConesScore no_border = score_cones(compute_disparity(left, right, {.match_left_border = false}), gt, occl);
  EXPECT_GT(no_border.nonocc.bad2, 0.075);

  // Winners at the end of the range (63 px; the truth is at most 55 px) are all wrong, and
  // reject_range_ends removes them.
  const core::ImageF32 kept = compute_disparity(left, right, {.reject_range_ends = false});
  const core::ImageF32 rejected = compute_disparity(left, right);
  std::size_t at_end = 0, at_end_right = 0, rejected_at_end = 0;
  for (std::size_t i = 0; i < kept.data.size(); ++i) {
    if (kept.data[i] != 63.0f) continue;
    ++at_end;
    at_end_right += std::abs(gt.data[i] - 63.0f) <= 2 ? 1 : 0;
    rejected_at_end += std::isnan(rejected.data[i]) ? 1 : 0;
  }
  EXPECT_GT(at_end, 100u);
  EXPECT_EQ(at_end_right, 0u);
  EXPECT_EQ(rejected_at_end, at_end);
}

// ---- wsm sim stereo views against the rendered depth -----------------------------------------

TEST(StereoSim, DepthOfTheTableAndObjectsMatchesTheRenderedDepth) {
  // Views as `wsm sim --sensor stereo` renders them (VGA, f = 525 px, b = 12 cm, sensor noise
  // on, 0.75 m from the target, 50 degrees up).
  const sim::Scene scene = sim::generate_scene({.seed = 3});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const core::PinholeCamera cam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
  const Eigen::Vector3d target = scene.target().T_world_object.translation();
  const auto poses = sim::views_around(target + Eigen::Vector3d(0, 0, 0.05), 3, 0.75, 50 * std::numbers::pi / 180,
                                       120 * std::numbers::pi / 180, target - Eigen::Vector3d(0, 1, 0));
  sim::SensorParams sensor;
  sensor.kind = sim::SensorKind::stereo;
  sim::Random rng(3);
  const double fb = cam.fx * sensor.stereo_baseline_m;
  const StereoParams params = StereoParams::for_depth_range(cam.fx, sensor.stereo_baseline_m, 0.3, 3.0);

  // Workspace pixels: the table top and the objects on it, which carry texture. The floor and
  // the wall are plain paint, where any block matcher guesses; they are scored separately.
  struct Tally {
    std::size_t n = 0, valid = 0, within = 0;
    std::vector<float> abs_err;
  } work, rest;
  for (const core::Pose& T : poses) {
    const sim::SensorFrame f = sim::simulate_view(sr, cam, T, sensor, rng);
    ASSERT_EQ(f.baseline_m, sensor.stereo_baseline_m);
    const core::Cloud cloud = stereo_to_cloud(f.color, f.right, f.camera, f.baseline_m, params);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float z_true = f.true_depth.data[i];
      if (!(z_true >= 0.3f && z_true <= 3.0f)) continue;
      Tally& t = f.labels.data[i] >= sim::kTableLabel ? work : rest;
      ++t.n;
      if (!cloud.positions[i].allFinite()) continue;
      ++t.valid;
      const double e = std::abs(cloud.positions[i].z() - z_true);
      t.abs_err.push_back(static_cast<float>(e));
      // One pixel of disparity error at depth z is Δz ≈ z² · Δd / (f · b).
      t.within += e <= z_true * z_true * 1.0 / fb ? 1 : 0;
    }
  }
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  ASSERT_GT(work.n, 100000u);
  const double density = ratio(work.valid, work.n), within = ratio(work.within, work.valid);
  const double med_mm = 1e3 * median(work.abs_err);
  std::printf("[ figures  ] sim table+objects: density %.4f, median |dz| %.2f mm, within 1 px %.4f (%zu px)\n",
              density, med_mm, within, work.n);
  std::printf("[ figures  ] sim floor+wall: density %.4f, median |dz| %.2f mm, within 1 px %.4f (%zu px)\n",
              ratio(rest.valid, rest.n), 1e3 * median(rest.abs_err), ratio(rest.within, rest.valid), rest.n);
  RecordProperty("sim_workspace_density", std::to_string(density));
  RecordProperty("sim_workspace_median_mm", std::to_string(med_mm));
  RecordProperty("sim_workspace_within_1px", std::to_string(within));
  // Measured on the table and objects: density 0.963, median |dz| 1.6 mm, 95.4 % within 1 px
  // (floor and wall: density 0.58, median 46 mm, 58 % within 1 px). The median bound, 2.5 mm,
  // is a quarter pixel of disparity at 0.8 m: a matcher off by one pixel (10 mm there) fails it.
  EXPECT_GT(density, 0.92);
  EXPECT_LT(med_mm, 2.5);
  EXPECT_GT(within, 0.93);
}

}  // namespace
}  // namespace wsm::sensing
