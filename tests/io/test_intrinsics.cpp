// SPDX-License-Identifier: BSD-3-Clause
#include "support/test_support.h"
#include "wsm/io/file_error.h"
#include "wsm/io/intrinsics.h"

namespace wsm::io {
namespace {

void expect_camera(const core::PinholeCamera& c, double fx, double fy, double cx, double cy, int w, int h) {
  EXPECT_DOUBLE_EQ(c.fx, fx);
  EXPECT_DOUBLE_EQ(c.fy, fy);
  EXPECT_DOUBLE_EQ(c.cx, cx);
  EXPECT_DOUBLE_EQ(c.cy, cy);
  EXPECT_EQ(c.width, w);
  EXPECT_EQ(c.height, h);
}

TEST(Intrinsics, JsonForms) {
  expect_camera(parse_intrinsics(R"({"fx":520.9,"fy":521,"cx":325.1,"cy":249.7,"width":640,"height":480})", "a.json").camera,
                520.9, 521, 325.1, 249.7, 640, 480);
  // Open3D: intrinsic_matrix is column-major.
  expect_camera(parse_intrinsics(R"({"width":640,"height":480,"intrinsic_matrix":[525,0,0,0,526,0,319.5,239.5,1]})", "o.json").camera,
                525, 526, 319.5, 239.5, 640, 480);
  const CameraInfo bop = parse_intrinsics(
      R"({"cx": 325.2611, "cy": 242.04899, "depth_scale": 1.0, "fx": 572.4114, "fy": 573.57043, "height": 480, "width": 640})", "b.json");
  expect_camera(bop.camera, 572.4114, 573.57043, 325.2611, 242.04899, 640, 480);
  EXPECT_EQ(bop.depth_scale, 1.0);
}

TEST(Intrinsics, RosCameraInfoYaml) {
  const char* yaml = R"(image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [520.9, 0, 325.1,
         0, 521.0, 249.7, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.1, -0.2, 0.001, 0.002, 0]  # k1 k2 p1 p2 k3
)";
  const CameraInfo c = parse_intrinsics(yaml, "c.yaml");
  expect_camera(c.camera, 520.9, 521.0, 325.1, 249.7, 640, 480);
  EXPECT_EQ(c.distortion_model, "plumb_bob");
  EXPECT_EQ(c.distortion, (std::vector<double>{0.1, -0.2, 0.001, 0.002, 0}));
}

TEST(Intrinsics, OpenCvFileStorageYaml) {
  const char* yaml = R"(%YAML:1.0
---
image_width: 1241
image_height: 376
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.18856e+02, 0., 6.071928e+02, 0., 7.18856e+02,
       1.852157e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
)";
  expect_camera(parse_intrinsics(yaml, "k.yml").camera, 718.856, 718.856, 607.1928, 185.2157, 1241, 376);
}

TEST(Intrinsics, TextAndXmlTakeTheSizeFromTheCaller) {
  const char* seven = "5.85e+02 0 3.2e+02\n0 5.85e+02 2.4e+02\n0 0 1\n";
  EXPECT_THROW_WITH(parse_intrinsics(seven, "k.txt"), FileError, "gives no image size");
  expect_camera(parse_intrinsics(seven, "k.txt", {640, 480}).camera, 585, 585, 320, 240, 640, 480);
  expect_camera(parse_intrinsics("500 501 320 240 640 480", "k.txt").camera, 500, 501, 320, 240, 640, 480);
  const char* xml = "<?xml version=\"1.0\"?>\n<rgb><focal_length_x>1</focal_length_x></rgb>\n<depth>\n"
                    "<focal_length_x>525</focal_length_x><focal_length_y>525</focal_length_y>\n"
                    "<principal_point_x>320</principal_point_x><principal_point_y>240</principal_point_y>\n</depth>";
  expect_camera(parse_intrinsics(xml, "f.xml", {640, 480}).camera, 525, 525, 320, 240, 640, 480);
}

TEST(Intrinsics, EncodedFilesReadBack) {
  CameraInfo info;
  info.camera = {612.5, 611.25, 318.75, 241.5, 640, 480};
  info.distortion_model = "plumb_bob";
  info.distortion = {0.01, -0.02, 0, 0, 0.003};
  for (const std::string& text : {encode_camera_info_yaml(info), encode_intrinsics_json(info)}) {
    const CameraInfo back = parse_intrinsics(text, "round.trip");
    expect_camera(back.camera, 612.5, 611.25, 318.75, 241.5, 640, 480);
    EXPECT_EQ(back.distortion, info.distortion);
  }
}

TEST(IntrinsicsErrors, EachProblemIsNamed) {
  EXPECT_THROW_WITH(parse_intrinsics("", "e.json"), FileError, "e.json: is empty");
  EXPECT_THROW_WITH(parse_intrinsics("{\"fx\": 1", "j.json"), FileError, "not valid JSON");
  EXPECT_THROW_WITH(parse_intrinsics(R"({"fy":1,"cx":1,"cy":1,"width":2,"height":2})", "j.json"), FileError, "no number 'fx'");
  EXPECT_THROW_WITH(parse_intrinsics(R"({"fx":-1,"fy":1,"cx":1,"cy":1,"width":2,"height":2})", "j.json"), FileError, "fx=-1");
  EXPECT_THROW_WITH(parse_intrinsics(R"({"fx":1,"fy":1,"cx":1,"cy":1,"width":1e30,"height":2})", "j.json"), FileError, "'width'");
  EXPECT_THROW_WITH(parse_intrinsics("1 0.5 3 0 1 2 0 0 1", "s.txt", {4, 4}), FileError, "skew");
  EXPECT_THROW_WITH(parse_intrinsics("1 2 3", "n.txt"), FileError, "holds 3 numbers");
  EXPECT_THROW_WITH(parse_intrinsics("fx is large", "w.txt"), FileError, "not a known intrinsics format");
  EXPECT_THROW_WITH(parse_intrinsics("camera_matrix:\n  data: [1, 0, 1,\n", "u.yaml"), FileError, "not closed");
  EXPECT_THROW_WITH(parse_intrinsics("camera_matrix:\n  data: [a, b]\n", "u.yaml"), FileError, "not a number");
  EXPECT_THROW_WITH(parse_intrinsics("<depth></depth>", "x.xml"), FileError, "focal_length_x");
  EXPECT_THROW(read_intrinsics("/nonexistent/k.yaml"), FileError);
}

}  // namespace
}  // namespace wsm::io
