// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"

namespace wsm::io {
namespace {

TEST(ImageIo, ColourRoundTripKeepsRgbOrder) {
  test::ScratchDir dir;
  core::ImageU8 img(3, 2, 3);
  img.at(2, 1, 0) = 200;  // red
  img.at(0, 0, 2) = 100;  // blue
  write_image(dir / "c.png", img);
  const core::ImageU8 back = read_image(dir / "c.png");
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.data, img.data);
}

TEST(ImageIo, DepthPngRoundTripQuantisesToTheUnit) {
  test::ScratchDir dir;
  core::ImageF32 d(4, 1, 1);
  d.data = {1.2344f, std::nanf(""), 70.0f, 0.5f};  // 70 m does not fit in 16-bit mm
  EXPECT_EQ(write_depth_png(dir / "d.png", d, 0.001), 1u);
  const core::ImageF32 back = read_depth_image(dir / "d.png", {.metres_per_unit = 0.001});
  EXPECT_NEAR(back.data[0], 1.234f, 1e-6);
  EXPECT_TRUE(std::isnan(back.data[1]));
  EXPECT_TRUE(std::isnan(back.data[2]));
  EXPECT_NEAR(back.data[3], 0.5f, 1e-6);
}

TEST(ImageIo, Errors) {
  EXPECT_THROW_WITH(decode_image("", "e.png"), FileError, "e.png: is empty");
  EXPECT_THROW_WITH(decode_image("not an image", "x.png"), FileError, "cannot be decoded");
  test::ScratchDir dir;
  write_image(dir / "g.png", core::ImageU8(2, 2, 1, 7));
  EXPECT_THROW_WITH(read_depth_image(dir / "g.png"), FileError, "8-bit image");
  EXPECT_THROW(read_depth_image(dir / "g.png", {.metres_per_unit = 0}), std::invalid_argument);
  EXPECT_THROW(write_image(dir / "x.unknownext", core::ImageU8(2, 2, 3)), FileError);
}

TEST(ImageIoData, TumDepthIsInFifthsOfAMillimetre) {
  WSM_REQUIRE_DATA(path, "tum_desk_rgbd_pair/1_depth.png");
  const core::ImageF32 d = read_depth_image(path, {.metres_per_unit = 1.0 / 5000});
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 480);
  // A desk scene: valid depths between 0.3 m and 10 m.
  for (float z : d.data) {
    if (std::isfinite(z)) {
      EXPECT_GT(z, 0.3f);
      EXPECT_LT(z, 10.0f);
    }
  }
}

TEST(ImageIoData, MiddleburyTiffNamedPngIsDecodedByContent) {
  WSM_REQUIRE_DATA(path, "middlebury_cones_stereo/left.png");
  const core::ImageU8 img = read_image(path);
  EXPECT_EQ(img.width, 450);
  EXPECT_EQ(img.height, 375);
  WSM_REQUIRE_DATA(disp, "middlebury_cones_stereo/disp_left.tif");
  // Float disparity in pixels, 0 = unknown: read as float, 0 → NaN, max 55 (README).
  const core::ImageF32 dl = read_depth_image(disp);
  float max = 0;
  for (float v : dl.data) if (std::isfinite(v)) max = std::max(max, v);
  EXPECT_LE(max, 55.0f);
  EXPECT_GT(max, 40.0f);
}

}  // namespace
}  // namespace wsm::io
