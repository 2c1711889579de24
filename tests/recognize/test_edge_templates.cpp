// SPDX-License-Identifier: BSD-3-Clause
// Edge templates against analytic images: a bright square on a dark background has horizontal
// and vertical edges only, at known pixels, so its orientations, template and match positions
// are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wsm/recognize/edge_templates.h"

namespace wsm::recognize {
namespace {

/// A grey image with a filled polygon-free square [x0, x1) × [y0, y1) of value `fg` on `bg`.
core::ImageU8 square_image(int w, int h, int x0, int y0, int x1, int y1, std::uint8_t fg = 220, std::uint8_t bg = 20) {
  core::ImageU8 img(w, h, 1, bg);
  for (int v = std::max(0, y0); v < std::min(h, y1); ++v) {
    for (int u = std::max(0, x0); u < std::min(w, x1); ++u) img.at(u, v) = fg;
  }
  return img;
}

core::Image<std::uint32_t> square_mask(int w, int h, int x0, int y0, int x1, int y1) {
  core::Image<std::uint32_t> m(w, h, 1, 0);
  for (int v = y0; v < y1; ++v) {
    for (int u = x0; u < x1; ++u) m.at(u, v) = 1;
  }
  return m;
}

/// A rotated filled square (RGB) of half side `half` about (cu, cv) at angle `theta`.
core::ImageU8 rotated_square(int w, int h, double cu, double cv, double half, double theta) {
  core::ImageU8 img(w, h, 3, 30);
  const double c = std::cos(theta), s = std::sin(theta);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double x = c * (u - cu) + s * (v - cv), y = -s * (u - cu) + c * (v - cv);
      if (std::fabs(x) <= half && std::fabs(y) <= half) {
        for (int ch = 0; ch < 3; ++ch) img.at(u, v, ch) = 200;
      }
    }
  }
  return img;
}

TEST(EdgeTemplates, SquareEdgesHaveTheirOrientations) {
  // Left/right borders: the gradient is horizontal (0° → bin 0); top/bottom: vertical (90° → bin 4).
  const OrientationMap map = image_orientations(square_image(80, 60, 20, 15, 60, 45));
  ASSERT_EQ(map.width, 80);
  EXPECT_EQ(map.at(20, 30), 1u << 0);
  EXPECT_EQ(map.at(59, 30), 1u << 0);
  EXPECT_EQ(map.at(40, 15), 1u << 4);
  EXPECT_EQ(map.at(40, 44), 1u << 4);
  EXPECT_EQ(map.at(40, 30), 0u);  // flat inside
  EXPECT_EQ(map.at(5, 5), 0u);    // flat outside
}

TEST(EdgeTemplates, RotatedSquareShiftsTheBins) {
  // A square turned by k · 22.5° has its edge orientations turned by k bins.
  for (int k = 0; k < 4; ++k) {
    const double theta = k * std::numbers::pi / 8;
    const OrientationMap map = image_orientations(rotated_square(120, 120, 60, 60, 30, theta));
    // The middle of the edge whose outward normal is (cos θ, sin θ).
    const int u = static_cast<int>(std::lround(60 + 30 * std::cos(theta)));
    const int v = static_cast<int>(std::lround(60 + 30 * std::sin(theta)));
    std::uint8_t bits = 0;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) bits |= map.at(u + du, v + dv);
    }
    EXPECT_TRUE(bits & (1u << k)) << "k=" << k << " bits=" << int{bits};
  }
}

TEST(EdgeTemplates, SpreadingAndResponses) {
  OrientationMap map{.width = 9, .height = 9, .bits = std::vector<std::uint8_t>(81, 0)};
  map.bits[4 * 9 + 4] = 1u << 2;  // one 45° edge in the middle
  const OrientationMap spread = spread_orientations(map, 2);
  EXPECT_EQ(spread.at(2, 2), 1u << 2);
  EXPECT_EQ(spread.at(6, 6), 1u << 2);
  EXPECT_EQ(spread.at(1, 4), 0u);
  const ResponseMaps resp = response_maps(spread);
  EXPECT_EQ(resp.maps[2][4 * 9 + 4], 4);  // same bin
  EXPECT_EQ(resp.maps[1][4 * 9 + 4], 3);  // 22.5° away
  EXPECT_EQ(resp.maps[3][4 * 9 + 4], 3);
  EXPECT_EQ(resp.maps[0][4 * 9 + 4], 2);  // 45°
  EXPECT_EQ(resp.maps[6][4 * 9 + 4], 0);  // perpendicular
  EXPECT_EQ(resp.maps[2][0], 0);          // no edge there
  EXPECT_THROW((void)spread_orientations(map, -1), std::invalid_argument);
}

TEST(EdgeTemplates, TemplateLiesOnTheOutline) {
  const auto img = square_image(80, 60, 20, 15, 60, 45);
  const auto mask = square_mask(80, 60, 20, 15, 60, 45);
  const EdgeTemplate t = make_edge_template(img, mask, 40, 30, {.gradient = {}, .max_features = 32, .min_features = 8});
  ASSERT_GE(t.features.size(), 8u);
  EXPECT_LE(t.features.size(), 32u);
  for (const TemplateFeature& f : t.features) {
    const int u = 40 + f.dx, v = 30 + f.dy;
    const bool vertical_side = (u >= 18 && u <= 21) || (u >= 58 && u <= 61);
    const bool horizontal_side = (v >= 13 && v <= 16) || (v >= 43 && v <= 46);
    EXPECT_TRUE(vertical_side || horizontal_side) << u << "," << v;
    if (vertical_side && !horizontal_side) {
      EXPECT_EQ(f.bin, 0);
    }
    if (horizontal_side && !vertical_side) {
      EXPECT_EQ(f.bin, 4);
    }
  }
  // Features are spread over all four sides, not bunched on one.
  int left = 0, right = 0, top = 0, bottom = 0;
  for (const TemplateFeature& f : t.features) {
    left += f.dx < -15, right += f.dx > 15, top += f.dy < -12, bottom += f.dy > 12;
  }
  EXPECT_GT(left, 2);
  EXPECT_GT(right, 2);
  EXPECT_GT(top, 2);
  EXPECT_GT(bottom, 2);
}

TEST(EdgeTemplates, FlatViewHasNoTemplate) {
  // A model whose view shows no edges (a uniform image): no template, the view is degenerate.
  const core::ImageU8 flat(40, 40, 3, 128);
  const auto mask = square_mask(40, 40, 10, 10, 30, 30);
  EXPECT_TRUE(make_edge_template(flat, mask, 20, 20).features.empty());
  EXPECT_THROW((void)make_edge_template(flat, square_mask(30, 40, 0, 0, 1, 1), 20, 20), std::invalid_argument);
}

TEST(EdgeTemplates, MatchFindsTheShiftedSquareInClutter) {
  const auto tmpl_img = square_image(80, 60, 20, 15, 60, 45);
  const EdgeTemplate t = make_edge_template(tmpl_img, square_mask(80, 60, 20, 15, 60, 45), 40, 30);
  ASSERT_FALSE(t.features.empty());
  // Scene: the same square with its centre at (131, 77), among clutter: thin diagonal stripes
  // whose edges are at 45°, and a second, smaller square.
  core::ImageU8 scene = square_image(200, 150, 111, 62, 151, 92);
  for (int v = 0; v < 150; ++v) {
    for (int u = 0; u < 90; ++u) {
      if (((u + v) / 6) % 2 == 0) scene.at(u, v) = 160;
    }
  }
  for (int v = 110; v < 130; ++v) {
    for (int u = 20; u < 40; ++u) scene.at(u, v) = 250;
  }
  const ResponseMaps maps = response_maps(spread_orientations(image_orientations(scene), 2));
  const auto matches = match_templates(maps, {t}, {}, {.min_score = 0.6, .step_px = 1, .max_matches_per_template = 3,
                                                      .min_distance_px = 8, .threads = 1});
  ASSERT_FALSE(matches.empty());
  EXPECT_LE(std::abs(matches[0].u - 131), 1);
  EXPECT_LE(std::abs(matches[0].v - 77), 1);
  EXPECT_GT(matches[0].score, 0.95);
  EXPECT_NEAR(template_score(maps, t, matches[0].u, matches[0].v), matches[0].score, 1e-12);
  EXPECT_GT(edge_coverage(image_orientations(scene), t, 131, 77), 0.9);
  EXPECT_LT(edge_coverage(image_orientations(scene), t, 60, 40), 0.5);
  // The same at any thread count, and inside an RoI around it.
  const auto two = match_templates(maps, {t}, {}, {.min_score = 0.6, .step_px = 1, .max_matches_per_template = 3,
                                                  .min_distance_px = 8, .threads = 2});
  ASSERT_EQ(two.size(), matches.size());
  for (std::size_t i = 0; i < two.size(); ++i) EXPECT_EQ(two[i].u, matches[i].u);
  const auto in_roi = match_templates(maps, {t}, {120, 70, 20, 15});
  ASSERT_FALSE(in_roi.empty());
  EXPECT_EQ(in_roi[0].u, matches[0].u);
  // An RoI away from it finds nothing; one outside the image is empty.
  EXPECT_TRUE(match_templates(maps, {t}, {0, 0, 30, 30}).empty());
  EXPECT_TRUE(match_templates(maps, {t}, {500, 500, 30, 30}).empty());
}

TEST(EdgeTemplates, PartialOcclusionAndTheImageBorder) {
  const EdgeTemplate t =
      make_edge_template(square_image(80, 60, 20, 15, 60, 45), square_mask(80, 60, 20, 15, 60, 45), 40, 30);
  // About half the score remains, at the right place.
  // The right half hidden behind a bright occluder of the square's own grey, so that no edge
  // runs where the square is cut (a dark one would draw a new side there, making a smaller
  // rectangle that matches shifted as well).
  core::ImageU8 occluded = square_image(200, 150, 80, 50, 120, 80);
  for (int v = 40; v < 90; ++v) {
    for (int u = 100; u < 130; ++u) occluded.at(u, v) = 220;
  }
  const ResponseMaps maps = response_maps(spread_orientations(image_orientations(occluded), 2));
  const auto m = match_templates(maps, {t}, {}, {.min_score = 0.4, .step_px = 1, .max_matches_per_template = 1,
                                                 .min_distance_px = 8, .threads = 1});
  ASSERT_FALSE(m.empty());
  EXPECT_LE(std::abs(m[0].u - 100), 3);  // the spread (2 px) leaves a plateau, one side of it cut
  EXPECT_LE(std::abs(m[0].v - 65), 1);
  EXPECT_GT(m[0].score, 0.45);
  EXPECT_LT(m[0].score, 0.9);
  // Cut by the image's left border: its features outside score 0, the rest still match.
  const ResponseMaps border = response_maps(spread_orientations(image_orientations(square_image(100, 80, -15, 20, 25, 50)), 2));
  const auto b = match_templates(border, {t}, {}, {.min_score = 0.4, .step_px = 1, .max_matches_per_template = 1,
                                                   .min_distance_px = 8, .threads = 1});
  ASSERT_FALSE(b.empty());
  EXPECT_LE(std::abs(b[0].u - 5), 3);
  EXPECT_LE(std::abs(b[0].v - 35), 2);
}

TEST(EdgeTemplates, ScalingAndBadInput) {
  const EdgeTemplate t =
      make_edge_template(square_image(80, 60, 20, 15, 60, 45), square_mask(80, 60, 20, 15, 60, 45), 40, 30);
  const EdgeTemplate big = transformed_template(t, 0.0, 2.0);
  EXPECT_NEAR(big.max_dx, 2 * t.max_dx, 1);
  EXPECT_NEAR(big.min_dy, 2 * t.min_dy, 1);
  EXPECT_LE(transformed_template(t, 0.0, 0.1).features.size(), t.features.size());  // merged
  EXPECT_THROW((void)transformed_template(t, 0.0, 0), std::invalid_argument);
  EXPECT_THROW((void)transformed_template(t, 0.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW((void)image_orientations(core::ImageU8{}), std::invalid_argument);
  EXPECT_THROW((void)image_orientations(core::ImageU8(10, 10, 2)), std::invalid_argument);
  EXPECT_THROW((void)image_orientations(core::ImageU8(10, 10, 1), {.min_magnitude = std::nan("")}),
               std::invalid_argument);
  const ResponseMaps maps = response_maps(spread_orientations(image_orientations(core::ImageU8(20, 20, 1)), 1));
  EXPECT_THROW((void)match_templates(maps, {t}, {}, {.min_score = 0.5, .step_px = 0, .max_matches_per_template = 1,
                                                     .min_distance_px = 1, .threads = 1}),
               std::invalid_argument);
  EXPECT_THROW((void)match_templates(maps, {t}, {}, {.min_score = 1.5, .step_px = 1, .max_matches_per_template = 1,
                                                     .min_distance_px = 1, .threads = 1}),
               std::invalid_argument);
  const std::vector<int> bad{3};
  EXPECT_THROW((void)match_templates(maps, {t}, {}, {}, &bad), std::invalid_argument);
  EXPECT_TRUE(match_templates(maps, {EdgeTemplate{}}, {}).empty());  // a template without features
}

}  // namespace
}  // namespace wsm::recognize
